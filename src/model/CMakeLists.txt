# The car model module: tinygltf + GLM, no Ogre, no ODE. Loads and validates glTF, fits the car
# (orientation, units, its own wheels, refinement, collision boxes) and reads the sidecar. The
# headless game, the renderer, tests and the fuzz target use it.
add_library(crumple_model
  model.cpp
  car_fit.cpp
  refine.cpp
  sidecar.cpp
  lod.cpp
  inner_shell.cpp
)
target_include_directories(crumple_model PUBLIC ${CMAKE_SOURCE_DIR}/include PRIVATE ${STB_IMAGE_DIR})
# libstb (which libtinygltf itself links) for stbi_info_from_memory: image sizes are checked before decoding.
find_library(STB_LIBRARY stb REQUIRED)
find_package(meshoptimizer REQUIRED)
target_link_libraries(crumple_model PUBLIC crumple_warp crumple_files glm::glm
  PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json ${STB_LIBRARY} meshoptimizer::meshoptimizer)
