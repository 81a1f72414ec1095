#!/usr/bin/env bash
# Regenerates the ViSP side-by-side table of docs/performance.md: installs what is
# missing (libvisp-dev is large, ≈ 800 MB), builds the peer benchmark and the latency harness
# in Release exactly as the README builds, runs them, and prints the Markdown table.
#   bash scripts/perf_table.sh [REPETITIONS]      (default 5; run on an otherwise idle machine)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh
parallax_require_packages "${PARALLAX_BUILD_PACKAGES[@]}" libvisp-dev python3
reps="${1:-5}"
cmake -S . -B build/perf -DCMAKE_BUILD_TYPE=Release -DPARALLAX_BUILD_TESTS=OFF \
      -DPARALLAX_BUILD_EXAMPLES=OFF -DPARALLAX_BUILD_APPS=OFF >/dev/null
cmake --build build/perf --target bench_peer_visp latency_stereo -j "$(nproc)" >/dev/null
./build/perf/benchmarks/bench_peer_visp --benchmark_min_time=0.5 \
    --benchmark_repetitions="$reps" --benchmark_format=json --benchmark_out=build/perf/peer.json \
    --benchmark_out_format=json >/dev/null
./build/perf/benchmarks/latency_stereo --cycles 1000000 > build/perf/latency.txt
python3 scripts/perf_table.py build/perf/peer.json build/perf/latency.txt build/perf/CMakeCache.txt
