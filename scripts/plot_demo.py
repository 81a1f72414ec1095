#!/usr/bin/env python3
"""Figures of parallax_demo's output, like thesis Figures 4.3-4.20.

    python3 scripts/plot_demo.py [OUT_DIR] [--only NAME ...]

Reads OUT_DIR/traces/*.csv (default ./parallax_out) and writes one PNG per run into
OUT_DIR/figures/: (a) image-plane trajectories (left and right for a stereo rig), (b) sensor
velocity, (c) feature errors, (d) 3-D sensor path, (e) tracking errors (prediction minus truth),
plus OUT_DIR/figures/moving_summary.png from moving_target.csv. Needs Debian's
python3-matplotlib; exits 3 with a message if it is missing (the CSVs stay usable).
"""
import csv
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.stderr.write("plot_demo.py: python3-matplotlib is not installed; the CSVs are in place, "
                     "no figures drawn (apt-get install python3-matplotlib)\n")
    sys.exit(3)


def read_trace(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no rows")
    cols = {k: [] for k in rows[0]}
    for r in rows:
        for k, v in r.items():
            cols[k].append(v)
    num = {}
    for k, v in cols.items():
        try:
            num[k] = [float(x) for x in v]
        except ValueError:
            num[k] = v
    return num


def labels(trace):
    return sorted({k[:-2] for k in trace if k.endswith("_u") and not k.endswith("_pu") and not k.endswith("_eu")},
                  key=lambda s: (s[0], int(s[1:])))


def plot_run(trace, title, out_png, moving):
    pts = labels(trace)
    stereo = any(p.startswith("l") for p in pts)
    cams = [("left", "l"), ("right", "r")] if stereo else [("camera", "m")]
    fig = plt.figure(figsize=(15, 8.5))
    fig.suptitle(title)
    ncols = 4 if stereo else 3
    # (a) image trajectories, one panel per camera.
    for k, (name, prefix) in enumerate(cams):
        ax = fig.add_subplot(2, ncols, k + 1)
        for p in [p for p in pts if p.startswith(prefix)]:
            u, v = trace[p + "_u"], trace[p + "_v"]
            ax.plot(u, v, lw=1)
            ax.plot(u[0], v[0], "o", ms=4, color="k")
            # s* = used features minus their error (the error is of the features the servo used).
            ax.plot(trace[p + "_pu"][0] - trace[p + "_eu"][0], trace[p + "_pv"][0] - trace[p + "_ev"][0],
                    "x", ms=6, color="r")
        ax.set_xlim(0, 1024)
        ax.set_ylim(1024, 0)
        ax.set_aspect("equal")
        ax.set_title(f"(a) image trajectories, {name}")
        ax.set_xlabel("u [px]")
        ax.set_ylabel("v [px]")
    base = len(cams)
    # (b) sensor velocity.
    ax = fig.add_subplot(2, ncols, base + 1)
    t = trace["t"]
    for k, name in zip(["vx", "vy", "vz"], ["vx", "vy", "vz"]):
        ax.plot(t, [x * 100 for x in trace[k]], label=name + " [cm/s]")
    for k, name in zip(["wx", "wy", "wz"], ["wx", "wy", "wz"]):
        ax.plot(t, [math.degrees(x) for x in trace[k]], "--", label=name + " [deg/s]")
    ax.set_title("(b) sensor velocity")
    ax.set_xlabel("t [s]")
    ax.legend(fontsize=6, ncol=2)
    # (c) feature errors.
    ax = fig.add_subplot(2, ncols, base + 2)
    for p in pts:
        ax.plot(t, trace[p + "_eu"], lw=0.8)
        ax.plot(t, trace[p + "_ev"], lw=0.8)
    ax.set_title("(c) feature errors s - s* [px]")
    ax.set_xlabel("t [s]")
    # (d) 3-D sensor path.
    ax = fig.add_subplot(2, ncols, ncols + 1, projection="3d")
    ax.plot(trace["x"], trace["y"], trace["z"])
    ax.scatter([trace["x"][0]], [trace["y"][0]], [trace["z"][0]], color="k")
    ax.scatter([trace["x"][-1]], [trace["y"][-1]], [trace["z"][-1]], color="r")
    ax.set_title("(d) sensor path in the base [m]")
    # (e) tracking errors (predicted minus true), per image point.
    ax = fig.add_subplot(2, ncols, ncols + 2)
    for p in pts:
        err = [math.hypot(pu - u, pv - v) for pu, u, pv, v in
               zip(trace[p + "_pu"], trace[p + "_u"], trace[p + "_pv"], trace[p + "_v"])]
        ax.plot(t, err, lw=0.8)
    ax.set_yscale("log")
    ax.set_title("(e) tracking error |predicted - true| [px]" if moving else "(e) |used - true| [px]")
    ax.set_xlabel("t [s]")
    # joints.
    ax = fig.add_subplot(2, ncols, ncols + 3)
    for j in range(1, 7):
        ax.plot(t, trace[f"q{j}"], label=f"q{j}")
    ax.set_title("joints [rad]")
    ax.set_xlabel("t [s]")
    ax.legend(fontsize=6, ncol=3)
    fig.tight_layout()
    fig.savefig(out_png, dpi=70)
    plt.close(fig)


def plot_summary(out_dir, fig_dir):
    path = os.path.join(out_dir, "moving_target.csv")
    if not os.path.exists(path):
        return
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    names = [f"{r['camera']}\n{r['predictor']}\n{r['law']}" for r in rows]
    fig, axes = plt.subplots(1, 2, figsize=(15, 4.5))
    x = range(len(rows))
    ours = [float(r["max_tracking_error_px"]) for r in rows]
    thesis = [float(r["thesis_max_tracking_error_px"]) if r["thesis_max_tracking_error_px"] else float("nan") for r in rows]
    axes[0].bar([i - 0.2 for i in x], thesis, 0.4, label="thesis Table 4.1")
    axes[0].bar([i + 0.2 for i in x], ours, 0.4, label="Parallax")
    axes[0].set_yscale("log")
    axes[0].set_title("max tracking error [px]")
    conv = [float(r["convergence_time_s"]) for r in rows]
    tconv = [float(r["thesis_convergence_time_s"]) if r["thesis_convergence_time_s"] else float("nan") for r in rows]
    axes[1].bar([i - 0.2 for i in x], tconv, 0.4, label="thesis Table 4.1")
    axes[1].bar([i + 0.2 for i in x], [c if math.isfinite(c) else 0 for c in conv], 0.4, label="Parallax (0: not within 5 px)")
    axes[1].set_title("convergence time to 5 px [s]")
    for ax in axes:
        ax.set_xticks(list(x))
        ax.set_xticklabels(names, fontsize=6)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(fig_dir, "moving_summary.png"), dpi=70)
    plt.close(fig)


def main(argv):
    args = argv[1:]
    only = []
    if "--only" in args:
        i = args.index("--only")
        only = args[i + 1:]
        args = args[:i]
    out_dir = args[0] if args else "parallax_out"
    trace_dir = os.path.join(out_dir, "traces")
    if not os.path.isdir(trace_dir):
        sys.stderr.write(f"plot_demo.py: {trace_dir} does not exist; run parallax_demo first\n")
        return 2
    fig_dir = os.path.join(out_dir, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    n = 0
    for name in sorted(os.listdir(trace_dir)):
        if not name.endswith(".csv"):
            continue
        stem = name[:-4]
        if only and stem not in only:
            continue
        trace = read_trace(os.path.join(trace_dir, name))
        plot_run(trace, stem.replace("_", " "), os.path.join(fig_dir, stem + ".png"), stem.startswith("moving"))
        n += 1
    plot_summary(out_dir, fig_dir)
    print(f"plot_demo.py: wrote {n} run figures and moving_summary.png to {fig_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
