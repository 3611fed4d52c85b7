add_executable(warp_tests
  settings_test.cpp
  paper_test.cpp
  body_test.cpp
  equivalence_test.cpp
  welds_normals_test.cpp
  dirty_reorder_test.cpp
  bad_input_test.cpp
  crush_test.cpp
  folds_test.cpp
)
# src/warp for the internal DirtyVertexSet, whose coalescing rule is tested directly.
target_include_directories(warp_tests PRIVATE ${CMAKE_SOURCE_DIR}/src/warp)
target_link_libraries(warp_tests PRIVATE crumple_warp GTest::gtest_main)
# Prefixed so that `ctest -R warp` selects this module.
gtest_discover_tests(warp_tests TEST_PREFIX "warp.")
