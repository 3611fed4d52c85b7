add_library(crumple_physics
  world.cpp
  vehicle.cpp
  vehicle_drive.cpp
  vehicle_settings.cpp
  damage.cpp
  parts.cpp
  debris.cpp
  glass.cpp
)
target_include_directories(crumple_physics PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(crumple_physics PUBLIC glm::glm PRIVATE PkgConfig::ODE)
