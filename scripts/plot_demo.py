#!/usr/bin/env python3
"""Figures of parallax_demo's output, like thesis Figures 4.3-4.20.

    python3 scripts/plot_demo.py [OUT_DIR] [--only NAME ...]

Reads OUT_DIR/traces/*.csv (the first seed's runs; default OUT_DIR ./parallax_out) with
OUT_DIR/trace_index.csv (setting, gains, noise and seed of each) and writes one PNG per run into
OUT_DIR/figures/: (a) image-plane trajectories (left and right for a stereo rig), (b) linear and
(c) angular sensor velocity, (d) feature errors with the 5 px band, (e) the 3-D sensor path,
(f) tracking errors (prediction minus truth) with the 5 px line, (g) joints. From
OUT_DIR/summary.csv it draws OUT_DIR/figures/moving_summary.png: per setting and case the median
and [min, max] over the seeds, the thesis's Table 4.1 beside, runs that never came within 5 px
marked "not converged". Needs Debian's python3-matplotlib; exits 3 with a message if it is
missing (the CSVs stay usable).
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

BAND_PX = 5.0  # the convergence band of every metric (docs/simulation.md)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_trace(path):
    rows = read_csv(path)
    if not rows:
        raise ValueError(f"{path}: no rows")
    num = {}
    for k in rows[0]:
        v = [r[k] for r in rows]
        try:
            num[k] = [float(x) for x in v]
        except ValueError:
            num[k] = v
    return num


def labels(trace):
    return sorted({k[:-2] for k in trace if k.endswith("_u") and not k.endswith("_pu") and not k.endswith("_eu")},
                  key=lambda s: (s[0], int(s[1:])))


def title_of(stem, info):
    """Setting, case, gains, noise and seed of a run, from trace_index.csv."""
    if not info:
        return stem.replace("_", " ")
    case = info["camera"]
    if info["task"] == "moving":
        case += f" + {info['predictor'].upper()}, " + ("PI law" if info["law"] == "pi" else "predictor feed-forward")
        task = "§4.2.2 moving target"
    else:
        case += ", P law"
        task = "§4.2.1 fixed target"
    gains = f"λ = {float(info['gain']):g}"
    if float(info["integral_gain"]) > 0:
        gains += f", μ_I = {float(info['integral_gain']):g} 1/s²"
    depth = f", mono depth {float(info['depth_m']):.3g} m" if info["camera"] == "mono" else ", triangulated depth"
    return (f"{info['setting']} setting — {task}: {case}\n{gains}{depth}; "
            f"pixel noise σ = {float(info['noise_px']):g} px, seed {info['seed']}")


def plot_run(trace, title, out_png, moving):
    pts = labels(trace)
    stereo = any(p.startswith("l") for p in pts)
    cams = [("left camera", "l"), ("right camera", "r")] if stereo else [("camera", "m")]
    ncols = len(cams) + 3  # (a) per camera, (b), (c), (d) on the first row
    fig = plt.figure(figsize=(4.3 * ncols, 8.5))
    fig.suptitle(title, fontsize=11)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]

    def colour(p):
        return colours[(int(p[1:]) - 1) % len(colours)]

    # (a) image trajectories, one panel per camera.
    for k, (name, prefix) in enumerate(cams):
        ax = fig.add_subplot(2, ncols, k + 1)
        for p in [p for p in pts if p.startswith(prefix)]:
            u, v = trace[p + "_u"], trace[p + "_v"]
            ax.plot(u, v, lw=1, color=colour(p), label=f"point {p[1:]}")
        for p in [p for p in pts if p.startswith(prefix)]:
            # s* = used features minus their error (the error is of the features the servo used).
            ax.plot(trace[p + "_u"][0], trace[p + "_v"][0], "o", ms=4, color="k")
            ax.plot(trace[p + "_pu"][0] - trace[p + "_eu"][0], trace[p + "_pv"][0] - trace[p + "_ev"][0],
                    "x", ms=7, color="r")
        ax.plot([], [], "o", ms=4, color="k", label="start")
        ax.plot([], [], "x", ms=7, color="r", label="desired s*")
        ax.set_xlim(0, 1024)
        ax.set_ylim(1024, 0)
        ax.set_aspect("equal")
        ax.set_title(f"(a) image trajectories, {name}", fontsize=9)
        ax.set_xlabel("u [px]")
        ax.set_ylabel("v [px]")
        ax.legend(fontsize=6, loc="best")
    slot = len(cams) + 1
    t = trace["t"]
    # (b) linear and (c) angular velocity, on their own axes.
    for keys, scale, unit, name in ((("vx", "vy", "vz"), 100.0, "v [cm/s]", "(b) sensor linear velocity"),
                                    (("wx", "wy", "wz"), 180 / math.pi, "ω [deg/s]", "(c) sensor angular velocity")):
        ax = fig.add_subplot(2, ncols, slot)
        for k in keys:
            ax.plot(t, [x * scale for x in trace[k]], label=k)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("t [s]")
        ax.set_ylabel(unit)
        ax.legend(fontsize=7)
        slot += 1
    # (d) feature errors with the 5 px band.
    ax = fig.add_subplot(2, ncols, slot)
    for p in pts:
        ax.plot(t, trace[p + "_eu"], lw=0.8, color=colour(p), ls="-" if p[0] != "r" else ":")
        ax.plot(t, trace[p + "_ev"], lw=0.8, color=colour(p), ls="--" if p[0] != "r" else "-.")
    ax.axhspan(-BAND_PX, BAND_PX, color="g", alpha=0.2, label="±5 px band")
    for k in range(1, 5):
        ax.plot([], [], color=colours[k - 1], label=f"point {k}")
    ax.plot([], [], "k-", lw=0.8, label="u" + (" (left)" if stereo else ""))
    ax.plot([], [], "k--", lw=0.8, label="v" + (" (left)" if stereo else ""))
    if stereo:
        ax.plot([], [], "k:", lw=0.8, label="u (right)")
        ax.plot([], [], "k-.", lw=0.8, label="v (right)")
    ax.set_title("(d) feature errors s − s*", fontsize=9)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("error [px]")
    ax.legend(fontsize=6, ncol=2)
    # (e) 3-D sensor path, equal aspect.
    ax = fig.add_subplot(2, ncols, ncols + 1, projection="3d")
    x, y, z = trace["x"], trace["y"], trace["z"]
    ax.plot(x, y, z, label="sensor path")
    ax.scatter([x[0]], [y[0]], [z[0]], color="k", label="start")
    ax.scatter([x[-1]], [y[-1]], [z[-1]], color="r", label="end")
    span = max(max(x) - min(x), max(y) - min(y), max(z) - min(z), 1e-3) / 2
    for setter, c in ((ax.set_xlim, x), (ax.set_ylim, y), (ax.set_zlim, z)):
        mid = (max(c) + min(c)) / 2
        setter(mid - span, mid + span)
    try:
        ax.set_box_aspect((1, 1, 1))
    except AttributeError:
        pass
    ax.set_xlabel("x [m]", fontsize=7)
    ax.set_ylabel("y [m]", fontsize=7)
    ax.set_zlabel("z [m]", fontsize=7)
    ax.set_title("(e) sensor path in the robot base", fontsize=9)
    ax.legend(fontsize=6)
    # (f) tracking errors (predicted minus true), per image point.
    ax = fig.add_subplot(2, ncols, ncols + 2)
    for p in pts:
        err = [max(math.hypot(pu - u, pv - v), 1e-3) for pu, u, pv, v in
               zip(trace[p + "_pu"], trace[p + "_u"], trace[p + "_pv"], trace[p + "_v"])]
        ax.plot(t, err, lw=0.8, color=colour(p), ls="-" if p[0] != "r" else ":", label=p)
    ax.axhline(BAND_PX, color="g", lw=1, label="5 px")
    ax.set_yscale("log")
    ax.set_title("(f) tracking error |predicted − true|" if moving else "(f) |used − true| (no predictor)", fontsize=9)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("error [px]")
    ax.legend(fontsize=6, ncol=2)
    # (g) joints.
    ax = fig.add_subplot(2, ncols, ncols + 3)
    for j in range(1, 7):
        ax.plot(t, trace[f"q{j}"], label=f"q{j}")
    ax.set_title("(g) joint positions", fontsize=9)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("q [rad]")
    ax.legend(fontsize=6, ncol=3)
    fig.tight_layout()
    fig.savefig(out_png, dpi=70)
    plt.close(fig)


THESIS = {  # Table 4.1: convergence [s], max tracking error [px]
    ("mono", "kf"): (4.3, 612), ("mono", "ekf"): (5.0, 402), ("mono", "rls"): (5.1, 651),
    ("parallel", "kf"): (3.5, 36), ("parallel", "ekf"): (2.5, 18), ("parallel", "rls"): (3.6, 124),
    ("verged", "kf"): (6.3, 130), ("verged", "ekf"): (5.8, 121), ("verged", "rls"): (7.0, 188),
}


def plot_summary(out_dir, fig_dir):
    path = os.path.join(out_dir, "summary.csv")
    if not os.path.exists(path):
        return False
    rows = [r for r in read_csv(path) if r["task"] == "moving"]
    if not rows:
        return False
    settings = sorted({r["setting"] for r in rows}, key=lambda s: s != "thesis")
    fig, axes = plt.subplots(2, len(settings), figsize=(8 * len(settings), 8), squeeze=False)
    for col, setting in enumerate(settings):
        mine = [r for r in rows if r["setting"] == setting]
        names = [f"{r['camera']}\n{r['predictor']}" + ("\nff" if r["law"] != "pi" else "") for r in mine]
        xs = list(range(len(mine)))
        seeds = mine[0]["seeds"]
        for row, (metric, label, log, thesis_idx) in enumerate(
                [("convergence_time_s", "first within 5 px [s]", False, 0),
                 ("max_tracking_error_after_start_px", "max tracking error after 0.5 s [px]", True, 1)]):
            ax = axes[row][col]
            med = [float(r[metric + "_median"]) for r in mine]
            lo = [float(r[metric + "_min"]) for r in mine]
            hi = [float(r[metric + "_max"]) for r in mine]
            th = [THESIS.get((r["camera"], r["predictor"]), (math.nan, math.nan))[thesis_idx]
                  if r["law"] == "pi" else math.nan for r in mine]
            finite_hi = [h for h in hi + th if math.isfinite(h)]
            top = (max(finite_hi) if finite_hi else 10) * (3 if log else 1.15)
            ax.bar([x - 0.2 for x in xs], th, 0.4, color="tab:gray", label="thesis Table 4.1"
                   if row == 0 else "thesis Table 4.1 (its max over the whole run)")
            for x, m, l, h in zip(xs, med, lo, hi):
                if math.isfinite(m):
                    ax.bar(x + 0.2, m, 0.4, color="tab:blue")
                    ax.errorbar(x + 0.2, m, yerr=[[m - l], [(h if math.isfinite(h) else top) - m]],
                                color="k", capsize=2, lw=0.8)
                else:  # the median run never came within 5 px: no bar, a mark
                    ax.text(x + 0.2, top / (2 if log else 1.6), "not\nconverged", ha="center", va="center",
                            fontsize=6, color="tab:red", rotation=90)
                    if math.isfinite(l):
                        ax.plot([x + 0.2], [l], "v", color="tab:red", ms=4)
            ax.bar([], [], color="tab:blue", label=f"Parallax: median, [min, max] over {seeds} seeds")
            if row == 0:
                ax.plot([], [], "v", color="tab:red", ms=4, label="fastest seed where the median never converged")
            ax.set_ylim(0.5 if log else 0, top)
            if log:
                ax.set_yscale("log")
            ax.set_xticks(xs)
            ax.set_xticklabels(names, fontsize=6)
            ax.set_ylabel(label)
            ax.set_title(f"{setting} setting: {label}", fontsize=9)
            ax.legend(fontsize=6)
    fig.suptitle("§4.2.2 moving target (2 cm/s sinusoid), PI law λ = 3 (ff: predictor feed-forward); "
                 "1 px noise, quantized", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(fig_dir, "moving_summary.png"), dpi=70)
    plt.close(fig)
    return True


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
    index_path = os.path.join(out_dir, "trace_index.csv")
    index = {r["trace"]: r for r in read_csv(index_path)} if os.path.exists(index_path) else {}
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
        plot_run(trace, title_of(stem, index.get(stem)), os.path.join(fig_dir, stem + ".png"), "_moving_" in stem)
        n += 1
    summary = plot_summary(out_dir, fig_dir)
    print(f"plot_demo.py: wrote {n} run figures" + (" and moving_summary.png" if summary else "") + f" to {fig_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
