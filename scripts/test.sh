#!/usr/bin/env bash
# Quick start, command 2: installs what is missing, builds everything (Release) and runs the
# whole test suite with ctest. .ci/run calls this command verbatim.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
parallax_require_packages "${PARALLAX_BUILD_PACKAGES[@]}"
cmake -S . -B build/test -DCMAKE_BUILD_TYPE=Release
cmake --build build/test -j "$(nproc)"
ctest --test-dir build/test --output-on-failure -j "$(nproc)"
