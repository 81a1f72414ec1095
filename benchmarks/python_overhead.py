#!/usr/bin/env python3
"""The cost of the Python binding: one mono servo step (observe + update, 4 points, default
policies) called from Python, beside the same step in C++ timed by bench_peer_visp in the
same run.

    PYTHONPATH=build/test/python /usr/bin/python3 benchmarks/python_overhead.py \\
        build/test/benchmarks/bench_peer_visp

Python side: 5 rounds of 20 000 calls timed with time.perf_counter_ns; the median round's
per-call time. C++ side: BM_MonoStep_Parallax's median over 5 repetitions.
"""

import json
import statistics
import subprocess
import sys
import time

import numpy as np

import parallax as px


def python_step_ns(rounds=5, calls=20000):
    desired = np.array([-0.1, -0.1, 0.1, -0.1, 0.1, 0.1, -0.1, 0.1])
    s = desired + np.array([0.01, -0.02, 0.015, 0.01, -0.01, 0.02, 0.005, -0.015])
    servo = px.MonoServo4(desired=desired, depth=1.0, gain=0.5)
    observe, update = servo.observe, servo.update
    per_call = []
    t = 0.0
    for _ in range(rounds):
        start = time.perf_counter_ns()
        for _ in range(calls):
            t += 1e-3
            observe(t, s)
            update(t)
        per_call.append((time.perf_counter_ns() - start) / calls)
    return statistics.median(per_call)


def cpp_step_ns(bench):
    out = subprocess.run([bench, "--benchmark_filter=BM_MonoStep_Parallax$",
                          "--benchmark_repetitions=5", "--benchmark_min_time=0.5",
                          "--benchmark_report_aggregates_only=true", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    runs = json.loads(out[out.index("{"):])["benchmarks"]
    return next(r["real_time"] for r in runs if r["name"].endswith("_median"))


def main():
    py = python_step_ns()
    print(f"python: MonoServo4 observe + update  {py:8.0f} ns per call (median of 5 rounds)")
    if len(sys.argv) > 1:
        cpp = cpp_step_ns(sys.argv[1])
        print(f"C++:    BM_MonoStep_Parallax         {cpp:8.0f} ns per call (median of 5)")
        print(f"binding overhead                     {py - cpp:8.0f} ns ({py / cpp:.1f}x)")


if __name__ == "__main__":
    main()
