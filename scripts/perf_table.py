"""Prints docs/performance.md's ViSP table from bench_peer_visp's JSON and latency_stereo's line.

usage: perf_table.py PEER_JSON LATENCY_TXT CMAKE_CACHE
"""
import json
import platform
import re
import statistics
import subprocess
import sys


def cache_value(cache, key):
    m = re.search(r"^" + re.escape(key) + r":[A-Z]+=(.*)$", cache, re.M)
    return m.group(1) if m else "?"


def package_version(pkg):
    try:
        return subprocess.run(["dpkg-query", "-W", "-f=${Version}", pkg], capture_output=True,
                              text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "?"


def main():
    peer_path, latency_path, cache_path = sys.argv[1:4]
    with open(peer_path) as f:
        peer = json.load(f)
    runs = {}
    for b in peer["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        runs.setdefault(b["run_name"], []).append(b)
    if not runs:
        sys.exit("perf_table.py: no benchmark runs in " + peer_path)

    def mean(name, key="real_time"):
        return statistics.mean(r[key] for r in runs[name])

    def worst(name, key):
        return max(r[key] for r in runs[name])

    visp = mean("BM_MonoStep_ViSP")
    base = mean("BM_MonoStep_EigenBaseline")
    with open(cache_path) as f:
        cache = f.read()
    cpu = "?"
    try:
        with open("/proc/cpuinfo") as f:
            m = re.search(r"^model name\s*:\s*(.*)$", f.read(), re.M)
            cpu = m.group(1) if m else "?"
    except OSError:
        pass
    compiler = subprocess.run([cache_value(cache, "CMAKE_CXX_COMPILER"), "--version"],
                              capture_output=True, text=True).stdout.splitlines()[0]
    ctx = peer["context"]
    print(f"Machine: {cpu}, {ctx.get('num_cpus', '?')} CPUs at {ctx.get('mhz_per_cpu', '?')} MHz, "
          f"{platform.system()} {platform.release()}. Compiler: {compiler}, flags "
          f"`{cache_value(cache, 'CMAKE_CXX_FLAGS_RELEASE')}` (CMake Release). Eigen "
          f"{package_version('libeigen3-dev')}, ViSP {package_version('libvisp-dev')}, Google "
          f"Benchmark {package_version('libbenchmark-dev')}. {ctx.get('date', '')[:10]}; mean of "
          f"{len(runs['BM_MonoStep_ViSP'])} repetitions of ≥ 0.5 s; p99 and max are the worst "
          f"over the repetitions of 20 000 single timed calls.")
    print()
    print("| benchmark | mean [ns] | p99 [ns] | max [ns] | allocations per step | ViSP ÷ this | this ÷ baseline |")
    print("|---|---|---|---|---|---|---|")
    for name in ["BM_MonoStep_ViSP", "BM_MonoStep_Parallax", "BM_MonoStep_EigenBaseline",
                 "BM_StereoStep_Parallax"]:
        t = mean(name)
        print(f"| `{name}` | {t:.0f} | {worst(name, 'p99_ns'):.0f} | {worst(name, 'max_ns'):.0f} | "
              f"{mean(name, 'allocs_per_step'):.0f} | {visp / t:.1f} | {t / base:.2f} |")
    with open(latency_path) as f:
        line = f.read().strip()
    print()
    print("Latency harness, 10⁶ stereo steps timed one by one: " + line.split(": ", 1)[-1])


if __name__ == "__main__":
    main()
