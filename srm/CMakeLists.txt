# srm_core: maps, ray casting, entropy, map files. No OMPL in its interfaces.
add_library(srm_core
    Format.cpp
    OccupancyGrid.cpp
    DistanceField.cpp
    Image.cpp
    MapIO.cpp
    Yaml.cpp
    LabelMap.cpp
    RoadMap.cpp
    RoadMapGrowth.cpp
    RoadMapSearch.cpp
    RoadMapIO.cpp
    FrontierDetector.cpp
    FrontierClusters.cpp
    SrmFrontierDetector.cpp
    SrmFrontierViews.cpp
    SrmFrontierTracking.cpp
    NaiveFrontierDetector.cpp
    WavefrontFrontierDetector.cpp
    SemanticMap.cpp
)
add_library(srm::core ALIAS srm_core)
set_target_properties(srm_core PROPERTIES EXPORT_NAME core OUTPUT_NAME srm_core)
target_include_directories(srm_core PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(srm_core PUBLIC Eigen3::Eigen PRIVATE Boost::boost yaml-cpp PNG::PNG)
target_compile_definitions(srm_core PRIVATE BOOST_ALLOW_DEPRECATED_HEADERS)
srm_set_warnings(srm_core)
# Boost.Geometry 1.74's R-tree k-nearest query trips GCC 12's -Wmaybe-uninitialized inside <bits/stl_heap.h> at -O2
# (a false positive in Boost's varray); keep it from failing -Werror builds.
# The R*-tree's insertion (forced reinsertion) trips it the same way; all RoadMap*.cpp share the tree (RoadMapGraph.h).
set_source_files_properties(RoadMap.cpp RoadMapGrowth.cpp RoadMapSearch.cpp RoadMapIO.cpp PROPERTIES
    COMPILE_OPTIONS -Wno-maybe-uninitialized)
