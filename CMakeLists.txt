cmake_minimum_required(VERSION 3.16)
project(srm VERSION 0.1.0 DESCRIPTION "Semantic Road Map exploration toolkit for OMPL" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SRM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (CI)" OFF)
option(SRM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SRM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SRM_BUILD_PYTHON "Build the pybind11 module" ON)
option(SRM_SANITIZE "Build with -fsanitize=address,undefined" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SrmWarnings)
include(GNUInstallDirs)

if(SRM_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies (all Debian 12 packages, see scripts/install-deps.sh) ----
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)
find_package(ompl REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS serialization filesystem system program_options)
find_package(CLI11 REQUIRED)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)
include(SrmOmpl)  # srm::ompl imported target (Debian's OMPL exports none)

add_subdirectory(srm)
add_subdirectory(planners)
add_subdirectory(evaluation)
add_subdirectory(apps/srm)

# Umbrella target: everything a user links.
add_library(srm INTERFACE)
add_library(srm::srm ALIAS srm)
target_link_libraries(srm INTERFACE srm_core srm_planners srm_evaluation)

if(SRM_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(SRM_BUILD_BENCHMARKS)
    add_subdirectory(benchmarks)
endif()

include(SrmInstall)
