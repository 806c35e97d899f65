#!/usr/bin/env bash
# Installs the dependencies, builds cybercue and runs the whole ctest suite.
# Usage: ./scripts/test.sh            (from anywhere; builds in ./build)
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCYBERCUE_UNITY_BUILD=ON  # a clean build: unity batches (CMakeLists.txt)
cmake --build build -j "$(nproc)"
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 600
