#!/usr/bin/env python3
"""Projections and undistortions computed by OpenCV (python3-opencv), for
tests/camera/test_opencv_distortion.cpp.

For each of OpenCV's distortion vectors (4, 5, 8, 12 and 14 coefficients) and the fisheye
model, camera-frame points spread over a 640 x 480 image are projected with cv2.projectPoints
(cv2.fisheye.projectPoints), and the pixels OpenCV produced are undistorted back to
normalized points with cv2.undistortPointsIter (cv2.fisheye.undistortPoints), iterated until
its own criterion of 1e-15 is met.

Output (DIR/opencv_distortion.txt), one record per line, numbers with 17 digits:
  case NAME MODEL fx fy cx cy n c1 ... cn      MODEL: pinhole or fisheye
  point X Y Z u v x y                           (u, v) OpenCV's pixel, (x, y) its undistortion

Usage: opencv_distortion.py DIR. Exits 77 (ctest: skipped) without numpy or cv2.
"""
import os
import sys

try:
    import numpy as np
    import cv2
except ImportError as e:
    print("opencv_distortion.py: %s (python3-numpy, python3-opencv); skipped" % e)
    sys.exit(77)

out = sys.argv[1]
os.makedirs(out, exist_ok=True)

fx, fy, cx, cy = 600.0, 605.0, 320.0, 240.0
K = np.array([[fx, 0, cx], [0, fy, cy], [0, 0, 1]], dtype=np.float64)

# Coefficient sets in OpenCV's order (k1 k2 p1 p2 k3 k4 k5 k6 s1 s2 s3 s4 tx ty). The 8-term
# set has the shape of a real stereo_calib.cpp result (k1, k2 and k6 only), the others add
# tangential, prism and tilt terms of the size calibrations report.
cases = [
    ("plumb_bob_4", "pinhole", [-0.28, 0.09, 0.0012, -0.0008]),
    ("plumb_bob_5", "pinhole", [-0.01386, 0.1752, -0.00125, -0.00132, 0.004]),
    ("rational_8", "pinhole", [0.0371, -0.4591, 0.0, 0.0, 0.0, 0.0, 0.0, -0.9257]),
    ("rational_8_full", "pinhole", [-0.31, 0.12, 0.001, -0.0006, -0.02, 0.05, 0.01, 0.004]),
    ("thin_prism_12", "pinhole",
     [-0.31, 0.12, 0.001, -0.0006, -0.02, 0.05, 0.01, 0.004, 0.0021, -0.0004, -0.0017, 0.0003]),
    ("tilted_14", "pinhole",
     [-0.31, 0.12, 0.001, -0.0006, -0.02, 0.05, 0.01, 0.004, 0.0021, -0.0004, -0.0017, 0.0003,
      0.012, -0.008]),
    ("fisheye_4", "fisheye", [0.031, -0.012, 0.0043, -0.0011]),
]

# Ideal normalized points over the image (a 13 x 10 grid inside the undistorted view, corners
# included) at depths from 0.4 to 2.5 m.
rng = np.random.default_rng(7)
xs = np.linspace(-0.5, 0.5, 13)
ys = np.linspace(-0.38, 0.38, 10)
pts = []
for x in xs:
    for y in ys:
        z = rng.uniform(0.4, 2.5)
        pts.append([x * z, y * z, z])
P = np.array(pts, dtype=np.float64)
crit = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 1000, 1e-15)

lines = []
for name, model, c in cases:
    D = np.array(c, dtype=np.float64)
    if model == "fisheye":
        uv, _ = cv2.fisheye.projectPoints(P.reshape(-1, 1, 3), np.zeros(3), np.zeros(3), K, D)
        uv = uv.reshape(-1, 2)
        xy = cv2.fisheye.undistortPoints(uv.reshape(-1, 1, 2), K, D, criteria=crit).reshape(-1, 2)
    else:
        uv, _ = cv2.projectPoints(P, np.zeros(3), np.zeros(3), K, D)
        uv = uv.reshape(-1, 2)
        xy = cv2.undistortPointsIter(uv.reshape(-1, 1, 2), K, D, None, None, crit).reshape(-1, 2)
    lines.append(" ".join(["case", name, model] + ["%.17g" % v for v in (fx, fy, cx, cy)] +
                          [str(len(c))] + ["%.17g" % v for v in c]))
    for p, q, r in zip(P, uv, xy):
        lines.append(" ".join(["point"] + ["%.17g" % v for v in (*p, *q, *r)]))

with open(os.path.join(out, "opencv_distortion.txt"), "w") as f:
    f.write("\n".join(lines) + "\n")
print("opencv_distortion.py: %d cases, %d points each" % (len(cases), len(P)))
