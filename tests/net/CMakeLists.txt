add_executable(net_tests protocol_test.cpp server_test.cpp)
target_link_libraries(net_tests PRIVATE crumple_net GTest::gtest_main)
# Prefixed so that `ctest -R net` selects this module.
gtest_discover_tests(net_tests TEST_PREFIX "net.")

if(CRUMPLE_SERVER_ONLY)  # the races need the game's client
  return()
endif()
# Network races through the real binary on loopback: server and clients as processes, a lossy UDP
# relay in the test, every process under a deadline.
add_executable(net_race_tests net_race_test.cpp)
target_link_libraries(net_race_tests PRIVATE crumple_net nlohmann_json::nlohmann_json GTest::gtest_main Threads::Threads)
target_compile_definitions(net_race_tests PRIVATE CRUMPLE_EXE="$<TARGET_FILE:crumple>"
  CRUMPLE_SERVER_EXE="$<TARGET_FILE:crumple-server>")
add_dependencies(net_race_tests crumple crumple-server)
gtest_discover_tests(net_race_tests TEST_PREFIX "net.race." PROPERTIES TIMEOUT 300)
