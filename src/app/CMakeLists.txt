# The app in two libraries (tests link them) and the executables on top.
# crumple_core: what a run needs without a window or sound (options, cars and their bodies, the
# report, serving a network race); crumple-server is made of it alone.
add_library(crumple_core
  options.cpp
  report.cpp
  race_report.cpp
  car_bodies.cpp
  worker_pool.cpp
  car_setup.cpp
  net_serve.cpp
)
target_include_directories(crumple_core PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(crumple_core PUBLIC crumple_game crumple_model crumple_warp crumple_net
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(crumple_core PRIVATE CRUMPLE_MEDIA_DIR="${CRUMPLE_MEDIA_DIR}"
  CRUMPLE_INSTALLED_MEDIA_DIR="${CRUMPLE_INSTALL_MEDIA_DIR}")

add_executable(crumple-server server_main.cpp server_options.cpp)
target_link_libraries(crumple-server PRIVATE crumple_core)
add_dependencies(crumple-server car_models)
install(TARGETS crumple-server RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(CRUMPLE_SERVER_ONLY)
  return()
endif()

# The game: the loop (loop.cpp) over a stack of screens: menu, race, pause and results, instant replay,
# a network player's race; the network runs (net_game.cpp).
add_library(crumple_app
  visuals.cpp
  effects_feed.cpp
  player_input.cpp
  replay.cpp
  user_settings.cpp
  loop.cpp
  frame_turns.cpp
  frame_profile.cpp
  race_simulation.cpp
  race_view.cpp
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
target_link_libraries(crumple_app PUBLIC crumple_core crumple_render crumple_audio
  PRIVATE glfw nlohmann_json::nlohmann_json Threads::Threads)

add_executable(crumple main.cpp)
target_link_libraries(crumple PRIVATE crumple_app)
add_dependencies(crumple car_models)
install(TARGETS crumple RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
