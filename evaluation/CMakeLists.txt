# srm_evaluation: simulated world, laser, the embedded test maps, rendering.
set(SRM_MAP_SOURCES
    ${PROJECT_SOURCE_DIR}/benchmarks/maps/map1.yaml
    ${PROJECT_SOURCE_DIR}/benchmarks/maps/map2.yaml
    ${PROJECT_SOURCE_DIR}/benchmarks/maps/map3.yaml
    ${PROJECT_SOURCE_DIR}/benchmarks/maps/map4.yaml
)
include(SrmEmbed)
srm_embed_files(${CMAKE_CURRENT_BINARY_DIR}/EmbeddedMapData.cpp ${SRM_MAP_SOURCES})

add_library(srm_evaluation
    World.cpp
    Laser.cpp
    MapSpec.cpp
    MapSpecParsing.cpp
    MapSpecValidation.cpp
    MapSpecRendering.cpp
    EmbeddedMaps.cpp
    Render.cpp
    ExplorationOptions.cpp
    ExplorationStart.cpp
    ExplorationMaps.cpp
    PlanningContext.cpp
    PlannerBackend.cpp
    RoadMapBackend.cpp
    GoalBook.cpp
    Candidates.cpp
    PathFollower.cpp
    Exploration.cpp
    ExplorationWriters.cpp
    BenchmarkLog.cpp
    PathQuery.cpp
    ExplorationRender.cpp
    ScriptedTour.cpp
    Snapshot.cpp
    ReferenceTour.cpp
    PlanningProblems.cpp
    TiledMaps.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedMapData.cpp
)
add_library(srm::evaluation ALIAS srm_evaluation)
set_target_properties(srm_evaluation PROPERTIES EXPORT_NAME evaluation OUTPUT_NAME srm_evaluation)
target_include_directories(srm_evaluation PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# nlohmann-json is header-only and used inside ExplorationWriters.cpp only: a build-time dependency, not exported.
target_link_libraries(srm_evaluation PUBLIC srm_core srm_planners srm_optimization srm::ompl
    PRIVATE yaml-cpp $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
srm_set_warnings(srm_evaluation)
