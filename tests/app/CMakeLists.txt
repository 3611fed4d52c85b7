add_executable(app_tests
  options_test.cpp
  settings_test.cpp
  replay_test.cpp
  report_test.cpp
  car_bodies_test.cpp
  effects_feed_test.cpp
  memory_test.cpp
  crash_camera_test.cpp
  car_setup_test.cpp
)
target_include_directories(app_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(app_tests PRIVATE crumple_app crumple_export_cars nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(app_tests PRIVATE CRUMPLE_MEDIA_DIR="${CRUMPLE_MEDIA_DIR}")
add_dependencies(app_tests car_models)
# Prefixed so that `ctest -R app` selects this module.
gtest_discover_tests(app_tests TEST_PREFIX "app.")

# The command line is part of the contract: these run the real binary (headless, but for one
# windowed race under the display scripts/test provides).
add_executable(app_cli_tests cli_test.cpp play_test.cpp derby_cli_test.cpp hostile_input_test.cpp)
target_include_directories(app_cli_tests PRIVATE ${STB_IMAGE_DIR} ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(app_cli_tests PRIVATE crumple_export_cars crumple_app crumple_audio nlohmann_json::nlohmann_json ${STB_LIBRARY}
  GTest::gtest_main)
target_compile_definitions(app_cli_tests PRIVATE CRUMPLE_EXE="$<TARGET_FILE:crumple>")
add_dependencies(app_cli_tests crumple)
gtest_discover_tests(app_cli_tests TEST_PREFIX "app.cli." PROPERTIES TIMEOUT 120)

# `cmake --install` gives a game that runs from its prefix (docs/CONTRACT.md, Commands).
add_test(NAME app.install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(app.install PROPERTIES TIMEOUT 120)
