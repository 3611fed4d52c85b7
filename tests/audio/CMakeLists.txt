# The audio module on its own: synthesized sounds, WAV files, the mixer rendering into a WAV in
# simulated time (OpenAL Soft's loopback device: no sound card needed).
add_executable(audio_tests audio_test.cpp)
target_include_directories(audio_tests PRIVATE ${CMAKE_SOURCE_DIR}/src/audio ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(audio_tests PRIVATE crumple_audio GTest::gtest_main)
gtest_discover_tests(audio_tests TEST_PREFIX "audio.")
