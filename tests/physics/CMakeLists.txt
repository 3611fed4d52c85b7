add_executable(physics_tests
  world_test.cpp
  damage_test.cpp
  parts_test.cpp
  vehicle_settings_test.cpp
  vocab_test.cpp
)
target_link_libraries(physics_tests PRIVATE crumple_physics GTest::gtest_main)
gtest_discover_tests(physics_tests)
