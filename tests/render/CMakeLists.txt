# The generated cars and media/*.glb: sizes, parts, materials and the glTF validator's core rules.
add_executable(car_model_tests car_model_tests.cpp)
target_link_libraries(car_model_tests PRIVATE crumple_model crumple_car_shape nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(car_model_tests PRIVATE CRUMPLE_MEDIA_DIR="${CRUMPLE_MEDIA_DIR}")
add_dependencies(car_model_tests car_models)
gtest_discover_tests(car_model_tests)

# The Khronos glTF validator (npm gltf-validator 2.0.0-dev.3.10, which scripts/test installs into the
# build tree) on every generated model: 0 errors. Skipped when node or the package is missing.
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  set(media_models)
  foreach(model IN ITEMS car car_hi sedan pickup)
    list(APPEND media_models ${CRUMPLE_MEDIA_DIR}/${model}.glb)
  endforeach()
  add_test(NAME gltf_validator COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/validate_gltf.mjs
           ${CMAKE_BINARY_DIR}/gltf-validator/node_modules ${media_models})
  set_tests_properties(gltf_validator PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()

# The renderer in a real GL 3.3 window: screenshots, GPU buffers read back, HUD, shutdown. They need an
# X display (scripts/test runs ctest under xvfb-run) and fail, rather than skip, without one.
add_executable(render_gl_tests render_gl_tests.cpp)
target_include_directories(render_gl_tests PRIVATE ${STB_IMAGE_DIR})
target_link_libraries(render_gl_tests PRIVATE crumple_render ${STB_LIBRARY} GTest::gtest_main)
target_compile_definitions(render_gl_tests PRIVATE CRUMPLE_MEDIA_DIR="${CRUMPLE_MEDIA_DIR}"
  CRUMPLE_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
gtest_discover_tests(render_gl_tests TEST_PREFIX "render." PROPERTIES TIMEOUT 60)

# The wear colours' scrape marks on the CPU alone (no display).
add_executable(body_wear_tests body_wear_test.cpp)
target_link_libraries(body_wear_tests PRIVATE crumple_render GTest::gtest_main)
gtest_discover_tests(body_wear_tests TEST_PREFIX "render.")
