#!/usr/bin/env bash
# The main job: installs what is missing, builds in Release, and explores the default embedded map (map3, 21 offices
# on two corridors) with the four strategies of the paper (srm, nearest frontier, max entropy, combined), printing a
# comparison table (path length, mission time, coverage, ratio to the reference tour) and writing the pictures.
# Environment: OUT_DIR (default out), MAP (default map3), SEEDS (runs per strategy, default 1).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT_DIR=${OUT_DIR:-out}
MAP=${MAP:-map3}
SEEDS=${SEEDS:-1}
bash scripts/install-deps.sh
BUILD_TYPE=Release bash scripts/build.sh
./build/bin/srm maps --render "$OUT_DIR/maps"
./build/bin/srm compare --map "$MAP" --strategies srm,nearest,maxent,combined --seeds "$SEEDS" --frames 8 \
    --out "$OUT_DIR/explore_$MAP"
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null && [ -f scripts/plot_exploration.py ]; then
    /usr/bin/python3 scripts/plot_exploration.py "$OUT_DIR/explore_$MAP" "$OUT_DIR/explore_$MAP/coverage.png" \
        && echo "coverage curves written to $OUT_DIR/explore_$MAP/coverage.png"
fi
echo "pictures: $OUT_DIR/explore_$MAP/<strategy>_seed<k>/final.png and frames/; map previews: $OUT_DIR/maps/"
