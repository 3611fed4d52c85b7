# One folder of tests per module, each linking that module's library; soak and faults drive the
# whole pipeline (physics -> warp) through the app library, and app.cli runs the executable.
foreach(suite warp physics model render game audio app net soak faults)
  add_subdirectory(${suite})
endforeach()
