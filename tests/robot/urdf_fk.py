#!/usr/bin/env python3
"""Forward kinematics of a URDF chain computed independently of Parallax and urdfdom, for
tests/robot/test_urdf.cpp: the XML read with ElementTree, each joint's origin as
URDF defines it (translation xyz, then rotation Rz(yaw) Ry(pitch) Rx(roll)), a revolute joint
by Rodrigues' formula about its unit axis, a prismatic one along it.

Usage: urdf_fk.py URDF BASE TIP OUT [N]: writes N (default 50) lines to OUT, each the joint
values (uniform within the limits, continuous in [-pi, pi]; numpy seed 7) and then the tip
pose's rotation (row-major, 9 numbers) and translation (3), all with 17 significant digits.
Exits 77 without numpy.
"""
import sys
import xml.etree.ElementTree as ET

try:
    import numpy as np
except ImportError:
    print("urdf_fk.py: numpy missing; skipped")
    sys.exit(77)

path, base, tip, out = sys.argv[1:5]
count = int(sys.argv[5]) if len(sys.argv) > 5 else 50
joints = {j.find("child").get("link"): j for j in ET.parse(path).getroot().findall("joint")}


def vec(text, default):
    return np.array([float(v) for v in text.split()]) if text else np.array(default, dtype=float)


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def homogeneous(r, t):
    m = np.eye(4)
    m[:3, :3] = r
    m[:3, 3] = t
    return m


def rodrigues(axis, q):
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(q) * k + (1 - np.cos(q)) * (k @ k)


chain = []
link = tip
while link != base:
    j = joints[link]
    chain.append(j)
    link = j.find("parent").get("link")
chain.reverse()

rng = np.random.RandomState(7)
with open(out, "w") as f:
    for _ in range(count):
        t = np.eye(4)
        qs = []
        for j in chain:
            o = j.find("origin")
            xyz = vec(o.get("xyz") if o is not None else None, [0, 0, 0])
            rpy = vec(o.get("rpy") if o is not None else None, [0, 0, 0])
            t = t @ homogeneous(rpy_matrix(*rpy), xyz)
            kind = j.get("type")
            if kind == "fixed":
                continue
            a = j.find("axis")
            axis = vec(a.get("xyz") if a is not None else None, [1, 0, 0])
            axis = axis / np.linalg.norm(axis)
            lim = j.find("limit")
            if kind == "continuous" or lim is None:
                lo, hi = -np.pi, np.pi
            else:
                lo, hi = float(lim.get("lower")), float(lim.get("upper"))
            q = rng.uniform(lo, hi)
            qs.append(q)
            if kind == "prismatic":
                t = t @ homogeneous(np.eye(3), axis * q)
            else:
                t = t @ homogeneous(rodrigues(axis, q), np.zeros(3))
        f.write(" ".join("%.17g" % v for v in qs + list(t[:3, :3].reshape(-1)) + list(t[:3, 3])) + "\n")
print("urdf_fk.py: wrote", out)
