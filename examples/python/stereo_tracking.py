#!/usr/bin/env python3
"""Stereo tracking of a moving target with a predictor: the thesis's verged rig (b = 11 cm,
θ = 30°) follows a 4 cm square that slides at 2 cm/s, with the plain servo (P law) and with the
tracking servo (a constant-velocity Kalman filter per image point and the predictor
feed-forward law). The plain servo lags by about speed / λ. The tracking servo does not.

    PYTHONPATH=build/test/python /usr/bin/python3 examples/python/stereo_tracking.py [out.png]

The sensor's pose is integrated here with numpy (each twist held over a step); features are
exact projections with 0.5 px of noise (f = 800 px), seeded.
"""

import math
import sys

import numpy as np

import parallax as px

RIG = px.StereoRig.verged(0.11, math.radians(30))
SQUARE = np.array([[-0.02, 0.02, 0.02, -0.02], [-0.02, -0.02, 0.02, 0.02], [0.0] * 4])
DEPTH = 0.15  # the goal: the square 15 cm in front of the sensor
SPEED = np.array([0.02, 0.0, 0.0])  # [m/s]


def rotation(w):
    th = np.linalg.norm(w)
    k = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    if th < 1e-12:
        return np.eye(3) + k
    return np.eye(3) + math.sin(th) / th * k + (1 - math.cos(th)) / th**2 * k @ k


def features(offset, rot, pos):
    pts = rot.T @ (SQUARE + offset[:, None] - pos[:, None])
    pts[2] += DEPTH
    return np.concatenate([RIG.project(pts[:, i])[0] for i in range(4)])


def run(servo, seconds=10.0, dt=0.01, noise=0.5 / 800, seed=3):
    rng = np.random.default_rng(seed)
    rot, pos = np.eye(3), np.zeros(3)
    t_axis, lag = [], []
    for k in range(int(seconds / dt)):
        t = k * dt
        s = features(SPEED * t, rot, pos) + rng.normal(0, noise, 16)
        servo.observe(t, s)
        status, v = servo.update(t)
        if status != px.Status.ok:
            sys.exit(f"stereo_tracking: the servo stopped at t = {t:.2f} s: {status.name}")
        pos = pos + rot @ v[:3] * dt
        rot = rot @ rotation(v[3:] * dt)
        t_axis.append(t)
        lag.append(1000 * np.linalg.norm((SPEED * t - pos)[:2]))  # [mm] in the image plane
    return np.array(t_axis), np.array(lag)


def main():
    desired = features(np.zeros(3), np.eye(3), np.zeros(3))
    plain = px.StereoServo(desired, rig=RIG, gain=1.0)
    # R is inflated to σ = 2 px, four times the true noise: with σ = 0.5 px the filters trust
    # their first frames, whose velocity (noise over 10 ms, ≈ 70 px/s) the feed-forward law
    # turns into a twist of 0.5 m/s, and the loop stops within 0.12 s (a ray pair beyond
    # max_residual: outlier).
    tracking = px.StereoTrackingServo4(desired=desired, rig=RIG, gain=1.0, acceleration=0.05,
                                       measurement_sigma=2.0 / 800)
    t, lag_plain = run(plain)
    _, lag_tracking = run(tracking)
    late = t > 6.0
    print(f"stereo_tracking: mean lag over the last 4 s: plain servo {lag_plain[late].mean():.1f} mm, "
          f"tracking servo {lag_tracking[late].mean():.2f} mm (target at 20 mm/s, λ = 1 /s)")
    if not lag_tracking[late].mean() < 0.2 * lag_plain[late].mean():
        sys.exit("stereo_tracking: the tracking servo did not remove the lag")
    if len(sys.argv) > 1:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4))
        ax.plot(t, lag_plain, label="plain servo (P law)")
        ax.plot(t, lag_tracking, label="tracking servo (KF + predictor feed-forward)")
        ax.set(xlabel="t [s]", ylabel="lag behind the target [mm]",
               title="A target sliding at 2 cm/s, verged stereo rig")
        ax.legend()
        fig.tight_layout()
        fig.savefig(sys.argv[1], dpi=100)
        print(f"stereo_tracking: wrote {sys.argv[1]}")


if __name__ == "__main__":
    main()
