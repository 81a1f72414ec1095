#!/usr/bin/env bash
# Quick start, command 1: installs what is missing, builds (Release) and runs the main job.
# Extra arguments go to the demo program.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
parallax_require_packages "${PARALLAX_BUILD_PACKAGES[@]}"
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DPARALLAX_BUILD_TESTS=OFF \
      -DPARALLAX_BUILD_BENCHMARKS=OFF
cmake --build build/release --target parallax_geometry -j "$(nproc)"
./build/release/examples/parallax_geometry "$@"
