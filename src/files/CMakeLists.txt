# Files the game is given and files it writes: bounded reading of regular files only, and outputs
# that replace an existing file only once they are complete. Every module that touches files uses it.
add_library(crumple_files
  bounded_read.cpp
  atomic_output.cpp
)
target_include_directories(crumple_files PUBLIC ${CMAKE_SOURCE_DIR}/include)
