# The app as a library (tests link it), and the crumple executable on top.
add_library(crumple_app
  options.cpp
  report.cpp
  car_bodies.cpp
  car_setup.cpp
  visuals.cpp
  player_input.cpp
  game.cpp
  net_game.cpp
)
target_include_directories(crumple_app PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(crumple_app PUBLIC crumple_game crumple_render crumple_warp crumple_net
  PRIVATE glfw nlohmann_json::nlohmann_json)
target_compile_definitions(crumple_app PRIVATE CRUMPLE_MEDIA_DIR="${CRUMPLE_MEDIA_DIR}")

add_executable(crumple main.cpp)
target_link_libraries(crumple PRIVATE crumple_app)
add_dependencies(crumple car_models)
