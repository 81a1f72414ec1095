#!/usr/bin/env bash
# Quick start, command 2: installs what is missing, builds everything (Release) and runs the
# whole test suite with ctest. .ci/run calls this command verbatim.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
parallax_require_packages "${PARALLAX_BUILD_PACKAGES[@]}"
# python3-pil writes the images of another tool that the vision tests read (issue 12); without
# it those tests skip.
parallax_require_packages python3-pil ||
  echo "parallax: python3-pil could not be installed; the PIL image tests will be skipped" >&2
cmake -S . -B build/test -DCMAKE_BUILD_TYPE=Release
cmake --build build/test -j "$(nproc)"
ctest --test-dir build/test --output-on-failure -j "$(nproc)"
