# Bounded reading and atomic writing of files: no GL, no physics.
add_executable(files_tests files_test.cpp)
target_include_directories(files_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(files_tests PRIVATE crumple_files GTest::gtest_main)
gtest_discover_tests(files_tests TEST_PREFIX "files.")
