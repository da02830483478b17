# Debian 12's omplConfig.cmake exports no target, and its OMPL_LIBRARIES names libode and Boost .so files
# that exist only when their -dev packages are installed. libompl.so already links its own dependencies, so
# srm::ompl is libompl plus the include directories (OMPL's headers include Boost and Eigen headers).
if(NOT TARGET srm::ompl)
    find_library(SRM_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIRS} NO_DEFAULT_PATH)
    if(NOT SRM_OMPL_LIBRARY)
        find_library(SRM_OMPL_LIBRARY NAMES ompl REQUIRED)
    endif()
    add_library(srm::ompl UNKNOWN IMPORTED)
    set_target_properties(srm::ompl PROPERTIES
        IMPORTED_LOCATION "${SRM_OMPL_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIR}")
    target_link_libraries(srm::ompl INTERFACE Boost::serialization Boost::filesystem Boost::system Eigen3::Eigen)
    # The version Debian's build leaves empty in ompl/config.h; benchmark logs write it explicitly.
    set(SRM_OMPL_VERSION "${OMPL_VERSION}")
endif()
