# Speed goals live here, not in timed tests. Run: build/release/bench/bench_engine --benchmark_min_time=0.2
add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE rheoshape_core benchmark::benchmark)
target_compile_definitions(bench_engine PRIVATE RHEOSHAPE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
rheoshape_warnings(bench_engine)
