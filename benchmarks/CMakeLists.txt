find_package(benchmark REQUIRED)

# Google Benchmark micro-benchmarks.
add_executable(bench_occupancy_grid bench_occupancy_grid.cpp)
target_link_libraries(bench_occupancy_grid PRIVATE srm_evaluation benchmark::benchmark)
srm_set_warnings(bench_occupancy_grid)
set_target_properties(bench_occupancy_grid PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(bench_roadmap bench_roadmap.cpp)
target_link_libraries(bench_roadmap PRIVATE srm_evaluation benchmark::benchmark)
srm_set_warnings(bench_roadmap)
set_target_properties(bench_roadmap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
