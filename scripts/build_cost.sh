#!/usr/bin/env bash
# Build cost as a benchmark (issue 10): compiles a fixed set of translation units one at a time
# and prints the user CPU seconds and peak memory of each `g++ -c`, beside a fixed reference
# unit compiled in the same run (one Eigen::JacobiSVD<Matrix<double,16,6>> solve). Ratios to
# the reference hold across machines; absolute seconds do not. docs/performance.md keeps the
# table and the targets.
#
# Usage: bash scripts/build_cost.sh [--repeat N] [--check] [--units LIST]
#   --repeat N   compile each unit N times and keep the smallest CPU time (default 1)
#   --check      exit 1 if a target is missed (it is a benchmark: CI does not run it)
#   --units LIST comma-separated subset: reference,umbrella,mono,stereo,kf_pi,examples
# Environment: CXX (default g++), CXXFLAGS (default "-std=c++17 -O2").
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/deps.sh

usage() { sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; }
repeat=1
check=0
units="reference,umbrella,mono,stereo,kf_pi,examples"
while [ $# -gt 0 ]; do
  case "$1" in
    --repeat) [ $# -ge 2 ] || { echo "build_cost.sh: --repeat needs a value" >&2; exit 2; }
              repeat="$2"; shift 2 ;;
    --check) check=1; shift ;;
    --units) [ $# -ge 2 ] || { echo "build_cost.sh: --units needs a value" >&2; exit 2; }
             units="$2"; shift 2 ;;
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
inc=(-Iinclude -Iexamples -I"$eigen_inc")

# name|source|cpu target (× reference, empty: none)|memory target [MB]
list=()
[[ ",$units," == *",reference,"* ]] && list+=("reference|benchmarks/build_cost/reference_svd.cpp||")
[[ ",$units," == *",umbrella,"* ]] && list+=("umbrella|benchmarks/build_cost/umbrella.cpp||")
[[ ",$units," == *",mono,"* ]] && list+=("mono servo|benchmarks/build_cost/mono_servo.cpp|0.3|")
[[ ",$units," == *",stereo,"* ]] && list+=("stereo servo|benchmarks/build_cost/stereo_servo.cpp|0.5|400")
[[ ",$units," == *",kf_pi,"* ]] && list+=("stereo KF + PI servo|benchmarks/build_cost/stereo_kf_pi_servo.cpp||")
if [[ ",$units," == *",examples,"* ]]; then
  for f in examples/*.cpp; do list+=("$(basename "$f")|$f|2|1000"); done
fi

measure() {  # source -> "cpu_s rss_mb" (smallest CPU time of $repeat runs, its RSS)
  local src="$1" best_cpu="" best_rss="" out cpu rss i
  for ((i = 0; i < repeat; i++)); do
    out=$( { /usr/bin/time -f "%U %M" "$cxx" "${flags[@]}" "${inc[@]}" -c "$src" -o /dev/null; } 2>&1 >/dev/null | tail -n 1)
    cpu="${out% *}"
    rss="${out#* }"
    if [ -z "$best_cpu" ] || awk -v a="$cpu" -v b="$best_cpu" 'BEGIN{exit !(a<b)}'; then
      best_cpu="$cpu"
      best_rss="$rss"
    fi
  done
  awk -v c="$best_cpu" -v r="$best_rss" 'BEGIN{printf "%.2f %.0f", c, r/1024}'
}

echo "parallax build cost: $("$cxx" --version | head -n 1), flags: ${flags[*]}, best of $repeat"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2 | sed 's/^ //')"
ref_cpu=""
if [[ ",$units," != *",reference,"* ]]; then
  read -r ref_cpu _ <<< "$(measure benchmarks/build_cost/reference_svd.cpp)"
fi
printf '| unit | CPU [s] | × reference | peak RSS [MB] | target | |\n|---|---|---|---|---|---|\n'
missed=0
for entry in "${list[@]}"; do
  IFS='|' read -r name src cpu_target mem_target <<< "$entry"
  read -r cpu rss <<< "$(measure "$src")"
  [ "$name" = reference ] && ref_cpu="$cpu"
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
  echo "build_cost.sh: a target was missed" >&2
  exit 1
fi
