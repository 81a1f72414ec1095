#!/usr/bin/env python3
"""Calibration files written by the real tools, for tests/calib/test_files.cpp.

- OpenCV's own cv2.FileStorage (python3-opencv) writes one camera and two stereo pairs, as
  OpenCV's calibration programs do: camera_matrix / distortion_coefficients / image_width /
  image_height; K1 D1 K2 D2 R T with the image size; M1 D1 M2 D2 R T without it (the names of
  OpenCV's stereo_calib sample).
- A ROS camera_info file in the layout ROS's camera_calibration writes (its calibrator's
  yaml(): numpy.array2string with precision 5 for K and P, 8 for R, "%8f" for D), made here
  with numpy the same way.

Usage: tool_files.py DIR. Exits 77 (ctest: skipped) without numpy or cv2.
"""
import math
import os
import sys

try:
    import numpy as np
except ImportError:
    print("tool_files.py: numpy missing (python3-numpy); skipped")
    sys.exit(77)

out = sys.argv[1]
os.makedirs(out, exist_ok=True)

# Thesis Table 5.1 (the C270 at 320 x 240).
K = np.array([[408.93022, 0.0, 162.62803], [0.0, 408.45085, 118.941], [0.0, 0.0, 1.0]])
D = np.array([[-0.01386, 0.1752, -0.00125, -0.00132, 0.0]])
# The right camera: another focal length; the pair verged 15 deg per camera, 12 cm, with a
# small roll, as the test computes it independently.
K2 = np.array([[410.5, 0.0, 158.25], [0.0, 410.0, 121.5], [0.0, 0.0, 1.0]])
D2 = np.array([[-0.02, 0.15, 0.001, -0.0005, 0.01]])


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


# Left camera turned +15 deg about its y toward the right one, the right one -15 deg, centres
# at x = -0.06 and +0.06 in the sensor frame; the right camera also rolled 0.5 deg about its z.
th = math.radians(15)
s_R_l = rot_y(th)
s_R_r = rot_y(-th) @ rot_z(math.radians(0.5))
c_l = np.array([-0.06, 0, 0])
c_r = np.array([0.06, 0, 0])
R = s_R_r.T @ s_R_l                     # X_r = R X_l + T
T = (s_R_r.T @ (c_l - c_r)).reshape(3, 1)

try:
    import cv2
except ImportError:
    cv2 = None

if cv2 is not None:
    fs = cv2.FileStorage(os.path.join(out, "opencv_camera.yml"), cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", 320)
    fs.write("image_height", 240)
    fs.write("camera_matrix", K)
    fs.write("distortion_coefficients", D)
    fs.release()
    fs = cv2.FileStorage(os.path.join(out, "opencv_stereo.yml"), cv2.FILE_STORAGE_WRITE)
    fs.write("image_width", 320)
    fs.write("image_height", 240)
    for name, value in (("K1", K), ("D1", D), ("K2", K2), ("D2", D2), ("R", R), ("T", T)):
        fs.write(name, value)
    fs.release()
    fs = cv2.FileStorage(os.path.join(out, "opencv_stereo_m.yml"), cv2.FILE_STORAGE_WRITE)
    for name, value in (("M1", K), ("D1", D), ("M2", K2), ("D2", D2), ("R", R), ("T", T)):
        fs.write(name, value)
    fs.release()
    # The two files of OpenCV's samples/cpp/stereo_calib.cpp: intrinsics (M1 D1 M2 D2, here
    # 8-coefficient rational vectors as CALIB_RATIONAL_MODEL gives) and extrinsics (R T R1 R2
    # P1 P2 Q from cv2.stereoRectify), T in millimetres as a calibration with 1 mm squares
    # would give it.
    D8 = np.array([[0.0371, -0.4591, 0.0008, -0.0011, 0.0, 0.0, 0.0, -0.9257]])
    D8b = np.array([[0.1355, -0.9803, -0.0004, 0.0007, 0.0, 0.0, 0.0, -1.7445]])
    fs = cv2.FileStorage(os.path.join(out, "intrinsics.yml"), cv2.FILE_STORAGE_WRITE)
    for name, value in (("M1", K), ("D1", D8), ("M2", K2), ("D2", D8b)):
        fs.write(name, value)
    fs.release()
    T_mm = T * 1000.0
    R1, R2, P1, P2, Q, _, _ = cv2.stereoRectify(K, D8, K2, D8b, (320, 240), R, T_mm, flags=0,
                                                alpha=-1)
    fs = cv2.FileStorage(os.path.join(out, "extrinsics.yml"), cv2.FILE_STORAGE_WRITE)
    for name, value in (("R", R), ("T", T_mm), ("R1", R1), ("R2", R2), ("P1", P1), ("P2", P2),
                        ("Q", Q)):
        fs.write(name, value)
    fs.release()
    # A ROS stereo pair as camera_calibration writes it (left.yaml, right.yaml): the raw
    # intrinsics, and the rectification OpenCV's stereoRectify computes, in metres.
    R1, R2, P1, P2, _, _, _ = cv2.stereoRectify(K, D, K2, D2, (320, 240), R, T, flags=0, alpha=0)
    ros_pair = (R1, R2, P1, P2)


def format_mat(x, precision):
    return "[%s]" % (np.array2string(x, precision=precision, suppress_small=True, separator=", ")
                     .replace("[", "").replace("]", "").replace("\n", "\n        "))


P = np.hstack([K, np.zeros((3, 1))])
ros = "\n".join([
    "image_width: %d" % 320,
    "image_height: %d" % 240,
    "camera_name: narrow_stereo",
    "camera_matrix:",
    "  rows: 3",
    "  cols: 3",
    "  data: " + format_mat(K.reshape(-1), 5),
    "distortion_model: plumb_bob",
    "distortion_coefficients:",
    "  rows: 1",
    "  cols: 5",
    "  data: [%s]" % ", ".join("%8f" % x for x in D.reshape(-1)),
    "rectification_matrix:",
    "  rows: 3",
    "  cols: 3",
    "  data: " + format_mat(np.eye(3).reshape(-1), 8),
    "projection_matrix:",
    "  rows: 3",
    "  cols: 4",
    "  data: " + format_mat(P.reshape(-1), 5),
    "",
])
with open(os.path.join(out, "ros_camera.yaml"), "w") as f:
    f.write(ros)


def ros_text(name, k, model, d, r, p):
    return "\n".join([
        "image_width: 320", "image_height: 240", "camera_name: " + name,
        "camera_matrix:", "  rows: 3", "  cols: 3", "  data: " + format_mat(k.reshape(-1), 5),
        "distortion_model: " + model, "distortion_coefficients:", "  rows: 1",
        "  cols: %d" % d.size, "  data: [%s]" % ", ".join("%8f" % x for x in d.reshape(-1)),
        "rectification_matrix:", "  rows: 3", "  cols: 3",
        "  data: " + format_mat(r.reshape(-1), 8),
        "projection_matrix:", "  rows: 3", "  cols: 4", "  data: " + format_mat(p.reshape(-1), 5),
        ""])


if cv2 is not None:
    R1, R2, P1, P2 = ros_pair
    with open(os.path.join(out, "ros_left.yaml"), "w") as f:
        f.write(ros_text("narrow_stereo/left", K, "plumb_bob", D, R1, P1))
    with open(os.path.join(out, "ros_right.yaml"), "w") as f:
        f.write(ros_text("narrow_stereo/right", K2, "plumb_bob", D2, R2, P2))
    np.savetxt(os.path.join(out, "ros_pair_projections.txt"), np.vstack([P1, P2]), fmt="%.17g")

if cv2 is None:
    print("tool_files.py: cv2 missing (python3-opencv); OpenCV files not written; skipped")
    sys.exit(77)
print("tool_files.py: wrote", out)
