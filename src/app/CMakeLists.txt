# The app as a library (tests link it), and the crumple executable on top. The run is one loop
# (loop.cpp) over a stack of screens: menu, race, pause and results, instant replay.
add_library(crumple_app
  options.cpp
  report.cpp
  car_bodies.cpp
  worker_pool.cpp
  car_setup.cpp
  visuals.cpp
  effects_feed.cpp
  player_input.cpp
  replay.cpp
  user_settings.cpp
  loop.cpp
  frame_turns.cpp
  race_screen.cpp
  race_history.cpp
  sound_feed.cpp
  menu_screen.cpp
  pause_screen.cpp
  replay_screen.cpp
  game.cpp
  net_game.cpp
)
target_include_directories(crumple_app PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(crumple_app PUBLIC crumple_game crumple_render crumple_warp crumple_audio crumple_net
  PRIVATE glfw nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(crumple_app PRIVATE CRUMPLE_MEDIA_DIR="${CRUMPLE_MEDIA_DIR}")

add_executable(crumple main.cpp)
target_link_libraries(crumple PRIVATE crumple_app)
add_dependencies(crumple car_models)
