#!/usr/bin/env python3
"""The classic image-based visual servo (Corke, Robotics, Vision and Control, ch. 15): a camera
servos 4 points of a square to their view from a goal pose, and the image-plane trajectories,
the twist and the feature error are plotted.

    PYTHONPATH=build/test/python /usr/bin/python3 examples/python/ibvs_classic.py [out.png]

The camera's motion is integrated here with numpy (the twist held over each step, in the
camera frame); parallax computes the twist: parallax.MonoServo, 4 points, Z = 1 m assumed.
"""

import math
import sys

import numpy as np

import parallax as px

# A 20 cm square in the plane z = 0 of the world, and a C270-like camera.
TARGET = np.array([[-0.1, 0.1, 0.1, -0.1], [-0.1, -0.1, 0.1, 0.1], [0.0, 0.0, 0.0, 0.0]])
CAMERA = px.PinholeCamera(fx=800, fy=800, cx=320, cy=240, width=640, height=480)


def rotation(w):
    """exp([w]x), Rodrigues."""
    th = np.linalg.norm(w)
    k = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    if th < 1e-12:
        return np.eye(3) + k
    return np.eye(3) + math.sin(th) / th * k + (1 - math.cos(th)) / th**2 * k @ k


def features(rot, pos):
    """Normalized image points [x1, y1, ...] of the target from the camera pose (rot, pos)."""
    pc = rot.T @ (TARGET - pos[:, None])
    return (pc[:2] / pc[2]).flatten(order="F")


def main():
    goal = features(np.eye(3), np.array([0.0, 0.0, -1.0]))
    servo = px.MonoServo(desired=goal, depth=1.0, gain=0.5)
    rot, pos = rotation(np.array([0.1, -0.15, 0.6])), np.array([0.15, -0.1, -1.6])
    dt, steps = 0.02, 1000
    pixels, twists, errors = [], [], []
    for k in range(steps):
        s = features(rot, pos)
        servo.observe(k * dt, s)
        status, v = servo.update(k * dt)
        if status != px.Status.ok:
            sys.exit(f"ibvs_classic: the servo stopped at step {k}: {status.name}")
        pixels.append([CAMERA.to_pixel(s[2 * i:2 * i + 2]) for i in range(4)])
        twists.append(v)
        errors.append(np.abs(servo.state["error"]).max() * CAMERA.fx)
        pos = pos + rot @ v[:3] * dt
        rot = rot @ rotation(v[3:] * dt)
    print(f"ibvs_classic: feature error {errors[0]:.1f} px at the start, {errors[-1]:.3f} px "
          f"after {steps * dt:.0f} s; camera at {np.round(pos, 4)} (goal [0, 0, -1])")
    if errors[-1] > 0.1:
        sys.exit("ibvs_classic: did not converge to 0.1 px")
    if len(sys.argv) > 1:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        pixels, twists = np.array(pixels), np.array(twists)
        t = np.arange(steps) * dt
        fig, ax = plt.subplots(1, 3, figsize=(14, 4))
        for i in range(4):
            ax[0].plot(pixels[:, i, 0], pixels[:, i, 1])
            ax[0].plot(*CAMERA.to_pixel(goal[2 * i:2 * i + 2]), "k+")
        ax[0].set(xlim=(0, 640), ylim=(480, 0), title="image points [px]", aspect="equal")
        ax[1].plot(t, twists)
        ax[1].legend(["vx", "vy", "vz", "wx", "wy", "wz"])
        ax[1].set(title="twist [m/s, rad/s]", xlabel="t [s]")
        ax[2].semilogy(t, errors)
        ax[2].set(title="max feature error [px]", xlabel="t [s]")
        fig.tight_layout()
        fig.savefig(sys.argv[1], dpi=100)
        print(f"ibvs_classic: wrote {sys.argv[1]}")


if __name__ == "__main__":
    main()
