find_package(GTest REQUIRED)
include(GoogleTest)

# srm_add_test(<name> <source> <libs>...): one GoogleTest executable per class under test.
function(srm_add_test name source)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${name} PRIVATE
        SRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        SRM_SHARED_MAPS_DIR="${PROJECT_SOURCE_DIR}/../shared/maps/real")
    srm_set_warnings(${name})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

# srm_add_integration_test(<name> <source> <libs>...): as srm_add_test, labelled "integration" (Release CI run only).
function(srm_add_integration_test name source)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
    srm_set_warnings(${name})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 600)
endfunction()

# core
srm_add_test(test_GridGeometry unit/core/test_GridGeometry.cpp srm_core)
srm_add_test(test_RayTracing unit/core/test_RayTracing.cpp srm_core)
srm_add_test(test_OccupancyGrid unit/core/test_OccupancyGrid.cpp srm_core)
srm_add_test(test_DistanceField unit/core/test_DistanceField.cpp srm_core)
srm_add_test(test_Image unit/core/test_Image.cpp srm_core)
srm_add_test(test_MapIO unit/core/test_MapIO.cpp srm_core)
srm_add_test(test_LabelMap unit/core/test_LabelMap.cpp srm_core)
srm_add_test(test_RealMaps unit/core/test_RealMaps.cpp srm_core)

srm_add_test(test_RoadMapGraph unit/core/test_RoadMapGraph.cpp srm_core)
srm_add_test(test_RoadMapSearch unit/core/test_RoadMapSearch.cpp srm_core)
srm_add_test(test_RoadMapGrowth unit/core/test_RoadMapGrowth.cpp srm_core)
srm_add_test(test_RoadMapIO unit/core/test_RoadMapIO.cpp srm_core)
srm_add_test(test_RoadMapJournal unit/core/test_RoadMapJournal.cpp srm_core)
srm_add_test(test_GridSearch unit/core/test_GridSearch.cpp srm_core)
srm_add_test(test_FrontierDetector unit/core/test_FrontierDetector.cpp srm_core)
srm_add_test(test_SrmFrontierDetector unit/core/test_SrmFrontierDetector.cpp srm_core)
srm_add_test(test_SrmFrontierPruning unit/core/test_SrmFrontierPruning.cpp srm_core)
srm_add_test(test_WavefrontFrontierDetector unit/core/test_WavefrontFrontierDetector.cpp srm_core)
srm_add_test(test_SemanticMap unit/core/test_SemanticMap.cpp srm_core)

# planners
srm_add_test(test_GridValidityChecker unit/planners/test_GridValidityChecker.cpp srm_planners)
srm_add_test(test_FootprintValidityChecker unit/planners/test_FootprintValidityChecker.cpp srm_planners)
srm_add_test(test_GridSetup unit/planners/test_GridSetup.cpp srm_planners)
srm_add_test(test_ExplorationStrategyTsp unit/planners/test_ExplorationStrategyTsp.cpp srm_planners)
srm_add_test(test_ExplorationStrategy unit/planners/test_ExplorationStrategy.cpp srm_planners)
srm_add_test(test_ExplorationStrategySrm unit/planners/test_ExplorationStrategySrm.cpp srm_planners)
srm_add_test(test_SRMQueries unit/planners/test_SRMQueries.cpp srm_planners srm_optimization srm_evaluation)
srm_add_test(test_SRMLifecycle unit/planners/test_SRMLifecycle.cpp srm_planners srm_optimization srm_evaluation)
srm_add_test(test_SRMRoadMap unit/planners/test_SRMRoadMap.cpp srm_planners srm_optimization srm_evaluation)
srm_add_test(test_SRMOptimality unit/planners/test_SRMOptimality.cpp srm_planners srm_optimization srm_evaluation)
srm_add_test(test_SRMParameters unit/planners/test_SRMParameters.cpp srm_planners srm_optimization srm_evaluation)
srm_add_test(test_SRMBorrowed unit/planners/test_SRMBorrowed.cpp srm_planners srm_optimization srm_evaluation)

# optimization
srm_add_test(test_PathReward unit/optimization/test_PathReward.cpp srm_optimization srm_evaluation)
srm_add_test(test_InformationObjective unit/optimization/test_InformationObjective.cpp srm_optimization srm_evaluation)
srm_add_test(test_CEMPathOptimizer unit/optimization/test_CEMPathOptimizer.cpp srm_optimization srm_evaluation)
srm_add_test(test_NLoptPathOptimizer unit/optimization/test_NLoptPathOptimizer.cpp srm_optimization srm_evaluation)

# integration: planners on the embedded test maps
srm_add_integration_test(test_SRMPlanner integration/test_SRMPlanner.cpp srm_planners srm_evaluation)

# evaluation
srm_add_test(test_World unit/evaluation/test_World.cpp srm_evaluation)
srm_add_test(test_Laser unit/evaluation/test_Laser.cpp srm_evaluation)
srm_add_test(test_MapSpec unit/evaluation/test_MapSpec.cpp srm_evaluation)
srm_add_test(test_EmbeddedMaps unit/evaluation/test_EmbeddedMaps.cpp srm_evaluation)
srm_add_test(test_ScriptedTour unit/evaluation/test_ScriptedTour.cpp srm_evaluation)
srm_add_test(test_TiledMaps unit/evaluation/test_TiledMaps.cpp srm_evaluation)
srm_add_test(test_Snapshot unit/evaluation/test_Snapshot.cpp srm_evaluation)
srm_add_test(test_PlanningProblems unit/evaluation/test_PlanningProblems.cpp srm_evaluation)
srm_add_test(test_GeometricLabellerAccuracy unit/evaluation/test_GeometricLabellerAccuracy.cpp srm_evaluation)
srm_add_test(test_ReferenceTour unit/evaluation/test_ReferenceTour.cpp srm_evaluation)
srm_add_test(test_PlannerBackend unit/evaluation/test_PlannerBackend.cpp srm_evaluation)
srm_add_test(test_PlanningContext unit/evaluation/test_PlanningContext.cpp srm_evaluation)
srm_add_test(test_GoalBook unit/evaluation/test_GoalBook.cpp srm_evaluation)
srm_add_test(test_ExplorationMaps unit/evaluation/test_ExplorationMaps.cpp srm_evaluation)
srm_add_test(test_PathFollower unit/evaluation/test_PathFollower.cpp srm_evaluation)
srm_add_test(test_ExplorationWriters unit/evaluation/test_ExplorationWriters.cpp srm_evaluation)
srm_add_test(test_BenchmarkLog unit/evaluation/test_BenchmarkLog.cpp srm_evaluation)
srm_add_test(test_PathQuery unit/evaluation/test_PathQuery.cpp srm_evaluation)
target_link_libraries(test_ExplorationWriters PRIVATE nlohmann_json::nlohmann_json)
srm_add_integration_test(test_RoadMapOnTour integration/test_RoadMapOnTour.cpp srm_evaluation srm_planners)
srm_add_integration_test(test_FrontierOnTour integration/test_FrontierOnTour.cpp srm_evaluation)
srm_add_integration_test(test_Exploration integration/test_Exploration.cpp srm_evaluation)
srm_add_integration_test(test_ExplorationPairings integration/test_ExplorationPairings.cpp srm_evaluation)
target_compile_definitions(test_ExplorationPairings PRIVATE
    SRM_SHARED_MAPS_DIR="${PROJECT_SOURCE_DIR}/../shared/maps/real")

# command-line program: exit codes and output
add_test(NAME cli_maps COMMAND srm_cli maps)
add_test(NAME cli_help COMMAND srm_cli --help)
add_test(NAME cli_maps_help COMMAND srm_cli maps --help)
add_test(NAME cli_unknown_subcommand COMMAND srm_cli frobnicate)
set_tests_properties(cli_unknown_subcommand PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli_maps_render COMMAND srm_cli maps --render ${CMAKE_CURRENT_BINARY_DIR}/cli_render)
add_test(NAME cli_maps_export COMMAND srm_cli maps --export ${CMAKE_CURRENT_BINARY_DIR}/cli_export)
add_test(NAME cli_maps_bad_resolution COMMAND srm_cli maps --resolution -1)
add_test(NAME cli_maps_unwritable_dir COMMAND srm_cli maps --render /proc/srm-cannot-write-here)
set_tests_properties(cli_maps_bad_resolution cli_maps_unwritable_dir PROPERTIES WILL_FAIL TRUE)
set_tests_properties(cli_maps cli_help cli_maps_help cli_unknown_subcommand cli_maps_render cli_maps_export
    cli_maps_bad_resolution cli_maps_unwritable_dir PROPERTIES LABELS cli)

# srm explore / srm compare: exit codes and what they leave behind (tests/cli/CheckExplore.cmake, arguments
# separated by '|'; a failing run must exit non-zero *and* leave no output folder, which WILL_FAIL alone cannot check).
function(srm_add_cli_explore_test name mode args)
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DSRM=$<TARGET_FILE:srm_cli>
        -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${name} -DMODE=${mode} "-DARGS=${args}" ${ARGN}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/CheckExplore.cmake)
    set_tests_properties(${name} PROPERTIES LABELS cli TIMEOUT 300)
endfunction()
srm_add_cli_explore_test(cli_explore_map1 success "explore|--map|map1|--quiet|--frames|2"
    "-DEXPECT=metrics.json|timeseries.csv|trajectory.csv|decisions.csv|final.png|frames")
srm_add_cli_explore_test(cli_explore_unknown_map fail "explore|--map|nosuchmap|--quiet")
srm_add_cli_explore_test(cli_explore_unknown_strategy fail "explore|--map|map1|--strategy|bogus|--quiet")
srm_add_cli_explore_test(cli_explore_start_in_wall fail "explore|--map|map1|--start|0,0|--quiet")
srm_add_cli_explore_test(cli_explore_start_not_numbers fail "explore|--map|map1|--start|a,b|--quiet")
srm_add_cli_explore_test(cli_explore_negative_time_limit fail "explore|--map|map1|--time-limit|-5|--quiet")
srm_add_cli_explore_test(cli_explore_refuses_foreign_out refused "explore|--map|map1|--quiet|--frames|0|--no-reference")
srm_add_cli_explore_test(cli_compare_map4 success "compare|--map|map4|--strategies|nearest,srm|--quiet"
    "-DEXPECT=summary.csv")

# An outside program built against the installed package (examples/), as an OMPL application would.
add_test(NAME install_consumer
    COMMAND ${CMAKE_COMMAND}
        -DBUILD_DIR=${PROJECT_BINARY_DIR}
        -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
        -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
        -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/install/TestInstall.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 600)
