#!/usr/bin/env python3
"""Figures of a parallax_catch run: the catch envelope (grasp rate with its Wilson 95 %
interval against target speed and, when the run drew it, against latency; one line per sensor
and predictor) and the CDFs of the tracking and feature error p95 over runs.

    /usr/bin/python3 scripts/plot_catch.py DIR   # reads DIR/runs.csv, writes DIR/figures/

and, for the traces parallax_catch --trace writes (DIR/trace_*.csv), one figure of their
feature and tracking errors, the spread of the forecasts and the sensor's motion and grasp error
against time:

    /usr/bin/python3 scripts/plot_catch.py --trace OUT.png [LABEL=]TRACE.csv...

and one figure of what the arm does: the feature error, the image points in view, how often
a joint limit acts, the sensor's speed and its distance and angle from the grasp pose, with
the catch's tolerances:

    /usr/bin/python3 scripts/plot_catch.py --motion OUT.png [LABEL=]TRACE.csv...

(a LABEL= before a file names its line in the legend; by default the file's name does).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402


def wilson(k, n, z=1.96):
    if n == 0:
        return 0.0, 1.0
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z / d * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, c - h), min(1.0, c + h)


def cases(rows):
    out = {}
    for r in rows:
        out.setdefault((r["sensor"], r["predictor"], r["law"]), []).append(r)
    return out


def envelope(ax, groups, key, edges, scale, label):
    for (sensor, pred, law), rs in groups.items():
        xs, ys, lo, hi = [], [], [], []
        for a, b in zip(edges[:-1], edges[1:]):
            sel = [r for r in rs if a <= float(r[key]) < b + 1e-12]
            if not sel:
                continue
            k = sum(r["grasped"] == "1" for r in sel)
            p = k / len(sel)
            w = wilson(k, len(sel))
            xs.append((a + b) / 2 * scale)
            ys.append(p)
            lo.append(max(0.0, p - w[0]))
            hi.append(max(0.0, w[1] - p))
        ax.errorbar(xs, ys, yerr=[lo, hi], marker="o", capsize=3, label=f"{sensor} {pred} {law}")
    ax.set_xlabel(label)
    ax.set_ylabel("grasp rate (Wilson 95 %)")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)


def read_trace(f):
    """(legend name, rows) of a LABEL=FILE or FILE argument."""
    name = None
    if "=" in f and not os.path.exists(f):  # LABEL=FILE: the legend says LABEL
        name, f = f.split("=", 1)
    with open(f) as fh:
        rows = list(csv.DictReader(fh))
    return name or os.path.basename(f)[len("trace_"):-len(".csv")], rows


def save_panels(fig, axes, out):
    """A grid on every panel, the legend on the first, then the figure to OUT."""
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)  # the same lines in every panel
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"plot_catch: {out}")
    return 0


def motion(out, files):
    """The feature error, the image points in view, how often a joint limit acts, the sensor's
    speed, and its distance and angle from the grasp pose against time, with the catch's 5 mm
    and 2 degrees: how the arm moves while the image says how well it does."""
    fig, axes = plt.subplots(6, 1, figsize=(8, 11.5), sharex=True)
    for f in files:
        name, rows = read_trace(f)
        t = [float(r["t"]) for r in rows]
        for ax, key, scale in ((axes[0], "feature_error_px", 1), (axes[1], "visible", 1),
                               (axes[3], "speed_mps", 1000), (axes[4], "grasp_error_mm", 1),
                               (axes[5], "grasp_error_deg", 1)):
            ax.plot(t, [scale * float(r[key]) for r in rows], lw=0.8, label=name)
        if "limited" in rows[0]:  # the fraction of the last 20 samples (0.2 s) at a limit
            lim = [int(r["limited"]) for r in rows]
            axes[2].plot(t, [sum(lim[max(0, i - 19):i + 1]) / min(i + 1, 20)
                             for i in range(len(lim))], lw=0.8, label=name)
    axes[0].set_ylabel("feature error |s - s*| [px]")
    axes[1].set_ylabel("image points\nin view")
    axes[2].set_ylabel("a joint limit acts\n(fraction of 0.2 s)")
    axes[3].set_ylabel("sensor speed [mm/s]")
    axes[4].set_ylabel("from the grasp\npose [mm]")
    axes[5].set_ylabel("angle from the\ngrasp pose [deg]")
    axes[5].set_xlabel("t [s]")
    for ax, tol in ((axes[0], 5), (axes[4], 5), (axes[5], 2)):
        ax.axhline(tol, color="grey", ls=":", lw=1)
        ax.set_yscale("log")
    axes[3].set_yscale("log")
    axes[3].yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    axes[2].set_ylim(-0.05, 1.05)
    return save_panels(fig, axes, out)


def traces(out, files):
    """Feature and tracking errors against time, how far the forecasts of one camera's points
    disagree, the sensor's displacement since the feature error first fell below 5 px (the
    servo had settled), and its distance from the grasp pose: what the arm did while the
    features said how well it did."""
    fig, axes = plt.subplots(5, 1, figsize=(8, 10), sharex=True)
    for f in files:
        name, rows = read_trace(f)
        t = [float(r["t"]) for r in rows]
        fe = [float(r["feature_error_px"]) for r in rows]
        axes[0].plot(t, fe, lw=0.8, label=name)
        axes[1].plot(t, [float(r["tracking_error_px"]) for r in rows], lw=0.8, label=name)
        axes[2].plot(t, [float(r["prediction_spread_px"]) for r in rows], lw=0.8, label=name)
        settled = next((i for i, e in enumerate(fe) if e < 5), None)
        if settled is not None:
            p0 = [float(rows[settled][k]) for k in "xyz"]
            d = [1000 * math.dist([float(r[k]) for k in "xyz"], p0) for r in rows[settled:]]
            axes[3].plot(t[settled:], d, lw=0.8, label=name)
        axes[4].plot(t, [float(r["grasp_error_mm"]) for r in rows], lw=0.8, label=name)
    axes[0].set_ylabel("feature error |s - s*| [px]")
    axes[1].set_ylabel("tracking error [px]")
    axes[2].set_ylabel("forecasts' spread\nover one image [px]")
    axes[3].set_ylabel("sensor moved since\nsettled [mm]")
    axes[4].set_ylabel("from the grasp\npose [mm]")
    axes[4].set_xlabel("t [s]")
    for ax in axes[:3]:
        ax.axhline(5, color="grey", ls=":", lw=1)
        ax.set_yscale("log")
        ax.set_ylim(0.01 if ax is axes[2] else 0.1, 200)
    axes[4].axhline(5, color="grey", ls=":", lw=1)
    axes[4].set_yscale("log")
    return save_panels(fig, axes, out)


def main():
    if len(sys.argv) >= 4 and sys.argv[1] == "--trace":
        return traces(sys.argv[2], sys.argv[3:])
    if len(sys.argv) >= 4 and sys.argv[1] == "--motion":
        return motion(sys.argv[2], sys.argv[3:])
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    d = sys.argv[1]
    with open(os.path.join(d, "runs.csv")) as f:
        rows = list(csv.DictReader(f))
    groups = cases(rows)
    fig_dir = os.path.join(d, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    vmax = max(float(r["speed_mps"]) for r in rows)
    n = max(1, math.ceil(vmax / 0.025 - 1e-9))
    fig, ax = plt.subplots(figsize=(7, 4))
    envelope(ax, groups, "speed_mps", [0.025 * i for i in range(n + 1)], 100,
             "target speed [cm/s] (2.5 cm/s bins)")
    ax.axvline(2.0, color="grey", ls=":", lw=1)
    ax.text(2.1, 0.05, "thesis 2 cm/s", fontsize=7, color="grey")
    fig.tight_layout()
    fig.savefig(os.path.join(fig_dir, "catch_envelope_speed.png"), dpi=120)
    lat = sorted({round(float(r["latency_s"]), 6) for r in rows})
    if len(lat) > 1:
        fig, ax = plt.subplots(figsize=(7, 4))
        edges = [0, 0.02, 0.04, 0.07, 0.1, 0.15, 0.21]
        envelope(ax, groups, "latency_s", edges, 1000, "latency [ms] (bins 0-20-40-70-100-150-210)")
        fig.tight_layout()
        fig.savefig(os.path.join(fig_dir, "catch_envelope_latency.png"), dpi=120)
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    for ax, col, name in ((axes[0], "track_p95_px", "tracking error p95 [px]"),
                          (axes[1], "feature_p95_px", "feature error p95 while moving [px]")):
        for (sensor, pred, law), rs in groups.items():
            v = sorted(float(r[col]) for r in rs)
            ax.plot(v, [(i + 1) / len(v) for i in range(len(v))], label=f"{sensor} {pred} {law}")
        ax.axvline(5, color="grey", ls=":", lw=1)
        ax.set_xscale("symlog", linthresh=1)
        ax.set_xlabel(name)
        ax.set_ylabel("fraction of runs")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(fig_dir, "catch_error_cdf.png"), dpi=120)
    print(f"plot_catch: figures in {fig_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
