#!/usr/bin/env bash
# The main job: installs what is missing, builds in Release, and runs SRM on the embedded test maps.
# Output goes to out/ (or OUT_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT_DIR=${OUT_DIR:-out}
bash scripts/install-deps.sh
BUILD_TYPE=Release bash scripts/build.sh
./build/bin/srm maps --render "$OUT_DIR/maps"
echo "previews written to $OUT_DIR/maps/"
