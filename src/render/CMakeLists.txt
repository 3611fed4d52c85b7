# The Ogre renderer: GLFW window, scene, deformable body buffers, HUD.
add_library(crumple_render
  window.cpp
  static_mesh.cpp
  renderer.cpp
  ogre_scene.cpp
  shadow_receiver.cpp
  textures.cpp
  hud.cpp
  effects.cpp
  damage_diagram.cpp
  body_wear.cpp
)
target_include_directories(crumple_render PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(crumple_render PUBLIC crumple_model crumple_warp glm::glm
  PRIVATE OgreMain OgreRTShaderSystem OgreOverlay glfw)
find_path(CRUMPLE_FONT_DIR DejaVuSans-Bold.ttf PATHS /usr/share/fonts/truetype/dejavu REQUIRED)
target_compile_definitions(crumple_render PRIVATE
  OGRE_PLUGIN_DIR="${OGRE_PLUGIN_DIR}" OGRE_MEDIA_DIR="${OGRE_MEDIA_DIR}" CRUMPLE_FONT_DIR="${CRUMPLE_FONT_DIR}")
