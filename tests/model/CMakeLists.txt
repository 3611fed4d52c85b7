# Model loader, car fitting, sidecar and the procedural car body: no Ogre, no GL.
add_executable(model_tests model_tests.cpp car_fit_test.cpp lod_test.cpp)
target_include_directories(model_tests PRIVATE ${STB_IMAGE_DIR})
target_link_libraries(model_tests PRIVATE crumple_model crumple_car_shape crumple_export_cars nlohmann_json::nlohmann_json
  ${STB_LIBRARY} GTest::gtest_main)
gtest_discover_tests(model_tests)

