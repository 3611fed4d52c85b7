# The glTF-to-body fuzz target, a project of its own: it needs clang's libFuzzer, and compiles only
# the model loader and the warp module (no Ogre, no ODE). Built and run by scripts/fuzz.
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

file(GLOB WARP_SOURCES CONFIGURE_DEPENDS ${CRUMPLE_ROOT}/src/warp/*.cpp)
file(GLOB MODEL_SOURCES CONFIGURE_DEPENDS ${CRUMPLE_ROOT}/src/model/*.cpp)
add_executable(gltf_body_fuzzer gltf_body_fuzzer.cpp tinygltf_impl.cpp ${MODEL_SOURCES} ${WARP_SOURCES})
target_include_directories(gltf_body_fuzzer PRIVATE ${CRUMPLE_ROOT}/include ${STB_IMAGE_DIR})
target_compile_options(gltf_body_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer)
target_link_options(gltf_body_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(gltf_body_fuzzer PRIVATE glm::glm nlohmann_json::nlohmann_json ${STB_LIBRARY})

add_executable(make_seeds make_seeds.cpp)
target_include_directories(make_seeds PRIVATE ${STB_IMAGE_DIR})
target_link_libraries(make_seeds PRIVATE nlohmann_json::nlohmann_json ${STB_LIBRARY})
