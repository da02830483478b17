# Installs headers, libraries and an exported CMake package: find_package(srm) gives srm::srm (everything),
# srm::core and srm::evaluation.
include(CMakePackageConfigHelpers)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/srm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS srm srm_core srm_planners srm_optimization srm_evaluation EXPORT srmTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT srmTargets NAMESPACE srm:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/srm)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/srmConfig.cmake.in
    ${PROJECT_BINARY_DIR}/srmConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/srm)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/srmConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/srmConfig.cmake ${PROJECT_BINARY_DIR}/srmConfigVersion.cmake
    ${PROJECT_SOURCE_DIR}/cmake/SrmOmpl.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/srm)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/benchmarks/maps DESTINATION ${CMAKE_INSTALL_DATADIR}/srm)
