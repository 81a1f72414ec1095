#!/usr/bin/env python3
"""ctest example_plot_catch: scripts/plot_catch.py draws its three kinds of figure from a short
parallax_catch run (the envelope and CDFs from DIR, --trace and --motion from a trace file),
each a PNG; the trace's `limited` column is 0 or 1 and none is set in a run with no time at a
limit; a trace file that does not exist is an error. Skipped without python3-matplotlib.

    check_plot_catch.py PARALLAX_CATCH PLOT_CATCH_PY OUT_DIR
"""
import csv
import glob
import os
import shutil
import subprocess
import sys


def png(path):
    with open(path, "rb") as f:
        head = f.read(8)
    if head != b"\x89PNG\r\n\x1a\n" or os.path.getsize(path) < 10000:
        raise SystemExit("%s is not a drawn PNG (%d bytes)" % (path, os.path.getsize(path)))


def main(exe, script, out):
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("python3-matplotlib missing; skipping")
        return 77
    shutil.rmtree(out, ignore_errors=True)
    subprocess.run([exe, "--scenarios", "3", "--duration", "3", "--sensors", "verged",
                    "--trace", "1", "--jobs", "1", "--out", out], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    trace = os.path.join(out, "trace_1_verged_default_predictor_ff.csv")
    with open(trace) as f:
        rows = list(csv.DictReader(f))
    if {r["limited"] for r in rows} - {"0", "1"}:
        raise SystemExit("limited is not 0 or 1 in " + trace)
    with open(os.path.join(out, "runs.csv")) as f:
        run = list(csv.DictReader(f))[1]
    if float(run["time_at_limit_s"]) == 0 and any(r["limited"] == "1" for r in rows):
        raise SystemExit("the trace has a limit acting where the run has no time at a limit")
    py = sys.executable
    subprocess.run([py, script, out], check=True, stdout=subprocess.DEVNULL)
    figures = glob.glob(os.path.join(out, "figures", "*.png"))
    if not figures:
        raise SystemExit("plot_catch.py DIR drew nothing into %s/figures" % out)
    for f in figures:
        png(f)
    for mode in ("--trace", "--motion"):
        target = os.path.join(out, mode[2:] + ".png")
        subprocess.run([py, script, mode, target, "scenario 1=" + trace], check=True,
                       stdout=subprocess.DEVNULL)
        png(target)
    missing = subprocess.run([py, script, "--motion", os.path.join(out, "x.png"),
                              os.path.join(out, "no_such_trace.csv")], capture_output=True)
    if missing.returncode == 0 or os.path.exists(os.path.join(out, "x.png")):
        raise SystemExit("a missing trace file was not an error")
    print("plot_catch: %d figures from DIR, --trace and --motion drawn" % len(figures))
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
