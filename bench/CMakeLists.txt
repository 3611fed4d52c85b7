# Benchmarks are programs of their own; scripts/bench runs them.

# warp: one dent, indexed vs brute force, 10k..400k vertices (Google Benchmark JSON via --benchmark_out).
add_executable(warp_bench warp_bench.cpp)
target_link_libraries(warp_bench PRIVATE crumple_warp benchmark::benchmark)
