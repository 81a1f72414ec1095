#!/usr/bin/env bash
# Quick start, command 1: installs what is missing, builds (Release) and runs the main job, the
# simulated stereo tracking-and-grasping demo (thesis §4.2), then draws its figures. With
# --from-pixels: thesis §5.6 from rendered images (tables and CSVs only).
# Extra arguments go to parallax_demo (see `parallax_demo --help`); --out DIR (default
# ./parallax_out) is where the CSVs, traces and figures go.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
# python3-matplotlib draws the figures; if it cannot be installed the demo still runs and
# writes its CSVs.
parallax_require_packages "${PARALLAX_BUILD_PACKAGES[@]}"
parallax_require_packages python3-matplotlib ||
  echo "parallax: python3-matplotlib could not be installed; figures will be skipped" >&2
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DPARALLAX_BUILD_TESTS=OFF \
      -DPARALLAX_BUILD_BENCHMARKS=OFF
cmake --build build/release --target parallax_demo -j "$(nproc)"
out="parallax_out"
from_pixels=0
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  if [ "${args[$i]}" = "--out" ] && [ $((i + 1)) -lt ${#args[@]} ]; then out="${args[$((i + 1))]}"; fi
  if [ "${args[$i]}" = "--from-pixels" ]; then from_pixels=1; fi
done
./build/release/apps/parallax_demo "$@"
if [ "$from_pixels" = 1 ]; then  # thesis 5.6: tables and CSVs, no figures of its own
  echo "parallax: the 5.6 tables are above; CSVs in $out/"
  exit 0
fi
# Debian's python3 (a pyenv or venv python may lack matplotlib).
py=/usr/bin/python3
[ -x "$py" ] || py=python3
if "$py" scripts/plot_demo.py "$out"; then
  echo "parallax: figures in $out/figures/"
else
  echo "parallax: no figures drawn (see above); the CSVs are in $out/" >&2
fi
