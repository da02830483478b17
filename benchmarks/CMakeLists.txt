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

# Side-by-side planner comparison (the paper's Table I): SRM on the exploration road map vs RRT*.
add_executable(srm_vs_rrtstar srm_vs_rrtstar.cpp)
target_link_libraries(srm_vs_rrtstar PRIVATE srm_planners srm_evaluation CLI11::CLI11)
srm_set_warnings(srm_vs_rrtstar)
set_target_properties(srm_vs_rrtstar PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Frontier detection along the scripted tour (the paper's Fig. 6): SRM with / without pruning vs WFD and naive.
add_executable(bench_frontiers bench_frontiers.cpp)
target_link_libraries(bench_frontiers PRIVATE srm_evaluation CLI11::CLI11)
srm_set_warnings(bench_frontiers)
set_target_properties(bench_frontiers PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Informative path optimization side by side (the paper's Fig. 9): input, PathSimplifier, NLopt, CEM.
add_executable(bench_path_optimization bench_path_optimization.cpp PathOptimizationReport.cpp)
target_link_libraries(bench_path_optimization PRIVATE srm_optimization srm_evaluation CLI11::CLI11)
srm_set_warnings(bench_path_optimization)
set_target_properties(bench_path_optimization PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# SRM vs OMPL planners with ompl::tools::Benchmark: one OMPL benchmark log per query (scripts/ompl_benchmark_db.sh).
add_executable(srm_ompl_benchmark ompl_benchmark.cpp OmplBenchmarkPlanners.cpp OmplBenchmarkExploration.cpp
    OmplBenchmarkStatic.cpp OmplBenchmarkSummary.cpp)
target_link_libraries(srm_ompl_benchmark PRIVATE srm_planners srm_evaluation CLI11::CLI11)
# The public real maps of --static (optional: skipped when the folder is absent, see ../shared/maps/real/SOURCES.md).
target_compile_definitions(srm_ompl_benchmark PRIVATE SRM_SHARED_MAPS_DIR="${PROJECT_SOURCE_DIR}/../shared/maps/real")
srm_set_warnings(srm_ompl_benchmark)
set_target_properties(srm_ompl_benchmark PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Full explorations (issue 6 section 6, the paper's Fig. 8 / Tables I and II): strategies x maps x seeds.
add_executable(bench_exploration bench_exploration.cpp)
target_link_libraries(bench_exploration PRIVATE srm_evaluation CLI11::CLI11)
srm_set_warnings(bench_exploration)
set_target_properties(bench_exploration PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Smoke runs, so that the benchmark programs keep working (ctest -L benchmark-smoke; timings here mean nothing).
if(SRM_BUILD_TESTS)
    add_test(NAME smoke_bench_occupancy_grid COMMAND bench_occupancy_grid --benchmark_min_time=0.001)
    add_test(NAME smoke_bench_roadmap COMMAND bench_roadmap --benchmark_min_time=0.001 --benchmark_filter=Query/300)
    add_test(NAME smoke_srm_vs_rrtstar COMMAND srm_vs_rrtstar --queries 2 --maps map1 --csv
        ${CMAKE_CURRENT_BINARY_DIR}/smoke_srm_vs_rrtstar.csv)
    add_test(NAME smoke_srm_vs_rrtstar_bad_option COMMAND srm_vs_rrtstar --fraction 2)
    add_test(NAME smoke_srm_vs_rrtstar_bad_map COMMAND srm_vs_rrtstar --maps map1,map9)
    set_tests_properties(smoke_srm_vs_rrtstar_bad_option smoke_srm_vs_rrtstar_bad_map PROPERTIES WILL_FAIL TRUE)
    set_tests_properties(smoke_bench_occupancy_grid smoke_bench_roadmap smoke_srm_vs_rrtstar
        smoke_srm_vs_rrtstar_bad_option smoke_srm_vs_rrtstar_bad_map PROPERTIES LABELS benchmark-smoke TIMEOUT 300)
    add_test(NAME smoke_bench_frontiers COMMAND bench_frontiers --maps map1 --stride 50 --csv
        ${CMAKE_CURRENT_BINARY_DIR}/smoke_frontiers.csv)
    add_test(NAME smoke_bench_frontiers_bad_option COMMAND bench_frontiers --seed -3)
    set_tests_properties(smoke_bench_frontiers_bad_option PROPERTIES WILL_FAIL TRUE)
    set_tests_properties(smoke_bench_frontiers smoke_bench_frontiers_bad_option PROPERTIES LABELS benchmark-smoke
        TIMEOUT 300)
    add_test(NAME smoke_bench_path_optimization COMMAND bench_path_optimization --paths 2 --maps map1 --fractions 0.3
        --cem-iterations 3 --csv ${CMAKE_CURRENT_BINARY_DIR}/smoke_path_optimization.csv)
    add_test(NAME smoke_bench_path_optimization_bad_option COMMAND bench_path_optimization --lambda -1)
    add_test(NAME smoke_bench_path_optimization_help COMMAND bench_path_optimization --help)
    add_test(NAME smoke_bench_path_optimization_bad_fraction COMMAND bench_path_optimization --fractions 0.2,1.5)
    add_test(NAME smoke_bench_path_optimization_bad_map COMMAND bench_path_optimization --maps map1,map9)
    set_tests_properties(smoke_bench_path_optimization_bad_option smoke_bench_path_optimization_bad_fraction
        smoke_bench_path_optimization_bad_map PROPERTIES WILL_FAIL TRUE)
    set_tests_properties(smoke_bench_path_optimization smoke_bench_path_optimization_bad_option
        smoke_bench_path_optimization_help smoke_bench_path_optimization_bad_fraction
        smoke_bench_path_optimization_bad_map PROPERTIES LABELS benchmark-smoke TIMEOUT 300)
    add_test(NAME smoke_bench_exploration COMMAND bench_exploration --maps map1 --seeds 1 --strategies srm,nearest
        --quiet --csv ${CMAKE_CURRENT_BINARY_DIR}/smoke_exploration.csv)
    # --ompl-log through Debian's ompl_benchmark_statistics: the database rows are the runs of the CSV.
    add_test(NAME smoke_bench_exploration_ompl_log COMMAND /usr/bin/python3
        ${PROJECT_SOURCE_DIR}/tests/cli/check_exploration_log.py $<TARGET_FILE:bench_exploration>
        ${PROJECT_SOURCE_DIR}/scripts/ompl_benchmark_db.sh ${CMAKE_CURRENT_BINARY_DIR}/smoke_exploration_ompl_log)
    # --shard: the merged shards' database rows are one process's (tests/cli/check_shards.py).
    add_test(NAME smoke_bench_exploration_shards COMMAND /usr/bin/python3
        ${PROJECT_SOURCE_DIR}/tests/cli/check_shards.py $<TARGET_FILE:bench_exploration> ${PROJECT_SOURCE_DIR}/scripts
        ${CMAKE_CURRENT_BINARY_DIR}/smoke_exploration_shards)
    add_test(NAME smoke_bench_exploration_bad_shard COMMAND bench_exploration --maps map1 --shard 3/2)
    add_test(NAME smoke_bench_exploration_bad_option COMMAND bench_exploration --strategies srm,frontier)
    add_test(NAME smoke_bench_exploration_bad_map COMMAND bench_exploration --maps map1,nowhere.png)
    add_test(NAME smoke_bench_exploration_ompl_log_is_a_file COMMAND bench_exploration --maps map1
        --ompl-log ${PROJECT_SOURCE_DIR}/CMakeLists.txt)
    add_test(NAME smoke_bench_exploration_help COMMAND bench_exploration --help)
    add_test(NAME smoke_bench_exploration_bad_seeds COMMAND bench_exploration --seeds -3)
    add_test(NAME smoke_bench_exploration_bad_resolution COMMAND bench_exploration --resolution nan)
    set_tests_properties(smoke_bench_exploration_bad_option smoke_bench_exploration_bad_seeds
        smoke_bench_exploration_bad_resolution smoke_bench_exploration_bad_map
        smoke_bench_exploration_ompl_log_is_a_file smoke_bench_exploration_bad_shard PROPERTIES WILL_FAIL TRUE)
    set_tests_properties(smoke_bench_exploration smoke_bench_exploration_ompl_log smoke_bench_exploration_shards
        smoke_bench_exploration_bad_shard smoke_bench_exploration_bad_map
        smoke_bench_exploration_ompl_log_is_a_file smoke_bench_exploration_bad_option smoke_bench_exploration_help
        smoke_bench_exploration_bad_seeds smoke_bench_exploration_bad_resolution PROPERTIES
        LABELS benchmark-smoke TIMEOUT 300)
    add_test(NAME smoke_srm_ompl_benchmark COMMAND srm_ompl_benchmark --maps map1 --queries 1 --runs 1 --time 0.1
        --out ${CMAKE_CURRENT_BINARY_DIR}/smoke_ompl_benchmark)
    add_test(NAME smoke_srm_ompl_benchmark_bad_option COMMAND srm_ompl_benchmark --maps map9 --out
        ${CMAKE_CURRENT_BINARY_DIR}/smoke_ompl_benchmark_bad)
    add_test(NAME smoke_srm_ompl_benchmark_help COMMAND srm_ompl_benchmark --help)
    add_test(NAME smoke_srm_ompl_benchmark_bad_runs COMMAND srm_ompl_benchmark --runs -3 --out
        ${CMAKE_CURRENT_BINARY_DIR}/smoke_ompl_benchmark_bad)
    add_test(NAME smoke_srm_ompl_benchmark_bad_time COMMAND srm_ompl_benchmark --time inf --out
        ${CMAKE_CURRENT_BINARY_DIR}/smoke_ompl_benchmark_bad)
    add_test(NAME smoke_srm_ompl_benchmark_bad_planner COMMAND srm_ompl_benchmark --planners SRM,RRT --out
        ${CMAKE_CURRENT_BINARY_DIR}/smoke_ompl_benchmark_bad)
    set_tests_properties(smoke_srm_ompl_benchmark_bad_option smoke_srm_ompl_benchmark_bad_runs
        smoke_srm_ompl_benchmark_bad_time smoke_srm_ompl_benchmark_bad_planner PROPERTIES WILL_FAIL TRUE)
    set_tests_properties(smoke_srm_ompl_benchmark smoke_srm_ompl_benchmark_bad_option smoke_srm_ompl_benchmark_help
        smoke_srm_ompl_benchmark_bad_runs smoke_srm_ompl_benchmark_bad_time smoke_srm_ompl_benchmark_bad_planner
        PROPERTIES LABELS benchmark-smoke TIMEOUT 300)
    add_test(NAME smoke_srm_ompl_benchmark_static COMMAND srm_ompl_benchmark --problems grid_walls,circles,map1
        --queries 1 --runs 1 --time 0.1 --warmup 2 --out ${CMAKE_CURRENT_BINARY_DIR}/smoke_ompl_benchmark_static
        --csv ${CMAKE_CURRENT_BINARY_DIR}/smoke_ompl_benchmark_static.csv)
    add_test(NAME smoke_srm_ompl_benchmark_static_bad_option COMMAND srm_ompl_benchmark --static --maps map1 --out
        ${CMAKE_CURRENT_BINARY_DIR}/smoke_ompl_benchmark_static_bad)
    set_tests_properties(smoke_srm_ompl_benchmark_static_bad_option PROPERTIES WILL_FAIL TRUE)
    set_tests_properties(smoke_srm_ompl_benchmark_static smoke_srm_ompl_benchmark_static_bad_option PROPERTIES
        LABELS benchmark-smoke TIMEOUT 300)
endif()
