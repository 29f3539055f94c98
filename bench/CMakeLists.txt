# rockdem_bench: Google Benchmark program timing World::step (see bench_step.cpp, docs/performance.md).
# Built with -DROCKDEM_BUILD_BENCH=ON; run through bench/run_bench.sh.
find_package(benchmark REQUIRED)

add_executable(rockdem_bench
  bench_step.cpp
  packing.cpp       # the deterministic "drop and roll" specimens (a stand-in for issue 4's generator)
)
target_link_libraries(rockdem_bench PRIVATE rockdem::core benchmark::benchmark)
target_include_directories(rockdem_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
rockdem_set_warnings(rockdem_bench)

# rockdem_ceiling: this machine's memory bandwidth and arithmetic rates (docs/performance.md, "Where the time goes and the ceiling").
add_executable(rockdem_ceiling ceiling.cpp)
rockdem_set_warnings(rockdem_ceiling)
