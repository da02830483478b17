# Installs the build tree into WORK_DIR/prefix, configures examples/ against it with find_package(srm), builds and
# runs the example. Fails on any step.
file(REMOVE_RECURSE ${WORK_DIR})
function(run)
    execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
    endif()
    message(STATUS "${out}")
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix
    -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build -j2)
run(${WORK_DIR}/build/map_statistics)
# The installed command-line program exports the embedded maps as map_server files; plan on one with SRM.
run(${WORK_DIR}/prefix/bin/srm maps --export ${WORK_DIR}/maps)
run(${WORK_DIR}/build/plan_with_srm ${WORK_DIR}/maps/map2.yaml)
run(${WORK_DIR}/build/plan_with_srm ${WORK_DIR}/maps/map2.yaml 1.6 6.0 18.0 6.0)
