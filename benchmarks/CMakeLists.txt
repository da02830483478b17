find_package(benchmark REQUIRED)

# Google Benchmark micro-benchmarks.
add_executable(bench_occupancy_grid bench_occupancy_grid.cpp)
target_link_libraries(bench_occupancy_grid PRIVATE srm_evaluation benchmark::benchmark)
srm_set_warnings(bench_occupancy_grid)
set_target_properties(bench_occupancy_grid PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
