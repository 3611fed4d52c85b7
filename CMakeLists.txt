cmake_minimum_required(VERSION 3.20)
project(Crumple VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CRUMPLE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The dedicated server (crumple-server) needs no graphics or sound: with this ON, or when Ogre, GLFW
# or OpenAL is missing, only it, the modules it is made of and their tests are built.
option(CRUMPLE_SERVER_ONLY "Build only crumple-server: no Ogre, GLFW or OpenAL" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CRUMPLE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies: all from Debian packages, nothing downloaded.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(glm REQUIRED CONFIG)
find_package(TinyGLTF REQUIRED CONFIG)
find_package(nlohmann_json REQUIRED CONFIG)
find_path(STB_IMAGE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_package(Threads REQUIRED)
if(NOT CRUMPLE_SERVER_ONLY)
  find_package(OGRE 1.12 CONFIG COMPONENTS RTShaderSystem Overlay)
  find_package(glfw3 3.3 CONFIG)
  pkg_check_modules(OPENAL IMPORTED_TARGET openal)
  if(NOT (OGRE_FOUND AND glfw3_FOUND AND OPENAL_FOUND))
    # Not into the cache: once the libraries are installed, the next configure builds the game again.
    message(STATUS "Ogre, GLFW or OpenAL not found: building crumple-server only")
    set(CRUMPLE_SERVER_ONLY ON)
  endif()
endif()

set(CRUMPLE_MEDIA_DIR "${CMAKE_SOURCE_DIR}/media")
# Installed: PREFIX/bin/crumple finds its cars in PREFIX/share/crumple/media (relative to itself).
include(GNUInstallDirs)
set(CRUMPLE_INSTALL_MEDIA_DIR "${CMAKE_INSTALL_DATADIR}/crumple/media")

add_subdirectory(tools)
add_subdirectory(src/warp)
add_subdirectory(src/physics)
add_subdirectory(src/model)
if(NOT CRUMPLE_SERVER_ONLY)
  add_subdirectory(src/render)
  add_subdirectory(src/audio)
endif()
add_subdirectory(src/game)
add_subdirectory(src/net)
add_subdirectory(src/app)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED CONFIG)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
find_package(benchmark CONFIG)
if(benchmark_FOUND AND NOT CRUMPLE_SERVER_ONLY)
  add_subdirectory(bench)
endif()

# cpack -G DEB: a Debian package of the game; its library dependencies come from dpkg-shlibdeps.
set(CPACK_PACKAGE_NAME crumple)
set(CPACK_PACKAGE_CONTACT "Crumple developers <crumple@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Racing demo with deformable car bodies")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The HUD's font and the renderer's shader library are read at run time, not linked.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core, libogre1.12.10, libgl1-mesa-dri")
set(CPACK_DEBIAN_PACKAGE_SECTION games)
include(CPack)
