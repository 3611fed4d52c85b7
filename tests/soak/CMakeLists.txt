# The pile-up soak (2000 frames; CRUMPLE_SOAK_FRAMES=10000 for the long run). Links the app library
# for CarBodies, as the headless game does; needs no GL.
add_executable(soak_tests soak_test.cpp)
target_link_libraries(soak_tests PRIVATE crumple_app crumple_model GTest::gtest_main)
target_compile_definitions(soak_tests PRIVATE CRUMPLE_MEDIA_DIR="${CRUMPLE_MEDIA_DIR}")
add_dependencies(soak_tests car_models)
gtest_discover_tests(soak_tests TEST_PREFIX "soak." PROPERTIES LABELS soak TIMEOUT 900)
