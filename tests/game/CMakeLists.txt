add_executable(game_tests
  track_test.cpp
  race_test.cpp
  controls_test.cpp
  session_test.cpp
  derby_test.cpp
  damage_aware_test.cpp
)
target_link_libraries(game_tests PRIVATE crumple_game GTest::gtest_main)
# Prefixed so that `ctest -R game` selects this module.
gtest_discover_tests(game_tests TEST_PREFIX "game.")
