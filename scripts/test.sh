#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, runs every GoogleTest and CLI test with ctest and the
# Python tests with pytest (Debian's /usr/bin/python3).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
bash scripts/install-deps.sh
BUILD_DIR="$BUILD_DIR" bash scripts/build.sh
(cd "$BUILD_DIR" && ctest --output-on-failure -j"${JOBS:-2}")
if [ -d tests/python ] && ls tests/python/test_*.py >/dev/null 2>&1; then
    SRM_BUILD_DIR="$PWD/$BUILD_DIR" PYTHONPATH="$PWD/$BUILD_DIR/python:$PWD/python" \
        /usr/bin/python3 -m pytest -q tests/python
fi
