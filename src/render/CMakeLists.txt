# The model loader has no Ogre dependency: headless runs, tests and the fuzz target use it alone.
add_library(crumple_model
  model.cpp
)
target_include_directories(crumple_model PUBLIC ${CMAKE_SOURCE_DIR}/include PRIVATE ${STB_IMAGE_DIR})
# libstb (which libtinygltf itself links) for stbi_info_from_memory: image sizes are checked before decoding.
find_library(STB_LIBRARY stb REQUIRED)
target_link_libraries(crumple_model PUBLIC crumple_warp glm::glm
  PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json ${STB_LIBRARY})

# The Ogre renderer: GLFW window, scene, deformable body buffers, HUD.
add_library(crumple_render
  window.cpp
  static_mesh.cpp
  renderer.cpp
  ogre_scene.cpp
  textures.cpp
  hud.cpp
)
target_include_directories(crumple_render PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(crumple_render PUBLIC crumple_model crumple_warp glm::glm
  PRIVATE OgreMain OgreRTShaderSystem OgreOverlay glfw)
find_path(CRUMPLE_FONT_DIR DejaVuSans-Bold.ttf PATHS /usr/share/fonts/truetype/dejavu REQUIRED)
target_compile_definitions(crumple_render PRIVATE
  OGRE_PLUGIN_DIR="${OGRE_PLUGIN_DIR}" OGRE_MEDIA_DIR="${OGRE_MEDIA_DIR}" CRUMPLE_FONT_DIR="${CRUMPLE_FONT_DIR}")
