#!/usr/bin/env bash
# The thesis's two-PC system as three processes on this machine: installs what is
# missing, builds (Release) parallax_rc8_sim, parallax_robot and parallax_vision, runs the §5.6
# moving-target grasp with them over loopback UDP (the simulated RC8 on b-CAP, the features from
# rendered images), and prints it beside the in-process run of the same scene. Optional
# argument: the seed (default 1). Ports 27600-27604 on 127.0.0.1.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
parallax_require_packages "${PARALLAX_BUILD_PACKAGES[@]}"
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DPARALLAX_BUILD_TESTS=OFF \
      -DPARALLAX_BUILD_BENCHMARKS=OFF
cmake --build build/release --target parallax_rc8_sim parallax_robot parallax_vision -j "$(nproc)"
bash tests/tools/check_lab.sh build/release/apps build/release/lab 27600 grasp "${1:-1}"
