# The fuzz targets, a project of its own: it needs clang's libFuzzer, and compiles the game's
# modules without Ogre (glTF to body, the replay reader, the sidecar and settings parsers, the
# network message decoder). Built and run by scripts/fuzz.
cmake_minimum_required(VERSION 3.20)
project(CrumpleFuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

get_filename_component(CRUMPLE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
find_package(glm REQUIRED CONFIG)
find_package(nlohmann_json REQUIRED CONFIG)
find_path(STB_IMAGE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
find_package(PkgConfig REQUIRED)

pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(ENET REQUIRED IMPORTED_TARGET libenet)
find_package(ZLIB REQUIRED)
find_package(glfw3 3.3 REQUIRED CONFIG)
find_package(Threads REQUIRED)
find_package(meshoptimizer REQUIRED)  # model's levels of detail

set(FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
# The game's code under test, instrumented for coverage once and shared by every target.
foreach(module files warp model physics game net)
  file(GLOB sources CONFIGURE_DEPENDS ${CRUMPLE_ROOT}/src/${module}/*.cpp)
  list(APPEND CORE_SOURCES ${sources})
endforeach()
list(APPEND CORE_SOURCES tinygltf_impl.cpp ${CRUMPLE_ROOT}/src/app/replay.cpp ${CRUMPLE_ROOT}/src/app/user_settings.cpp
  ${CRUMPLE_ROOT}/src/app/player_input.cpp ${CRUMPLE_ROOT}/src/app/options.cpp)
add_library(crumple_fuzz_core STATIC ${CORE_SOURCES})
target_include_directories(crumple_fuzz_core PUBLIC ${CRUMPLE_ROOT}/include PRIVATE ${CRUMPLE_ROOT}/src/app ${STB_IMAGE_DIR})
target_compile_options(crumple_fuzz_core PRIVATE -fsanitize=fuzzer-no-link ${FUZZ_FLAGS})
target_compile_definitions(crumple_fuzz_core PRIVATE CRUMPLE_MEDIA_DIR="${CRUMPLE_ROOT}/media"
  CRUMPLE_INSTALLED_MEDIA_DIR="share/crumple/media")
target_link_libraries(crumple_fuzz_core PUBLIC glm::glm nlohmann_json::nlohmann_json ${STB_LIBRARY} PkgConfig::ODE
  PkgConfig::ENET ZLIB::ZLIB glfw Threads::Threads meshoptimizer::meshoptimizer)

# One target per decoder: bytes in, a refusal or a value within the contract's ranges out.
foreach(target gltf_body_fuzzer replay_fuzzer sidecar_fuzzer settings_fuzzer net_message_fuzzer)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer ${FUZZ_FLAGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer ${FUZZ_FLAGS})
  target_link_libraries(${target} PRIVATE crumple_fuzz_core)
endforeach()

add_executable(make_decoder_seeds make_decoder_seeds.cpp)
target_link_options(make_decoder_seeds PRIVATE -fsanitize=fuzzer-no-link ${FUZZ_FLAGS})
target_link_libraries(make_decoder_seeds PRIVATE crumple_fuzz_core)

add_executable(make_seeds make_seeds.cpp)
target_include_directories(make_seeds PRIVATE ${STB_IMAGE_DIR})
target_link_libraries(make_seeds PRIVATE nlohmann_json::nlohmann_json ${STB_LIBRARY})
