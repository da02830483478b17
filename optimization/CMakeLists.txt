# srm_optimization: the path reward C(P), SRM's OMPL cost objective, the CEM path optimizer and the NLopt baseline.
add_library(srm_optimization
    PathReward.cpp
    PathRewardCache.cpp
    PathConstraints.cpp
    InformationObjective.cpp
    PathOptimizer.cpp
    CEMPathOptimizer.cpp
    NLoptPathOptimizer.cpp
)
add_library(srm::optimization ALIAS srm_optimization)
set_target_properties(srm_optimization PROPERTIES EXPORT_NAME optimization OUTPUT_NAME srm_optimization)
target_include_directories(srm_optimization PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# NLopt stays out of the public headers (NLoptPathOptimizer.h does not include nlopt.hpp).
target_link_libraries(srm_optimization PUBLIC srm_planners PRIVATE NLopt::nlopt)
srm_set_warnings(srm_optimization)
