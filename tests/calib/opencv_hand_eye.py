#!/usr/bin/env python3
"""Hand-eye stations and OpenCV's solutions, for tests/calib/test_hand_eye.cpp and the
parallax_calibrate hand-eye test.

An eye-in-hand rig: a true flange_T_sensor X, 12 flange poses base_T_flange_i about a target
fixed in the base, and the target seen by the sensor, sensor_T_target_i = X^-1 base_T_flange_i^-1
base_T_target. Two sets: exact, and with noise on both sides (0.2 deg and 0.5 mm on the flange,
0.3 deg and 1 mm on the target). cv2.calibrateHandEye (python3-opencv) solves each with the
Park-Martin and the Tsai-Lenz methods.

Output in DIR:
  hand_eye_<set>.yaml         the stations, in the layout parallax_calibrate hand-eye reads
  hand_eye_<set>_opencv.txt   lines "truth|park|tsai r00 ... r22 tx ty tz" (X, row-major)

Usage: opencv_hand_eye.py DIR. Exits 77 (ctest: skipped) without numpy or cv2.
"""
import math
import os
import sys

try:
    import numpy as np
    import cv2
except ImportError as e:
    print("opencv_hand_eye.py: %s (python3-numpy, python3-opencv); skipped" % e)
    sys.exit(77)

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
rng = np.random.default_rng(20261220)


def rodrigues(v):
    return cv2.Rodrigues(np.asarray(v, dtype=np.float64).reshape(3, 1))[0]


def pose(r, t):
    m = np.eye(4)
    m[:3, :3] = r
    m[:3, 3] = t
    return m


def inv(m):
    r, t = m[:3, :3], m[:3, 3]
    return pose(r.T, -r.T @ t)


# X: the sensor 8 cm ahead of the flange, 3 cm off its axis, turned 10 deg about x and 5 about z.
X = pose(rodrigues([math.radians(10), 0, math.radians(5)]), [0.03, -0.01, 0.08])
base_T_target = pose(rodrigues([0, math.radians(180), 0]), [0.45, 0.05, 0.0])
stations = []
for i in range(12):
    # The flange 30-40 cm above the target, looking down at it, tilted up to 25 deg.
    tilt = rng.uniform(-1, 1, 3) * math.radians(25)
    r = rodrigues([math.pi, 0, 0]) @ rodrigues(tilt)
    t = np.array([0.45, 0.05, 0.0]) + np.array([rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1),
                                                 rng.uniform(0.3, 0.4)])
    g = pose(r, t)
    c = inv(X) @ inv(g) @ base_T_target
    stations.append((g, c))


def noisy(m, deg, metres):
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    return pose(m[:3, :3] @ rodrigues(axis * math.radians(rng.normal(0, deg))),
                m[:3, 3] + rng.normal(0, metres, 3))


sets = {
    "exact": stations,
    "noisy": [(noisy(g, 0.2, 0.0005), noisy(c, 0.3, 0.001)) for g, c in stations],
}


def rows(m):
    return ", ".join("%.17g" % v for v in m)


for name, st in sets.items():
    with open(os.path.join(out, "hand_eye_%s.yaml" % name), "w") as f:
        f.write("# hand-eye stations: the flange in the base and the target in the sensor frame\n")
        f.write("stations:\n")
        for g, c in st:
            f.write("  - base_T_flange:\n      rotation: [%s]\n      translation: [%s]\n"
                    % (rows(g[:3, :3].reshape(-1)), rows(g[:3, 3])))
            f.write("    sensor_T_target:\n      rotation: [%s]\n      translation: [%s]\n"
                    % (rows(c[:3, :3].reshape(-1)), rows(c[:3, 3])))
    Rg = [g[:3, :3] for g, _ in st]
    tg = [g[:3, 3].reshape(3, 1) for g, _ in st]
    Rc = [c[:3, :3] for _, c in st]
    tc = [c[:3, 3].reshape(3, 1) for _, c in st]
    lines = ["truth " + " ".join("%.17g" % v for v in list(X[:3, :3].reshape(-1)) + list(X[:3, 3]))]
    for method, label in ((cv2.CALIB_HAND_EYE_PARK, "park"), (cv2.CALIB_HAND_EYE_TSAI, "tsai")):
        r, t = cv2.calibrateHandEye(Rg, tg, Rc, tc, method=method)
        lines.append(label + " " + " ".join("%.17g" % v for v in list(r.reshape(-1)) +
                                            list(t.reshape(-1))))
    with open(os.path.join(out, "hand_eye_%s_opencv.txt" % name), "w") as f:
        f.write("\n".join(lines) + "\n")
print("opencv_hand_eye.py: wrote", out)
