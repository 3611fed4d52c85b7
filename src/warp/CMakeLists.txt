add_library(crumple_warp
  warp.cpp
  core.cpp
  paper.cpp
  crush.cpp
  folds.cpp
  settings.cpp
  grid.cpp
  topology.cpp
  dirty.cpp
  reorder.cpp
)
target_include_directories(crumple_warp PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(crumple_warp PUBLIC glm::glm)
