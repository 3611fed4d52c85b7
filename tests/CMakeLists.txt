# One folder of tests per module; each links the module's library, never the app.
foreach(module warp physics render game app soak faults)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
