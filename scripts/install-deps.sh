#!/usr/bin/env bash
# Installs every Debian 12 package that the build, the tests, the benchmarks and the Python parts need.
# Idempotent: does nothing (not even `apt-get update`) when all of them are already installed.
set -euo pipefail

PACKAGES=(
    build-essential cmake pkg-config
    libompl-dev ompl-demos
    libeigen3-dev libfcl-dev liboctomap-dev libnlopt-cxx-dev libnlopt-dev
    libboost-dev libboost-graph-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
    libboost-program-options-dev
    libyaml-cpp-dev libpng-dev libcli11-dev nlohmann-json3-dev
    libgtest-dev libgmock-dev libbenchmark-dev
    pybind11-dev python3-dev python3-numpy python3-matplotlib python3-pytest python3-yaml python3-distributed
)

missing=()
for p in "${PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "install-deps: all ${#PACKAGES[@]} packages present"
    exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
    SUDO="sudo"
fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
