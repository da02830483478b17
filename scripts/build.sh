#!/usr/bin/env bash
# Configures and builds the project. Environment:
#   BUILD_DIR   build folder (default: build)
#   BUILD_TYPE  CMake build type (default: Release)
#   SRM_WERROR  ON to treat warnings as errors (CI)
#   JOBS        parallel build jobs (default: 2)
#   CMAKE_ARGS  extra arguments for the configure step
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
BUILD_TYPE=${BUILD_TYPE:-Release}
SRM_WERROR=${SRM_WERROR:-OFF}
JOBS=${JOBS:-2}
# Debian's Python (with numpy, matplotlib, pytest, pybind11) is /usr/bin/python3, whatever is first on PATH.
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE="$BUILD_TYPE" -DSRM_WARNINGS_AS_ERRORS="$SRM_WERROR" \
    -DPython_EXECUTABLE=/usr/bin/python3 ${CMAKE_ARGS:-}
cmake --build "$BUILD_DIR" -j"$JOBS"
