#!/usr/bin/env bash
# Build cost as a benchmark: compiles a fixed set of translation units one at a time
# and prints the user CPU seconds and peak memory of each `g++ -c`, beside a fixed reference
# unit compiled in the same run (one Eigen::JacobiSVD<Matrix<double,16,6>> solve). Ratios to
# the reference hold across machines; absolute seconds do not. docs/performance.md keeps the
# table and the targets.
#
# Usage: bash scripts/build_cost.sh [--repeat N] [--check] [--units LIST] [--build DIR]
#   --repeat N   compile every unit N times, interleaved, keeping each one's smallest CPU
#                time (default 1)
#   --check      exit 1 if a target is missed or a unit does not compile (it is a
#                benchmark: CI does not run it)
#   --units LIST comma-separated subset: reference,umbrella,mono,stereo,kf_pi,examples
#                (examples: every examples/*.cpp and apps/*.cpp)
#   --build DIR  a configured build directory: its generated ROS 2 message headers
#                (DIR/ros2) let the units on the ros2 component compile; without it
#                those units are listed as skipped
# Environment: CXX (default g++), CXXFLAGS (default "-std=c++17 -O2").
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh

usage() { sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; }
repeat=1
check=0
build_dir=""
units="reference,umbrella,mono,stereo,kf_pi,examples"
while [ $# -gt 0 ]; do
  case "$1" in
    --repeat) [ $# -ge 2 ] || { echo "build_cost.sh: --repeat needs a value" >&2; exit 2; }
              repeat="$2"; shift 2 ;;
    --check) check=1; shift ;;
    --units) [ $# -ge 2 ] || { echo "build_cost.sh: --units needs a value" >&2; exit 2; }
             units="$2"; shift 2 ;;
    --build) [ $# -ge 2 ] || { echo "build_cost.sh: --build needs a value" >&2; exit 2; }
             build_dir="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "build_cost.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
case "$repeat" in ''|*[!0-9]*|0) echo "build_cost.sh: --repeat must be a whole number >= 1" >&2; exit 2 ;; esac

# GNU time reports user CPU and peak RSS of the compiler; it is its own Debian package.
parallax_require_packages time g++ libeigen3-dev
cxx="${CXX:-g++}"
read -r -a flags <<< "${CXXFLAGS:--std=c++17 -O2}"
eigen_inc=/usr/include/eigen3
inc=(-Iinclude -Iapps -I"$eigen_inc")
if [ -n "$build_dir" ]; then
  [ -d "$build_dir/ros2" ] || { echo "build_cost.sh: $build_dir/ros2 does not exist (configure with Cyclone DDS first)" >&2; exit 2; }
  inc+=(-I"$build_dir/ros2")
fi

# name|source|cpu target (× reference, empty: none)|memory target [MB]
list=()
[[ ",$units," == *",reference,"* ]] && list+=("reference|benchmarks/build_cost/reference_svd.cpp||")
[[ ",$units," == *",umbrella,"* ]] && list+=("umbrella|benchmarks/build_cost/umbrella.cpp||")
[[ ",$units," == *",mono,"* ]] && list+=("mono servo|benchmarks/build_cost/mono_servo.cpp|0.3|")
[[ ",$units," == *",stereo,"* ]] && list+=("stereo servo|benchmarks/build_cost/stereo_servo.cpp|0.5|400")
[[ ",$units," == *",kf_pi,"* ]] && list+=("stereo KF + PI servo|benchmarks/build_cost/stereo_kf_pi_servo.cpp||")
if [[ ",$units," == *",examples,"* ]]; then
  for f in examples/*.cpp apps/*.cpp; do list+=("$f|$f|2|1000"); done
fi

measure() {  # source -> "cpu_s rss_mb" of one compile, "failed <first error>", or "skipped"
  local out log      # when it misses a generated ROS 2 message header and no --build was given
  log=$(mktemp)
  if ! { /usr/bin/time -o "$log.time" -f "%U %M" "$cxx" "${flags[@]}" "${inc[@]}" -c "$1" -o /dev/null; } 2>"$log"; then
    if [ -z "$build_dir" ] && grep -qE 'fatal error: [a-z_]+/msg/[A-Za-z0-9_]+\.h: No such file' "$log"; then
      echo "skipped -"
    else
      echo "failed $(grep -m1 'error' "$log" || head -n 1 "$log")"
    fi
    rm -f "$log" "$log.time"
    return
  fi
  out=$(tail -n 1 "$log.time")
  rm -f "$log" "$log.time"
  awk -v c="${out% *}" -v r="${out#* }" 'BEGIN{printf "%.2f %.0f", c, r/1024}'
}

echo "parallax build cost: $("$cxx" --version | head -n 1), flags: ${flags[*]}, best of $repeat"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2 | sed 's/^ //')"
# The reference is always measured. Repetitions are interleaved (every repetition compiles
# every unit once, the reference first), so that this VM's speed drift over minutes falls on
# all units alike; each unit keeps its smallest CPU time.
ref_src=benchmarks/build_cost/reference_svd.cpp
srcs=("$ref_src")
for entry in "${list[@]}"; do
  IFS='|' read -r _ src _ _ <<< "$entry"
  [ "$src" = "$ref_src" ] || srcs+=("$src")
done
declare -A best_cpu best_rss failed skipped
for ((r = 0; r < repeat; r++)); do
  for src in "${srcs[@]}"; do
    [ -z "${failed[$src]:-}${skipped[$src]:-}" ] || continue
    read -r cpu rss <<< "$(measure "$src")"
    if [ "$cpu" = skipped ]; then
      skipped[$src]=1
      continue
    fi
    if [ "$cpu" = failed ]; then
      failed[$src]="$rss"
      continue
    fi
    if [ -z "${best_cpu[$src]:-}" ] || awk -v a="$cpu" -v b="${best_cpu[$src]}" 'BEGIN{exit !(a<b)}'; then
      best_cpu[$src]="$cpu"
      best_rss[$src]="$rss"
    fi
  done
done
ref_cpu="${best_cpu[$ref_src]}"
printf '| unit | CPU [s] | × reference | peak RSS [MB] | target | |\n|---|---|---|---|---|---|\n'
missed=0
for entry in "${list[@]}"; do
  IFS='|' read -r name src cpu_target mem_target <<< "$entry"
  if [ -n "${skipped[$src]:-}" ]; then
    printf '| %s | | | | | skipped: needs --build DIR (generated ROS 2 headers) |\n' "$name"
    continue
  fi
  if [ -n "${failed[$src]:-}" ]; then
    printf '| %s | | | | | **did not compile**: %s |\n' "$name" "${failed[$src]}"
    missed=1
    continue
  fi
  cpu="${best_cpu[$src]}"
  rss="${best_rss[$src]}"
  ratio=$(awk -v c="$cpu" -v r="$ref_cpu" 'BEGIN{printf "%.2f", c / r}')
  target=""
  verdict=""
  if [ -n "$cpu_target" ]; then
    target="≤ ${cpu_target}×"
    ok=$(awk -v x="$ratio" -v t="$cpu_target" 'BEGIN{print (x <= t) ? 1 : 0}')
    if [ -n "$mem_target" ]; then
      target="$target, ≤ ${mem_target} MB"
      [ "$rss" -le "$mem_target" ] || ok=0
    fi
    if [ "$ok" = 1 ]; then verdict="met"; else verdict="**missed**"; missed=1; fi
  fi
  printf '| %s | %s | %s | %s | %s | %s |\n' "$name" "$cpu" "$ratio" "$rss" "$target" "$verdict"
done
if [ "$check" = 1 ] && [ "$missed" = 1 ]; then
  echo "build_cost.sh: a target was missed or a unit did not compile" >&2
  exit 1
fi
