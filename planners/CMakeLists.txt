# srm_planners: OMPL-facing classes: validity checking for grid maps and the SRM planner.
add_library(srm_planners
    GridValidityChecker.cpp
    GridMotionValidator.cpp
    FootprintValidityChecker.cpp
    GridSetup.cpp
    SRM.cpp
    SRMSearch.cpp
    SRMGrowth.cpp
    SRMQuery.cpp
    ExplorationStrategy.cpp
)
add_library(srm::planners ALIAS srm_planners)
set_target_properties(srm_planners PROPERTIES EXPORT_NAME planners OUTPUT_NAME srm_planners)
target_include_directories(srm_planners PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(srm_planners SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(srm_planners PUBLIC srm_core srm::ompl PRIVATE fcl ${OCTOMAP_LIBRARIES})
srm_set_warnings(srm_planners)
