# A stand-alone program that uses the installed SRM toolkit, the way an OMPL application would:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.16)
project(srm_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(srm 0.1 REQUIRED)

add_executable(map_statistics map_statistics.cpp)
target_link_libraries(map_statistics PRIVATE srm::srm)

add_executable(plan_with_srm plan_with_srm.cpp)
target_link_libraries(plan_with_srm PRIVATE srm::srm)
