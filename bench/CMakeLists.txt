# Benchmarks (Google Benchmark). Each compares with a baseline in the same run; the latest
# numbers and the machine they came from are in bench/README.md.
find_package(benchmark REQUIRED)

add_executable(bench_sim sim/SimBench.cpp)
target_link_libraries(bench_sim PRIVATE percept::sim percept::io benchmark::benchmark)
target_compile_definitions(bench_sim PRIVATE PERCEPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(bench_sim PRIVATE ${PERCEPT_WARNINGS})
