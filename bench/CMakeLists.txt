# Benchmarks are programs of their own; scripts/bench runs them.

# warp: one dent, indexed vs brute force, 10k..400k vertices (Google Benchmark JSON via --benchmark_out).
add_executable(warp_bench warp_bench.cpp)
target_link_libraries(warp_bench PRIVATE crumple_warp benchmark::benchmark)

# fps: the game itself, deformation on / off / naive, alternated (it runs the crumple binary; see the
# comment at the top of fps_bench.cpp for fps.json).
add_executable(fps_bench fps_bench.cpp)
target_link_libraries(fps_bench PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(fps_bench crumple)

# net: a server and its clients on loopback, bandwidth, latency to the dent and CPU per client
# against the same race on one machine (see the comment at the top of net_bench.cpp for net.json).
add_executable(net_bench net_bench.cpp)
target_link_libraries(net_bench PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(net_bench crumple)

# budget: the deformation's per-frame cost headless (the game's deform.frame_ms and frame_cpu_ms),
# body by body, and the 100k dent over its floor; added to fps.json (see the top of budget_bench.cpp).
add_executable(budget_bench budget_bench.cpp)
target_link_libraries(budget_bench PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(budget_bench crumple)

# redraw_replay: one headless run's crush redraws replayed on one thread, least of N (see its top).
add_executable(redraw_replay redraw_replay.cpp)
target_link_libraries(redraw_replay PRIVATE crumple_app)

# wear: the wear colours' scrape marks and redraw on media/car_hi.glb (see the top of wear_bench.cpp).
add_executable(wear_bench wear_bench.cpp)
target_link_libraries(wear_bench PRIVATE crumple_core crumple_render benchmark::benchmark)
target_compile_definitions(wear_bench PRIVATE CRUMPLE_MEDIA_DIR="${CRUMPLE_MEDIA_DIR}")
add_dependencies(wear_bench car_models)
