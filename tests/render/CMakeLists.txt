# The renderer in a real GL 3.3 window: screenshots, GPU buffers read back, HUD, shutdown. They need an
# X display (scripts/test runs ctest under xvfb-run) and fail, rather than skip, without one.
add_executable(render_gl_tests render_gl_tests.cpp)
target_include_directories(render_gl_tests PRIVATE ${STB_IMAGE_DIR})
target_link_libraries(render_gl_tests PRIVATE crumple_render ${STB_LIBRARY} GTest::gtest_main)
target_compile_definitions(render_gl_tests PRIVATE CRUMPLE_MEDIA_DIR="${CRUMPLE_MEDIA_DIR}"
  CRUMPLE_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
gtest_discover_tests(render_gl_tests TEST_PREFIX "render." PROPERTIES TIMEOUT 60)
