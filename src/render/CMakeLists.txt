# The model loader has no Ogre dependency: headless runs, tests and the fuzz target use it alone.
add_library(crumple_model
  model.cpp
)
target_include_directories(crumple_model PUBLIC ${CMAKE_SOURCE_DIR}/include PRIVATE ${STB_IMAGE_DIR})
target_link_libraries(crumple_model PUBLIC crumple_warp glm::glm PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
