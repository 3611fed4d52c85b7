# One folder of tests per module, each linking that module's library; soak and faults drive the
# whole pipeline (physics -> warp) through the app library, and app.cli runs the executable.
set(suites files warp physics model render game audio app net soak faults)
if(CRUMPLE_SERVER_ONLY)  # the modules crumple-server is made of
  set(suites files warp physics model game net)
endif()
foreach(suite ${suites})
  add_subdirectory(${suite})
endforeach()
