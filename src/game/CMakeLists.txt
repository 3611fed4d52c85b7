add_library(crumple_game
  track.cpp
  race.cpp
  derby.cpp
  drivers.cpp
  session.cpp
  controls.cpp
)
target_include_directories(crumple_game PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(crumple_game PUBLIC crumple_physics glm::glm)
