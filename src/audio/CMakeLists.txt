# Sound: synthesized voices mixed by OpenAL Soft, played or rendered into a WAV in simulated time.
add_library(crumple_audio
  synth.cpp
  wav.cpp
  mixer.cpp
)
target_include_directories(crumple_audio PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(crumple_audio PUBLIC crumple_files glm::glm PRIVATE PkgConfig::OPENAL)
