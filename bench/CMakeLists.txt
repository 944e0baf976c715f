find_package(benchmark REQUIRED)

# Google Benchmark suite of the hot stages (particle-steps per second over particle counts).
# Run: build/bench/mixsph_bench_stages [--benchmark_filter=...]
add_executable(mixsph_bench_stages bench_stages.cpp)
target_link_libraries(mixsph_bench_stages PRIVATE mixsph_io benchmark::benchmark)
