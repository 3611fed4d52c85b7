# The network module: message formats, the ENet host, the server's and the client's side of a
# network race. Knows the game's plain structs, no Ogre.
pkg_check_modules(ENET REQUIRED IMPORTED_TARGET libenet)
find_package(ZLIB REQUIRED)
add_library(crumple_net
  protocol.cpp
  host.cpp
  server.cpp
  client.cpp
  prediction.cpp
)
target_include_directories(crumple_net PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(crumple_net PUBLIC crumple_game PRIVATE PkgConfig::ENET ZLIB::ZLIB)
