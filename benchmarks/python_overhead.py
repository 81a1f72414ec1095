#!/usr/bin/env python3
"""The cost of the Python binding, beside the same C++ calls timed in the same run:
- one mono servo step (observe + update, 4 points, default policies), against
  bench_peer_visp's BM_MonoStep_Parallax;
- the marker detector (default markers, HSV) on one 640 x 480 frame (the frame of
  examples/python/detect_markers.py, drawn by PIL and written to a PPM that both sides read),
  against bench_vision's
  BM_Detect_ParallaxOnFile on that file.

    PYTHONPATH=build/test/python /usr/bin/python3 benchmarks/python_overhead.py \\
        build/test/benchmarks/bench_peer_visp build/test/benchmarks/bench_vision

Python side: 5 rounds timed with time.perf_counter_ns (20 000 servo steps or 300 frames a
round); the median round's per-call time. C++ side: the benchmark's median over 5
repetitions of at least 0.5 s.
"""

import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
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


def cpp_median_ns(bench, name, env=None):
    out = subprocess.run([bench, f"--benchmark_filter={name}$",
                          "--benchmark_repetitions=5", "--benchmark_min_time=0.5",
                          "--benchmark_report_aggregates_only=true", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True, env=env).stdout
    runs = json.loads(out[out.index("{"):])["benchmarks"]
    median = next(r for r in runs if r["name"].endswith("_median"))
    return median["real_time"] * {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}[median["time_unit"]]


def write_frame(path):
    """The detector example's frame (four discs on noisy grey, 640 x 480), read back."""
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "examples" / "python"))
    from detect_markers import draw_example
    from PIL import Image
    draw_example(path)
    return np.asarray(Image.open(path).convert("RGB"))


def python_detect_ns(image, rounds=5, frames=300):
    det = px.MarkerDetector(image.shape[1], image.shape[0])
    assert det.detect(image) == px.Status.ok and all(b.found for b in det.blobs)
    detect = det.detect
    per_call = []
    for _ in range(rounds):
        start = time.perf_counter_ns()
        for _ in range(frames):
            detect(image)
        per_call.append((time.perf_counter_ns() - start) / frames)
    return statistics.median(per_call)


def main():
    py = python_step_ns()
    print(f"python: MonoServo4 observe + update  {py:8.0f} ns per call (median of 5 rounds)")
    if len(sys.argv) > 1:
        cpp = cpp_median_ns(sys.argv[1], "BM_MonoStep_Parallax")
        print(f"C++:    BM_MonoStep_Parallax         {cpp:8.0f} ns per call (median of 5)")
        print(f"binding overhead                     {py - cpp:8.0f} ns ({py / cpp:.1f}x)")
    if len(sys.argv) > 2:
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "frame.ppm")
            image = write_frame(path)
            pyd = python_detect_ns(image)
            cppd = cpp_median_ns(sys.argv[2], "BM_Detect_ParallaxOnFile",
                                 dict(os.environ, PARALLAX_BENCH_IMAGE=path))
        print(f"python: MarkerDetector.detect 640x480 {pyd / 1e3:8.1f} us per frame (median of 5)")
        print(f"C++:    BM_Detect_ParallaxOnFile     {cppd / 1e3:8.1f} us per frame (median of 5)")
        print(f"python / C++                         {pyd / cppd:8.3f}")


if __name__ == "__main__":
    main()
