# tools: programs that generate media at build time

# The procedural car body and its .glb writer (shared by make_car_model and the model tests).
# Header-only use of warp::SurfaceMesh, so no link to crumple_warp.
add_library(crumple_car_shape STATIC car_shape.cpp car_model_file.cpp)
target_include_directories(crumple_car_shape PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/include
  PRIVATE ${STB_IMAGE_DIR})
target_link_libraries(crumple_car_shape PUBLIC glm::glm PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)

# Cars shaped like users' glTF exports (other axes and units, own wheels, seats, mirrored halves), for
# the tests and the README's screenshot.
add_library(crumple_export_cars STATIC export_cars.cpp)
target_include_directories(crumple_export_cars PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${CMAKE_SOURCE_DIR}/include ${STB_IMAGE_DIR})
target_link_libraries(crumple_export_cars PUBLIC glm::glm PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
add_executable(make_export_car make_export_car.cpp)
target_link_libraries(make_export_car PRIVATE crumple_export_cars)

add_executable(make_car_model make_car_model.cpp)
target_link_libraries(make_car_model PRIVATE crumple_car_shape)

# media/car.glb (the default hatchback), media/car_hi.glb (the heavy one for benchmarks) and the other
# body styles, rebuilt by a plain build whenever the generator changes.
set(car_model_files)
foreach(model_style_vertices IN ITEMS "car:hatchback:60000" "car_hi:hatchback:240000" "sedan:sedan:60000"
                                      "pickup:pickup:60000")
  string(REPLACE ":" ";" model_style_vertices ${model_style_vertices})
  list(GET model_style_vertices 0 model_name)
  list(GET model_style_vertices 1 style)
  list(GET model_style_vertices 2 vertices)
  set(model_file ${CRUMPLE_MEDIA_DIR}/${model_name}.glb)
  add_custom_command(OUTPUT ${model_file}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CRUMPLE_MEDIA_DIR}
    COMMAND make_car_model ${model_file} ${style} ${vertices}
    DEPENDS make_car_model
    COMMENT "Generating ${model_name}.glb (${style}, ${vertices} vertices)"
    VERBATIM)
  list(APPEND car_model_files ${model_file})
endforeach()
add_custom_target(car_models ALL DEPENDS ${car_model_files})
# The built-in cars are the installed game's media (the benchmark's heavy body stays in the build).
list(REMOVE_ITEM car_model_files ${CRUMPLE_MEDIA_DIR}/car_hi.glb)
install(FILES ${car_model_files} DESTINATION ${CRUMPLE_INSTALL_MEDIA_DIR})

# Counts near-black pixels in a screenshot against a reference (inside-out shading checks).
add_executable(dark_pixels dark_pixels.cpp)
target_include_directories(dark_pixels PRIVATE ${STB_IMAGE_DIR})
