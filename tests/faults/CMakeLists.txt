# Runtime faults end to end (physics event -> CarBodies -> body -> report) and the fuzzer's findings
# in tests/data/fuzz/ through the loader-to-body path and the file decoders; no GL.
add_executable(faults_tests faults_test.cpp model_regression_test.cpp decoder_regression_test.cpp)
target_link_libraries(faults_tests PRIVATE crumple_app crumple_model nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(faults_tests PRIVATE CRUMPLE_MEDIA_DIR="${CRUMPLE_MEDIA_DIR}"
  CRUMPLE_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data")
add_dependencies(faults_tests car_models)
gtest_discover_tests(faults_tests TEST_PREFIX "faults.")
