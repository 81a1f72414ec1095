"""The parallax Python module against the C++ library and against independent references.

Run by ctest (tests/CMakeLists.txt) with PYTHONPATH at the built module and
PARALLAX_PYTHON_REFERENCE at the C++ program tests/python/reference.cpp, whose output is the
C++ side of every equality below: the same calls on the same inputs, to the last bit.
"""

import ast
import math
import os
import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest

import parallax as px


# ---------------------------------------------------------------- the C++ side, to the bit


@pytest.fixture(scope="module")
def cpp():
    exe = os.environ.get("PARALLAX_PYTHON_REFERENCE")
    if not exe:
        pytest.skip("PARALLAX_PYTHON_REFERENCE is not set (ctest sets it)")
    out = subprocess.run([exe], check=True, capture_output=True, text=True).stdout
    table = {}
    for line in out.splitlines():
        name, *values = line.split()
        if name.endswith("status"):
            table.setdefault(name, []).append(px.Status(int(values[0])))
        else:
            table.setdefault(name, []).append(np.array([float.fromhex(v) for v in values]))
    return table


def same_bits(python_value, cpp_value):
    a = np.asarray(python_value, dtype=float).flatten(order="F")
    assert a.shape == cpp_value.shape
    assert a.tobytes() == cpp_value.tobytes(), f"{a} != {cpp_value}"


def camera():
    return px.PinholeCamera(
        fx=812.5, fy=807.25, cx=321.5, cy=238.75, width=640, height=480,
        distortion=px.BrownConrady(k1=-0.21, k2=0.083, p1=0.0011, p2=-0.0007, k3=-0.012))


def rig():
    return px.StereoRig.verged(0.11, 0.5235987755982988)


def test_camera_is_the_cpp_camera(cpp):
    pr = camera().project(np.array([0.031, -0.022, 0.47]))
    same_bits(pr.uv, cpp["project.uv"][0])
    same_bits(pr.xy, cpp["project.xy"][0])
    assert pr.status == cpp["project.status"][0] == px.Status.ok
    xy, st = camera().to_normalized(np.array([401.25, 190.5]))
    same_bits(xy, cpp["to_normalized.xy"][0])
    assert st == cpp["to_normalized.status"][0]
    same_bits(camera().to_pixel(np.array([0.12, -0.07])), cpp["to_pixel"][0])


def test_rig_triangulation_and_interaction_are_the_cpp_ones(cpp):
    r = rig()
    same_bits(r.left_T_sensor, cpp["rig.left"][0])
    same_bits(r.right_T_sensor, cpp["rig.right"][0])
    s, st = r.project(np.array([0.013, -0.021, 0.29]))
    same_bits(s, cpp["rig.project"][0])
    assert st == cpp["rig.project.status"][0]
    t = px.triangulate(r, np.array([-0.3, 0.07]), np.array([0.39, 0.071]), 1e-6, 0.05)
    same_bits(t.point, cpp["triangulate.point"][0])
    same_bits([t.residual], cpp["triangulate.residual"][0])
    assert t.status == cpp["triangulate.status"][0]
    l2, st = px.point_interaction(0.13, -0.08, 0.61)
    same_bits(l2, cpp["point_interaction"][0])
    assert st == cpp["point_interaction.status"][0]
    l4, st = px.stereo_point_interaction(r, np.array([0.013, -0.021, 0.29]))
    same_bits(l4, cpp["stereo_point_interaction"][0])
    assert st == cpp["stereo_point_interaction.status"][0]


def test_servos_give_the_cpp_twists_to_the_bit(cpp):
    mono = px.MonoServo(desired=np.array([-0.1, -0.1, 0.1, -0.1, 0.1, 0.1, -0.1, 0.1]),
                        depth=0.8, gain=0.7)
    m0 = np.array([-0.13, -0.08, 0.09, -0.12, 0.12, 0.07, -0.11, 0.13])
    delta = np.array([0.001, 0.0005, -0.0007, 0.0011, 0.0003, -0.0009, 0.0002, 0.0004])
    for k in range(20):
        t = k * 0.01
        assert mono.observe(t, m0 + float(k) * delta) == px.Status.ok
        st, v = mono.update(t)
        assert st == cpp["mono.status"][k]
        same_bits(v, cpp["mono.twist"][k])
    same_bits(mono.state["pseudo_inverse"], cpp["mono.pseudo_inverse"][0])

    r = rig()
    goal = np.array([[-0.02, 0.02, 0.0], [-0.015, -0.015, 0.02], [0.1, 0.1, 0.1]])
    p0 = np.array([[-0.03, 0.025, 0.004], [-0.02, -0.01, 0.026], [0.13, 0.125, 0.14]])
    desired = np.concatenate([r.project(goal[:, i])[0] for i in range(3)])
    m0 = np.concatenate([r.project(p0[:, i])[0] for i in range(3)])
    stereo = px.StereoServo(desired, rig=r, gain=(1.2, 0.4, 9.0))
    assert type(stereo).__name__ == "StereoServo3"
    for k in range(20):
        t = k * 0.01
        stereo.observe(t, m0 * (1.0 + k * 0.002))
        st, v = stereo.update(t)
        assert st == cpp["stereo.status"][k]
        same_bits(v, cpp["stereo.twist"][k])


def test_the_tracking_servo_gives_the_cpp_twists_to_the_bit(cpp):
    r = rig()
    goal = np.array([[-0.02, 0.02, 0.02, -0.02], [-0.02, -0.02, 0.02, 0.02], [0.1] * 4])
    p0 = goal.copy()
    p0[2] = 0.12
    desired = np.concatenate([r.project(goal[:, i])[0] for i in range(4)])
    m0 = np.concatenate([r.project(p0[:, i])[0] for i in range(4)])
    servo = px.StereoTrackingServo4(desired=desired, rig=r, gain=0.9, acceleration=0.05,
                                    measurement_sigma=0.005, initial_variance=1e-4)
    delta = np.full(16, 0.0004)
    for k in range(20):
        t = k * 0.01
        servo.observe(t, m0 + float(k) * delta)
        st, v = servo.update(t)
        assert st == cpp["tracking.status"][k]
        same_bits(v, cpp["tracking.twist"][k])
    same_bits(servo.state["target_velocity"], cpp["tracking.target_velocity"][0])


def test_a_tracking_servo_of_6_points_with_eq_2_9_is_the_cpp_one(cpp):
    desired = np.array([-0.1, -0.1, 0.1, -0.1, 0.1, 0.1, -0.1, 0.1, 0.0, -0.12, 0.0, 0.12])
    m0 = desired * 1.2 + 0.01
    delta = np.arange(12) * 0.0002 - 0.0011
    servo = px.MonoTrackingServo(desired, depth=0.6, gain=0.8, law="feed_forward",
                                 smoothing=0.05, acceleration=0.05)
    assert type(servo).__name__ == "MonoTrackingServo6"
    for k in range(20):
        servo.observe(k * 0.01, m0 + float(k) * delta)
        st, v = servo.update(k * 0.01)
        assert st == cpp["ff6.status"][k]
        same_bits(v, cpp["ff6.twist"][k])


def expm(w):
    """exp([w]x) by Rodrigues' formula."""
    th = np.linalg.norm(w)
    k = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    if th < 1e-12:
        return np.eye(3) + k
    return np.eye(3) + math.sin(th) / th * k + (1 - math.cos(th)) / th**2 * k @ k


# ---------------------------------------------------------------- independent references


def test_point_interaction_is_the_derivative_of_the_projection():
    # ṡ = L (v, ω) for a camera moving with twist (v, ω) in its own frame: a point P in the
    # camera frame moves as Ṗ = −v − ω × P. Finite differences of x = X/Z, y = Y/Z.
    rng = np.random.default_rng(7)
    for _ in range(20):
        p = np.array([rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(0.3, 2.0)])
        l, st = px.point_interaction(p[0] / p[2], p[1] / p[2], p[2])
        assert st == px.Status.ok
        twist = rng.normal(size=6)
        h = 1e-7
        def xy(q):
            return q[:2] / q[2]
        dp = -twist[:3] - np.cross(twist[3:], p)
        numeric = (xy(p + h * dp) - xy(p - h * dp)) / (2 * h)
        np.testing.assert_allclose(l @ twist, numeric, rtol=1e-6, atol=1e-8)


def test_triangulation_recovers_the_point():
    r = rig()
    for p in ([0.0, 0.0, 0.3], [0.05, -0.03, 0.2], [-0.04, 0.02, 0.6]):
        s, st = r.project(np.array(p))
        assert st == px.Status.ok
        t = px.triangulate(r, s[:2], s[2:])
        assert t.valid and t.status == px.Status.ok
        np.testing.assert_allclose(t.point, p, atol=1e-12)


def test_the_point3d_servo_gives_the_cpp_twists_to_the_bit(cpp):
    r = rig()
    goal = np.array([[-0.02, 0.02, 0.02, -0.02], [-0.02, -0.02, 0.02, 0.02], [0.2] * 4])
    p0 = np.array([[-0.03, 0.025, 0.03, -0.01], [-0.02, -0.01, 0.026, 0.03],
                   [0.23, 0.22, 0.25, 0.24]])
    servo = px.StereoPoint3DServo(goal.flatten(order="F"), rig=r, gain=0.8)
    assert type(servo).__name__ == "StereoPoint3DServo4" and servo.dim == 12
    m0 = np.concatenate([r.project(p0[:, i])[0] for i in range(4)])
    for k in range(20):
        servo.observe(k * 0.01, m0 * (1.0 + k * 0.002))
        st, v = servo.update(k * 0.01)
        assert st == cpp["point3d.status"][k]
        same_bits(v, cpp["point3d.twist"][k])
    same_bits(servo.state["features"], cpp["point3d.features"][0])
    same_bits(servo.state["interaction"], cpp["point3d.interaction"][0])


def test_the_point3d_interaction_is_the_motion_of_a_point_at_rest():
    # L = [-I [P]x]: for a point at rest and the sensor's twist (v, w), dP/dt = -v - w x P.
    r = rig()
    goal = np.array([[-0.02, 0.02, 0.0], [-0.015, -0.015, 0.02], [0.2, 0.2, 0.21]])
    servo = px.StereoPoint3DServo(goal.flatten(order="F"), rig=r)
    p = np.array([[-0.03, 0.025, 0.004], [-0.02, -0.01, 0.026], [0.23, 0.225, 0.24]])
    servo.observe(0.0, np.concatenate([r.project(p[:, i])[0] for i in range(3)]))
    assert servo.update(0.0)[0] == px.Status.ok
    L, s = servo.state["interaction"], servo.state["features"]
    np.testing.assert_allclose(s, p.flatten(order="F"), atol=1e-12)
    twist = np.array([0.01, -0.02, 0.015, 0.2, -0.1, 0.3])
    for i in range(3):
        dp = -twist[:3] - np.cross(twist[3:], p[:, i])
        np.testing.assert_allclose(L[3 * i:3 * i + 3] @ twist, dp, atol=1e-12)


def test_the_classic_ibvs_converges():
    # Corke's classic: a camera servos 4 points to a goal view; the pose is integrated here
    # in numpy (the exponential of the twist held over dt), independently of the library.
    target = np.array([[-0.1, 0.1, 0.1, -0.1], [-0.1, -0.1, 0.1, 0.1], [0.0, 0.0, 0.0, 0.0]])

    def features(rot, pos):  # camera pose in the world: P_c = Rᵀ (P_w − pos)
        pc = rot.T @ (target - pos[:, None])
        return (pc[:2] / pc[2]).flatten(order="F")

    goal = features(np.eye(3), np.array([0.0, 0.0, -1.0]))
    servo = px.MonoServo(desired=goal, depth=1.0, gain=0.8)
    rot = expm(np.array([0.05, -0.1, 0.3]))
    pos = np.array([0.1, -0.05, -1.4])
    dt = 0.02
    for k in range(500):
        s = features(rot, pos)
        assert servo.observe(k * dt, s) == px.Status.ok
        st, v = servo.update(k * dt)
        assert st == px.Status.ok
        pos = pos + rot @ v[:3] * dt
        rot = rot @ expm(v[3:] * dt)
    err = np.abs(features(rot, pos) - goal).max()
    assert err < 1e-4, err
    np.testing.assert_allclose(pos, [0.0, 0.0, -1.0], atol=1e-3)


def test_the_tracking_servo_follows_a_moving_target_the_plain_servo_lags():
    # One deterministic case (no noise): a target sliding at 2 cm/s across the view of a
    # stereo rig whose sensor pose is integrated in numpy. The plain servo's steady lag is the
    # target's speed over λ; the tracking servo's feed-forward of the KF velocity removes it.
    r = rig()
    square = np.array([[-0.02, 0.02, 0.02, -0.02], [-0.02, -0.02, 0.02, 0.02], [0.0] * 4])
    goal_depth = 0.15

    def measure(target_offset, rot, pos):  # the sensor's pose (rot, pos) in the world
        pts = rot.T @ (square + target_offset[:, None] - pos[:, None])
        pts[2] += goal_depth
        return np.concatenate([r.project(pts[:, i])[0] for i in range(4)])

    desired = measure(np.zeros(3), np.eye(3), np.zeros(3))
    lags = {}
    for name, servo in (
            ("plain", px.StereoServo(desired, rig=r, gain=1.0)),
            ("tracking", px.StereoTrackingServo4(desired=desired, rig=r, gain=1.0)),
            ("feed_forward", px.StereoTrackingServo(desired, rig=r, gain=1.0,
                                                    law="feed_forward")),
            ("integral", px.StereoTrackingServo(desired, rig=r, gain=1.0, law="integral",
                                                integral_gain=0.5)),
            ("proportional", px.StereoTrackingServo(desired, rig=r, gain=1.0,
                                                    law="proportional")),
            ("plain_integral", px.StereoServo(desired, rig=r, gain=1.0, law="integral",
                                              integral_gain=0.5))):
        rot, pos = np.eye(3), np.zeros(3)
        dt, speed = 0.01, np.array([0.02, 0.0, 0.0])
        worst = 0.0
        for k in range(800):
            t = k * dt
            servo.observe(t, measure(speed * t, rot, pos))
            st, v = servo.update(t)
            assert st == px.Status.ok, (name, k, st)
            pos = pos + rot @ v[:3] * dt
            rot = rot @ expm(v[3:] * dt)
            if t > 6.0:  # the feature error, in normalized units, of the last 2 s
                worst = max(worst, np.abs(servo.state["error"]).max())
        lags[name] = worst
    assert lags["plain"] > 0.05, lags  # a lag of ≈ speed / λ = 2 cm at 15 cm: ≈ 0.13
    assert lags["tracking"] < 0.1 * lags["plain"], lags
    # Eq 2.9's estimate of ∂e/∂t and the integral (eqs 2.7 + 2.8) remove the lag too; the
    # proportional law with the filters lags as the plain servo does.
    assert lags["feed_forward"] < 0.1 * lags["plain"], lags
    assert lags["integral"] < 0.1 * lags["plain"], lags
    assert abs(lags["proportional"] - lags["plain"]) < 0.1 * lags["plain"], lags
    assert lags["plain_integral"] < 0.1 * lags["plain"], lags  # the law without a filter


# ---------------------------------------------------------------- errors and statuses


def test_status_is_the_cpp_enum():
    names = ["ok", "invalid_depth", "degenerate", "non_finite_input", "saturated",
             "stale_input", "outlier", "not_converged", "behind_camera", "outside_image",
             "invalid_argument"]
    assert [px.Status(i).name for i in range(len(names))] == names


def test_bad_input_raises_with_the_cpp_message():
    with pytest.raises(ValueError, match="fx and fy must be finite and > 0"):
        px.PinholeCamera(fx=0.0, fy=1.0, cx=0.0, cy=0.0)
    with pytest.raises(ValueError, match="set distortion or fisheye, not both"):
        px.PinholeCamera(fx=1.0, fy=1.0, cx=0.0, cy=0.0, distortion=px.BrownConrady(),
                         fisheye=px.Equidistant())
    with pytest.raises(ValueError, match="baseline"):
        px.StereoRig.parallel(0.0)
    with pytest.raises(ValueError, match="gain at zero error must be finite and > 0"):
        px.MonoServo(desired=np.zeros(8), gain=-0.5)
    with pytest.raises(ValueError, match="min_points must be in"):
        px.MonoServo(desired=np.zeros(8), min_points=9)
    with pytest.raises(ValueError, match="desired must be a 1-D array of 8 numbers"):
        px.MonoServo4(desired=np.zeros(7))
    with pytest.raises(ValueError, match="3 to 8 points"):
        px.MonoServo(desired=np.zeros(18))
    with pytest.raises(TypeError, match="unknown servo argument 'dept'"):
        px.MonoServo(desired=np.zeros(8), dept=1.0)
    with pytest.raises(TypeError, match="needs rig="):
        px.StereoServo4(desired=np.zeros(16))
    with pytest.raises(TypeError, match="the integral law's"):
        px.MonoTrackingServo4(desired=np.zeros(8), integral_gain=0.1)
    with pytest.raises(ValueError, match="integral_gain must be finite and >= 0"):
        px.MonoTrackingServo4(desired=np.zeros(8), law="integral", integral_gain=-1.0)
    with pytest.raises(TypeError, match="the feed_forward law's"):
        px.MonoTrackingServo(np.zeros(12), law="integral", smoothing=0.1)
    with pytest.raises(ValueError, match="smoothing must be finite and >= 0"):
        px.StereoTrackingServo(np.zeros(12), rig=rig(), law="feed_forward", smoothing=-1.0)
    with pytest.raises(ValueError, match="unknown law 'pid'"):
        px.MonoTrackingServo(np.zeros(6), law="pid")
    with pytest.raises(ValueError, match="needs a predictor"):
        px.MonoServo(np.zeros(8), law="predictor_feed_forward")
    with pytest.raises(TypeError, match="the integral law's"):
        px.StereoServo(np.zeros(12), rig=rig(), integral_gain=0.1)
    with pytest.raises(ValueError, match="measurement_sigma"):
        px.MonoTrackingServo4(desired=np.zeros(8), measurement_sigma=-1.0)
    servo = px.MonoServo(desired=np.zeros(8))
    with pytest.raises(ValueError, match="one flag per image point"):
        servo.observe(0.0, np.zeros(8), valid=[True] * 3)


def test_non_finite_input_gives_a_status_and_a_zero_twist():
    servo = px.MonoServo(desired=np.array([-0.1, -0.1, 0.1, -0.1, 0.1, 0.1, -0.1, 0.1]))
    st, v = servo.update(0.0)
    assert st == px.Status.stale_input and not v.any()
    m = np.array([-0.1, -0.1, 0.1, -0.1, 0.1, 0.1, -0.1, np.nan])
    servo.observe(0.0, m)
    st, v = servo.update(0.0)
    assert st != px.Status.ok and not v.any() and np.isfinite(v).all()
    l, st = px.point_interaction(0.1, 0.1, -1.0)
    assert st == px.Status.invalid_depth and not l.any()


def test_a_rig_from_its_poses_is_the_same_rig():
    r = rig()
    again = px.StereoRig(r.left_T_sensor, r.right_T_sensor)
    p = np.array([0.013, -0.021, 0.29])
    assert r.project(p)[0].tobytes() == again.project(p)[0].tobytes()
    bad = r.left_T_sensor.copy()
    bad[3, 0] = 1.0
    with pytest.raises(ValueError, match="last row 0 0 0 1"):
        px.StereoRig(bad, r.right_T_sensor)
    with pytest.raises(ValueError):  # coincident centres: the C++ validation's message
        px.StereoRig(np.eye(4), np.eye(4))


def test_arrays_of_other_dtypes_and_strides_are_read():
    r = rig()
    p = np.array([[0.013, 9.0], [-0.021, 9.0], [0.29, 9.0]])[:, 0]  # a strided view
    s1, _ = r.project(p)
    s2, _ = r.project(np.array([0.013, -0.021, 0.29]))
    assert s1.tobytes() == s2.tobytes()
    l_int, _ = px.point_interaction(0, 0, 1)  # ints are converted
    np.testing.assert_array_equal(l_int[0], [-1, 0, 0, 0, -1, 0])


def test_the_stubs_name_every_public_name_of_the_module():
    stubs = pathlib.Path(px.__file__).with_name("__init__.pyi")
    tree = ast.parse(stubs.read_text())
    declared = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    declared |= {t.id for n in tree.body if isinstance(n, (ast.Assign, ast.AnnAssign))
                 for t in (n.targets if isinstance(n, ast.Assign) else [n.target])
                 if isinstance(t, ast.Name)}
    public = {n for n in px.__all__}
    assert public - declared == set()


# ---------------------------------------------------------------- the marker detector

# Four discs of the default colours drawn by PIL (another tool), at known centres, on a
# noisy grey background; PIL writes the file, the C++ reference and Python read it.
DISCS = [((200.0, 150.0), (255, 0, 0)), ((420.0, 140.0), (0, 255, 0)),
         ((430.0, 330.0), (0, 0, 255)), ((190.0, 340.0), (255, 255, 0))]


@pytest.fixture(scope="module")
def marker_image(tmp_path_factory):
    pil = pytest.importorskip("PIL.Image", reason="python3-pil draws the test image")
    from PIL import ImageDraw
    rng = np.random.default_rng(5)
    background = np.clip(110 + rng.normal(0, 4, (480, 640, 3)), 0, 255).astype(np.uint8)
    img = pil.fromarray(background, "RGB")
    draw = ImageDraw.Draw(img)
    for (u, v), colour in DISCS:
        draw.ellipse([u - 18, v - 18, u + 18, v + 18], fill=colour)
    path = tmp_path_factory.mktemp("markers") / "discs.ppm"
    img.save(path)
    return path, np.asarray(pil.open(path).convert("RGB"))


def cpp_detect(path):
    exe = os.environ.get("PARALLAX_PYTHON_REFERENCE")
    if not exe:
        pytest.skip("PARALLAX_PYTHON_REFERENCE is not set (ctest sets it)")
    out = subprocess.run([exe, str(path)], check=True, capture_output=True, text=True).stdout
    table = {}
    for line in out.splitlines():
        name, *values = line.split()
        table.setdefault(name, []).append(
            int(values[0]) if name.endswith("status") else [float.fromhex(v) for v in values])
    return table


def python_blobs(det):
    return [[b.u, b.v, b.u_weighted, b.v_weighted, float(b.area)] for b in det.blobs]


@pytest.mark.parametrize("method", ["hsv", "rgb"])
def test_the_detector_gives_the_cpp_blobs_to_the_bit(marker_image, method):
    path, image = marker_image
    cpp = cpp_detect(path)
    det = px.MarkerDetector(640, 480, method=method)
    assert det.detect(image) == px.Status(cpp[f"detect.{method}.status"][0]) == px.Status.ok
    got = np.array(python_blobs(det))
    want = np.array(cpp[f"detect.{method}.blob"])
    assert got.tobytes() == want.tobytes(), f"{got} != {want}"


def test_the_detector_finds_the_discs_pil_drew(marker_image):
    _, image = marker_image
    det = px.MarkerDetector(640, 480)
    assert det.detect(image) == px.Status.ok
    assert all(b.found for b in det.blobs)
    truth = np.array([c for c, _ in DISCS])
    np.testing.assert_allclose(det.centroids(), truth, atol=0.25)
    np.testing.assert_allclose(det.centroids(weighted=True), truth, atol=0.25)
    area = math.pi * 18.5 ** 2
    assert all(abs(b.area - area) < 0.1 * area for b in det.blobs)


def test_the_detector_reads_crops_bgr_and_grey_views(marker_image):
    _, image = marker_image
    det = px.MarkerDetector(640, 480)
    det.detect(image)
    full = det.centroids()
    crop = image[40:440, 60:600]  # rows keep the full image's stride: read in place
    assert not crop.flags.c_contiguous
    assert det.detect(crop) == px.Status.ok
    np.testing.assert_allclose(det.centroids() + [60, 40], full, rtol=0, atol=1e-9)
    bgr = image[:, :, ::-1]  # a reversed channel axis: copied once
    assert det.detect(bgr, format="bgr") == px.Status.ok
    assert det.centroids().tobytes() == full.tobytes()
    assert det.detect(np.ascontiguousarray(bgr), format="bgr") == px.Status.ok
    assert det.centroids().tobytes() == full.tobytes()
    grey = np.ascontiguousarray(image[:, :, 1])
    assert det.detect(grey) == px.Status.ok  # no colour: nothing found
    assert not any(b.found for b in det.blobs)
    assert np.isnan(det.centroids()).all()


def test_the_detector_refuses_bad_images_by_name():
    det = px.MarkerDetector(64, 48)
    with pytest.raises(TypeError, match="uint8"):
        det.detect(np.zeros((48, 64, 3)))
    with pytest.raises(ValueError, match="4 channels"):
        det.detect(np.zeros((48, 64, 4), np.uint8))
    with pytest.raises(ValueError, match="'rgb' or 'bgr'"):
        det.detect(np.zeros((48, 64, 3), np.uint8), format="hsv")
    # Larger than the detector's size: the C++ status, and no marker.
    assert det.detect(np.zeros((49, 64, 3), np.uint8)) == px.Status.invalid_argument
    assert not any(b.found for b in det.blobs)
    with pytest.raises(ValueError, match="image size must be in"):
        px.MarkerDetector(0, 48)
    with pytest.raises(ValueError, match="r, g and b"):
        px.MarkerColor("bad", 300, 0, 0)
    with pytest.raises(ValueError, match="grey colour has no hue"):
        px.MarkerColor("grey", 9, 9, 9)
    with pytest.raises(ValueError, match="method must be"):
        px.MarkerDetector(64, 48, method="lab")


def test_detect_releases_the_gil_and_refuses_a_second_caller():
    # While one thread detects on a large frame without the GIL, the main thread runs, and
    # its own call on the same detector is refused; with the GIL held there would be no
    # overlap and no refusal.
    import threading
    det = px.MarkerDetector(2000, 2000)
    frame = np.full((2000, 2000, 3), 120, np.uint8)
    frame[::7, 100:1900] = (255, 0, 0)  # 286 red stripes
    refused = []
    done = threading.Event()

    def worker():
        for _ in range(40):
            try:
                det.detect(frame)
            except RuntimeError:
                refused.append("worker")
        done.set()

    t = threading.Thread(target=worker)
    t.start()
    while not done.is_set():
        try:
            det.detect(frame[:8, :8])
        except RuntimeError as e:
            assert "another thread" in str(e)
            refused.append("main")
    t.join()
    assert refused, "no call overlapped another: the GIL was held during detect"


# ---------------------------------------------------------------- robots

Q = np.array([0.1, -0.3, 1.2, 0.4, -0.5, 0.6])
ROBOTS = pathlib.Path(__file__).resolve().parents[2] / "robots"
SHARED_URDF = pathlib.Path(__file__).resolve().parents[3] / "shared" / "real" / "urdf"


def test_robots_are_the_cpp_robots(cpp):
    for name, chain in (("denso", px.denso_vp6242()), ("puma", px.puma_260())):
        pose, st = chain.forward(Q)
        assert st == cpp[f"{name}.forward.status"][0] == px.Status.ok
        same_bits(pose, cpp[f"{name}.forward"][0])
        for frame in ("base", "flange"):
            j, st = getattr(chain, f"jacobian_{frame}")(Q)
            assert st == cpp[f"{name}.jacobian_{frame}.status"][0]
            same_bits(j, cpp[f"{name}.jacobian_{frame}"][0])
    outside = Q.copy()
    outside[2] = 0.1
    pose, st = px.denso_vp6242().forward(outside)
    assert st == cpp["denso.outside.status"][0] == px.Status.invalid_argument
    np.testing.assert_array_equal(pose, np.eye(4))
    outside[2] = np.nan
    j, st = px.denso_vp6242().jacobian_base(outside)
    assert st == cpp["denso.nan.status"][0] == px.Status.non_finite_input
    np.testing.assert_array_equal(j, np.zeros((6, 6)))


def rotation_log(r):
    """The rotation vector of a rotation matrix (angle < pi)."""
    angle = math.acos(max(-1.0, min(1.0, (np.trace(r) - 1) / 2)))
    if angle < 1e-12:
        return np.zeros(3)
    return angle / (2 * math.sin(angle)) * np.array(
        [r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])


def numeric_jacobian(forward, q, h=1e-6):
    """Central differences of the flange's position and orientation, in the base frame."""
    j = np.zeros((6, len(q)))
    for i in range(len(q)):
        dq = np.zeros(len(q))
        dq[i] = h
        a, _ = forward(q + dq)
        b, _ = forward(q - dq)
        j[:3, i] = (a[:3, 3] - b[:3, 3]) / (2 * h)
        j[3:, i] = rotation_log(a[:3, :3] @ b[:3, :3].T) / (2 * h)
    return j


def test_the_jacobians_are_the_derivatives_of_the_kinematics():
    chain7 = px.SerialChain(  # a 7-joint arm of the caller's, Panda-like DH
        [[0, 0.333, 0, -math.pi / 2], [0, 0, 0, math.pi / 2], [0, 0.316, 0.0825, math.pi / 2],
         [0, 0, -0.0825, -math.pi / 2], [0, 0.384, 0, math.pi / 2], [0, 0, 0.088, math.pi / 2],
         [0, 0.107, 0, 0]],
        lower=[-2.9] * 7, upper=[2.9] * 7, max_velocity=[2.0] * 7)
    assert isinstance(chain7, px.SerialChain7) and chain7.joints == 7
    q7 = np.array([0.2, -0.4, 0.3, -1.9, 0.1, 1.6, 0.5])
    for chain, q in ((px.denso_vp6242(), Q), (px.puma_260(), Q), (chain7, q7)):
        j, st = chain.jacobian_base(q)
        assert st == px.Status.ok
        np.testing.assert_allclose(j, numeric_jacobian(chain.forward, q), atol=1e-8)
        # The flange-frame Jacobian is the base one rotated into the flange: [R' 0; 0 R'].
        pose, _ = chain.forward(q)
        jf, _ = chain.jacobian_flange(q)
        rt = pose[:3, :3].T
        np.testing.assert_allclose(jf, np.vstack([rt @ j[:3], rt @ j[3:]]), atol=1e-12)


def test_robot_errors_name_what_was_wrong():
    with pytest.raises(ValueError, match="q must be a 1-D array of 6"):
        px.denso_vp6242().forward([0.0] * 5)
    with pytest.raises(ValueError, match="6 or 7 DH rows"):
        px.SerialChain([[0, 0, 0, 0]] * 3, [0] * 3, [1] * 3, [1] * 3)
    with pytest.raises(ValueError, match="joint 2: position limits"):
        px.SerialChain([[0, 0.1, 0, 0]] * 6, [-1, 1, -1, -1, -1, -1], [1, 0, 1, 1, 1, 1], [1] * 6)
    with pytest.raises(ValueError, match="joint 3: max velocity"):
        px.denso_vp6242().set_max_velocity(2, -1.0)
    chain = px.denso_vp6242()
    chain.set_max_velocity(0, 2.5)
    assert chain.max_velocity[0] == 2.5
    np.testing.assert_allclose(chain.dh[1], [-math.pi / 2, 0, 0.210, 0])
    assert chain.within_limits(Q) and not chain.within_limits(Q + [0, 0, 3, 0, 0, 0])


@pytest.mark.skipif(not px.has_urdf, reason="the module was built without the urdf component")
def test_the_denso_urdf_is_the_dh_preset():
    urdf = px.load_urdf(str(ROBOTS / "denso_vp6242.urdf"), "base_link", "link6")
    dh = px.denso_vp6242()
    assert urdf.joints == 6
    assert [j.name for j in urdf.joint_list] == [f"joint{i}" for i in range(1, 7)]
    np.testing.assert_allclose([j.lower for j in urdf.joint_list], dh.lower, atol=1e-15)
    rng = np.random.default_rng(3)
    for _ in range(50):
        q = rng.uniform(dh.lower, dh.upper)
        a, sa = urdf.forward(q)
        b, sb = dh.forward(q)
        assert sa == sb == px.Status.ok
        np.testing.assert_allclose(a, b, atol=1e-12)
        np.testing.assert_allclose(urdf.jacobian_base(q)[0], dh.jacobian_base(q)[0], atol=1e-12)
    with pytest.raises(px.UrdfError, match="no link named 'hand'"):
        px.load_urdf(str(ROBOTS / "denso_vp6242.urdf"), "base_link", "hand")
    with pytest.raises(px.UrdfError, match="no such file"):
        px.load_urdf(str(ROBOTS / "missing.urdf"), "base_link", "link6")
    with pytest.raises(ValueError, match="q must be a 1-D array of 6"):
        urdf.forward([0.0] * 7)
    _, st = urdf.forward([0.0] * 6)  # J3 = 0 is below its 20°
    assert st == px.Status.invalid_argument


@pytest.mark.skipif(not px.has_urdf, reason="the module was built without the urdf component")
def test_a_real_urdf_panda_has_the_jacobian_of_its_kinematics():
    path = SHARED_URDF / "panda.urdf"
    if not path.exists():
        pytest.skip(f"{path} not here (the shared real files are not checked out)")
    panda = px.load_urdf(str(path), "panda_link0", "panda_link8")
    assert panda.joints == 7
    q = np.array([0.2, -0.4, 0.3, -1.9, 0.1, 1.6, 0.5])
    j, st = panda.jacobian_base(q)
    assert st == px.Status.ok
    np.testing.assert_allclose(j, numeric_jacobian(panda.forward, q), atol=1e-8)
    pose, _ = panda.forward(np.zeros(7) + [0, 0, 0, -1.5, 0, 1.5, 0])
    assert pose[2, 3] > 0.3  # the flange above the base


# ---------------------------------------------------------------- twist to joints, limits

V = np.array([0.05, -0.02, 0.03, 0.1, -0.2, 0.15])


def test_twist_to_joints_and_the_limits_are_the_cpp_ones(cpp):
    denso = px.denso_vp6242()
    qdot, st = px.twist_to_joints(denso, Q, px.thesis_flange_T_sensor(), V)
    assert st == cpp["twist_to_joints.status"][0]
    same_bits(qdot, cpp["twist_to_joints"][0])
    jl = px.JointLimits(denso.lower, denso.upper, [0.3] * 6, [2.0] * 6)
    out, st = jl.limit(Q, qdot, [0.01] * 6, 0.008)
    assert st == cpp["joint_limits.status"][0]
    same_bits(out, cpp["joint_limits"][0])
    tl = px.TwistLimits(max_linear=0.04, max_linear_acceleration=0.5)
    w, st = tl.saturate(V)
    assert st == cpp["twist_limits.saturate.status"][0] == px.Status.saturated
    same_bits(w, cpp["twist_limits.saturate"][0])
    w, st = tl.limit(V, np.zeros(6), 0.01)
    assert st == cpp["twist_limits.limit.status"][0]
    same_bits(w, cpp["twist_limits.limit"][0])


def test_the_joint_velocities_move_the_sensor_by_the_twist():
    # J_flange qdot is the twist carried to the flange: the sensor moves by the twist asked.
    denso = px.denso_vp6242()
    f_t_s = px.thesis_flange_T_sensor()
    qdot, st = px.twist_to_joints(denso, Q, f_t_s, V, damping=0.0)
    assert st == px.Status.ok
    h = 1e-6
    a, _ = denso.forward(Q + h * qdot)
    b, _ = denso.forward(Q - h * qdot)
    sa, sb = a @ f_t_s, b @ f_t_s  # the sensor's pose in the base frame
    r = b[:3, :3] @ f_t_s[:3, :3]
    v_sensor = r.T @ (sa[:3, 3] - sb[:3, 3]) / (2 * h)
    w_sensor = r.T @ rotation_log(sa[:3, :3] @ sb[:3, :3].T) / (2 * h)
    np.testing.assert_allclose(np.concatenate([v_sensor, w_sensor]), V, atol=1e-7)


def test_the_limits_keep_direction_and_stop_at_the_position_limit():
    tl = px.TwistLimits(max_linear=0.04)
    w, st = tl.saturate(V)
    assert st == px.Status.saturated
    assert abs(np.linalg.norm(w[:3]) - 0.04) < 1e-15
    np.testing.assert_allclose(w / np.linalg.norm(w), V / np.linalg.norm(V), atol=1e-15)
    w, st = tl.saturate([np.nan, 0, 0, 0, 0, 0])
    assert st == px.Status.non_finite_input and not w.any()
    # A joint driven at its upper limit brakes and stops there, within its acceleration.
    jl = px.JointLimits([-1.0] * 6, [1.0] * 6, [0.5] * 6, [2.0] * 6)
    q, sent, dt = np.zeros(6), np.zeros(6), 0.01
    for _ in range(800):
        out, _ = jl.limit(q, np.full(6, 0.5), sent, dt)
        assert np.all(np.abs(out - sent) <= 2.0 * dt + 1e-12)
        q, sent = q + out * dt, out
    assert np.all(q <= 1.0 + 1e-12) and np.all(q > 0.99)
    with pytest.raises(ValueError, match="max_acceleration must be finite and > 0"):
        px.JointLimits([-1.0] * 6, [1.0] * 6, [0.5] * 6, [0.0] * 6)
    with pytest.raises(ValueError, match="max_linear and max_angular must be > 0"):
        px.TwistLimits(max_linear=0)
    with pytest.raises(ValueError, match="twist must be a 1-D array of 6"):
        tl.saturate([0.0] * 5)


# ---------------------------------------------------------------- the filters


def run_filter(f, table, name):
    """reference.cpp's run_filter: 30 frames of a curving track with an ego-motion."""
    ego = [0.5, -0.25]
    for k in range(30):
        t = 0.033 * k
        z = [100 + 30 * t + 2 * t * t, 200 - 20 * t + (k % 3)]
        if k == 0:
            assert f.reset(z) == table[f"{name}.reset.status"][0]
            continue
        assert f.predict(0.033, ego) == table[f"{name}.predict.status"][k - 1]
        assert f.update(z) == table[f"{name}.update.status"][k - 1]
        same_bits(f.position_ahead(0.05, ego), table[f"{name}.ahead"][k - 1])
    same_bits(f.state, table[f"{name}.state"][0])
    same_bits(f.covariance, table[f"{name}.covariance"][0])
    same_bits(f.velocity, table[f"{name}.velocity"][0])
    same_bits([f.nis], table[f"{name}.nis"][0])


def test_the_filters_are_the_cpp_filters(cpp):
    c = dict(measurement_sigma=1.5, initial_variance=400)
    run_filter(px.KalmanFilterCV(40, **c), cpp, "kf_cv")
    run_filter(px.KalmanFilterCA(300, **c), cpp, "kf_ca")
    run_filter(px.RecursiveLeastSquaresCV(0.9, **c), cpp, "rls")
    run_filter(px.ExtendedKalmanFilterCT(50, 2.0, **c), cpp, "ekf")
    run_filter(px.UnscentedKalmanFilterCT(50, 2.0, ukf_alpha=0.5, **c), cpp, "ukf")
    run_filter(px.ImmFilterCV(20.0, 400.0, quiet_sojourn=1.5, **c), cpp, "imm")


def test_the_filters_track_a_known_motion():
    # Constant velocity (40, -25) px/s with 1 px noise: every filter's velocity and forecast
    # come to the truth; the IMM settles in its quiet model.
    rng = np.random.default_rng(11)
    filters = [px.KalmanFilterCV(5, measurement_sigma=1), px.KalmanFilterCA(5, measurement_sigma=1),
               px.RecursiveLeastSquaresCV(0.95, measurement_sigma=1),
               px.ExtendedKalmanFilterCT(5, 0.1, measurement_sigma=1),
               px.UnscentedKalmanFilterCT(5, 0.1, measurement_sigma=1),
               px.ImmFilterCV(5, 500, measurement_sigma=1)]
    v = np.array([40.0, -25.0])
    for f in filters:
        for k in range(150):
            z = np.array([300.0, 200.0]) + v * 0.02 * k + rng.normal(0, 1, 2)
            if k == 0:
                f.reset(z)
            else:
                assert f.predict(0.02) == px.Status.ok
                f.update(z)
        truth_ahead = np.array([300.0, 200.0]) + v * (0.02 * 149 + 0.1)
        np.testing.assert_allclose(f.velocity, v, atol=6, err_msg=type(f).__name__)
        np.testing.assert_allclose(f.position_ahead(0.1), truth_ahead, atol=3,
                                   err_msg=type(f).__name__)
    assert filters[-1].probability(0) > 0.5
    assert abs(filters[-1].probability(0) + filters[-1].probability(1) - 1) < 1e-12


def test_filter_errors_name_what_was_wrong():
    with pytest.raises(ValueError, match="measurement_sigma must be finite and > 0"):
        px.KalmanFilterCV(measurement_sigma=-1)
    with pytest.raises(ValueError, match="forgetting must be in"):
        px.RecursiveLeastSquaresCV(1.5)
    with pytest.raises(ValueError, match="acceleration"):
        px.KalmanFilterCV(-3)
    with pytest.raises(ValueError, match="first_sojourn must be finite and > 0"):
        px.ImmFilterCV(5, 50, quiet_sojourn=0)
    with pytest.raises(TypeError, match="unknown filter keyword 'sigma'"):
        px.KalmanFilterCV(sigma=2)
    f = px.KalmanFilterCV()
    f.reset([1.0, 2.0])
    assert f.predict(-0.1) == px.Status.invalid_argument
    assert f.update([np.nan, 0.0]) == px.Status.non_finite_input
    assert np.isfinite(f.state).all()
    with pytest.raises(ValueError, match="z must be a 1-D array of 2"):
        f.update([1.0, 2.0, 3.0])


# ---------------------------------------------------------------- the feature bank


def test_a_feature_bank_is_the_cpp_bank(cpp):
    proto = px.KalmanFilterCV(acceleration=0.1, measurement_sigma=0.5, initial_variance=4.0)
    bank = px.FeatureBank(proto, 3, max_missing_frames=3)
    ego = np.array([[0.3] * 3, [-0.2] * 3])
    points = []
    for k in range(25):
        t = 0.04 * k
        z = np.array([[10 * i + 5 * t + (k % 2) * 0.1 for i in range(3)],
                      [-3 * i + 2 * t * t for i in range(3)]])
        valid = [True, not 5 <= k < 10, True]
        st = bank.reset(t, z, valid) if k == 0 else bank.observe(t, z, valid, ego)
        assert st == cpp["bank.reset.status" if k == 0 else "bank.observe.status"][max(k - 1, 0)]
        same_bits(bank.positions_at(t + 0.05, ego), cpp["bank.ahead"][k])
        same_bits([bank.frames_missing(i) for i in range(3)], cpp["bank.missing"][k])
        points += [bank.point_status(i) for i in range(3)]
    assert points == cpp["bank.point.status"]
    same_bits(bank.velocities, cpp["bank.velocities"][0])
    assert bank.lost(1) is False and bank.tracked_count == 3  # back since frame 10


@pytest.mark.parametrize("make", [
    lambda: px.KalmanFilterCV(acceleration=0.1),
    lambda: px.KalmanFilterCA(jerk=1.0),
    lambda: px.RecursiveLeastSquaresCV(forgetting=0.95),
    lambda: px.ExtendedKalmanFilterCT(),
    lambda: px.UnscentedKalmanFilterCT(),
    lambda: px.ImmFilterCV(0.05, 2.0)])
def test_each_point_of_a_bank_is_its_filter_run_alone(make):
    # The bank predicts every point by the frame interval with its ego-motion and updates it;
    # the same calls on lone filters give the same bits.
    bank, alone = px.FeatureBank(make(), 2), [make(), make()]
    ego = np.array([[0.2, -0.1], [0.05, 0.3]])
    for k in range(30):
        t = 0.033 * k
        z = np.array([[1 + 2 * t, -1 + t * t], [0.5 - t, 3 * t]])
        if k == 0:
            assert bank.reset(t, z) == px.Status.ok
            for i in range(2):
                alone[i].reset(z[:, i])
            continue
        assert bank.observe(t, z, ego=ego) == px.Status.ok
        for i in range(2):
            alone[i].predict(0.033 * k - 0.033 * (k - 1), ego[:, i])
            assert alone[i].update(z[:, i]) == bank.point_status(i)
    for i in range(2):
        same_bits(bank.velocities[:, i], alone[i].velocity)
        same_bits(bank.filter(i).state, alone[i].state)
        same_bits(bank.positions_at(1.0, ego)[:, i], alone[i].position_ahead(1.0 - bank.time,
                                                                             ego[:, i]))


def test_bank_errors_name_what_was_wrong():
    with pytest.raises(ValueError, match="1 to 8 points"):
        px.FeatureBank(px.KalmanFilterCV(), 9)
    with pytest.raises(TypeError, match="image-point filter.*not str"):
        px.FeatureBank("kf", 2)
    with pytest.raises(ValueError, match="max_missing_frames must be >= 0"):
        px.FeatureBank(px.KalmanFilterCV(), 2, max_missing_frames=-1)
    bank = px.FeatureBank(px.KalmanFilterCV(), 2)
    with pytest.raises(ValueError, match=r"z0 must be \(2, 2\), not \(2, 3\)"):
        bank.reset(0.0, np.zeros((2, 3)))
    with pytest.raises(ValueError, match="one flag per point"):
        bank.reset(0.0, np.zeros((2, 2)), [True])
    with pytest.raises(IndexError, match="point 2 of a bank of 2"):
        bank.lost(2)
    assert bank.reset(float("nan"), np.zeros((2, 2))) == px.Status.invalid_argument


# ---------------------------------------------------------------- calibration files

SHARED_CALIB = pathlib.Path(__file__).resolve().parents[3] / "shared" / "real" / "calib"
needs_calib = pytest.mark.skipif(not px.has_calib,
                                 reason="the module was built without the calib component")


def camera_numbers(c):
    d = c.distortion
    return [c.fx, c.fy, c.cx, c.cy, c.width, c.height, d.k1, d.k2, d.p1, d.p2, d.k3, d.k4, d.k5,
            d.k6]


@needs_calib
def test_a_saved_camera_and_pair_load_back_to_the_bit(tmp_path):
    cam = px.PinholeCamera(fx=812.5, fy=807.25, cx=321.5, cy=238.75, width=640, height=480,
                           distortion=px.BrownConrady(k1=-0.21, k2=0.083, p1=0.0011, p2=-0.0007,
                                                      k3=-0.012, k4=0.001, k5=0.0002, k6=-3e-5))
    for fmt in ("ros", "opencv"):
        path = tmp_path / f"camera_{fmt}.yaml"
        px.save_camera(str(path), cam, format=fmt, name="left")
        assert camera_numbers(px.load_camera(str(path))) == camera_numbers(cam)
    pair = px.StereoCalibration(cam, cam, px.StereoRig.verged(0.11, 0.5235987755982988))
    px.save_stereo(str(tmp_path / "stereo.yaml"), pair)
    back = px.load_stereo(str(tmp_path / "stereo.yaml"))
    assert camera_numbers(back.right) == camera_numbers(cam)
    np.testing.assert_allclose(back.rig.right_T_sensor @ np.linalg.inv(back.rig.left_T_sensor),
                               pair.rig.right_T_sensor @ np.linalg.inv(pair.rig.left_T_sensor),
                               atol=1e-12)


@needs_calib
def test_calibration_errors_name_the_file_and_the_key(tmp_path):
    missing = tmp_path / "none.yaml"
    with pytest.raises(px.CalibFileError, match="none.yaml"):
        px.load_camera(str(missing))
    bad = tmp_path / "bad.yaml"
    bad.write_text("image_width: 640\nimage_height: 480\n")
    with pytest.raises(px.CalibFileError, match="camera_matrix"):
        px.load_camera(str(bad))
    with pytest.raises(ValueError, match="'ros' or 'opencv'"):
        px.save_camera(str(tmp_path / "x.yaml"), px.PinholeCamera(800, 800, 320, 240),
                       format="json")


@needs_calib
def test_the_ros_stereo_pair_others_wrote_reads_as_yaml_says():
    left, right = SHARED_CALIB / "ps4eye_left.yaml", SHARED_CALIB / "ps4eye_right.yaml"
    if not left.exists():
        pytest.skip(f"{left} not here (the shared real files are not checked out)")
    yaml = pytest.importorskip("yaml", reason="PyYAML reads the files independently")
    s = px.load_stereo_ros(str(left), str(right))
    raw_l = yaml.safe_load(left.read_text())
    raw_r = yaml.safe_load(right.read_text())
    k = raw_l["camera_matrix"]["data"]
    assert [s.left.fx, s.left.cx, s.left.fy, s.left.cy] == [k[0], k[2], k[4], k[5]]
    assert (s.left.width, s.left.height) == (raw_l["image_width"], raw_l["image_height"])
    d = raw_r["distortion_coefficients"]["data"]
    r = s.right.distortion
    assert [r.k1, r.k2, r.p1, r.p2, r.k3] == d
    p = raw_r["projection_matrix"]["data"]  # Tx = -f' B (ROS CameraInfo)
    right_from_left = s.rig.right_T_sensor @ np.linalg.inv(s.rig.left_T_sensor)
    assert abs(np.linalg.norm(right_from_left[:3, 3]) - (-p[3] / p[0])) < 1e-9


@needs_calib
def test_the_opencv_stereo_pair_others_wrote_reads_as_opencv_reads_it():
    intr = SHARED_CALIB / "thedarkphoenix_hexapod_intrinsics.yml"
    extr = SHARED_CALIB / "thedarkphoenix_hexapod_extrinsics.yml"
    if not intr.exists():
        pytest.skip(f"{intr} not here (the shared real files are not checked out)")
    cv2 = pytest.importorskip("cv2", reason="python3-opencv reads the files independently")
    square = 0.025  # T is in chessboard squares; say one is 25 mm
    s = px.load_stereo_opencv(str(intr), str(extr), metres_per_unit=square)
    fs = cv2.FileStorage(str(intr), cv2.FILE_STORAGE_READ)
    m1, d2 = fs.getNode("M1").mat(), fs.getNode("D2").mat().flatten()
    fs = cv2.FileStorage(str(extr), cv2.FILE_STORAGE_READ)
    rot, t = fs.getNode("R").mat(), fs.getNode("T").mat().flatten()
    assert [s.left.fx, s.left.fy, s.left.cx, s.left.cy] == [m1[0, 0], m1[1, 1], m1[0, 2],
                                                            m1[1, 2]]
    r = s.right.distortion
    assert [r.k1, r.k2, r.p1, r.p2, r.k3, r.k4, r.k5, r.k6] == list(d2[:8])
    right_from_left = s.rig.right_T_sensor @ np.linalg.inv(s.rig.left_T_sensor)
    np.testing.assert_allclose(right_from_left[:3, 3], t * square, atol=1e-9)
    np.testing.assert_allclose(right_from_left[:3, :3], rot, atol=1e-6)


# ---------------------------------------------------------------- AprilTags

needs_apriltag = pytest.mark.skipif(not px.has_apriltag,
                                    reason="the module was built without the apriltag component")


def tag_image(name):
    """A tag image of the apriltag_images fixture (tests/vision/apriltag_images.py) and
    python3-apriltag's detections of it: {(id, corner 0-3 or 4 = centre): (u, v)}."""
    folder = pathlib.Path(os.environ.get("PARALLAX_APRILTAG_DIR", "/nonexistent"))
    if not (folder / f"{name}.pgm").exists():
        pytest.skip(f"no tag images in {folder} (python3-apriltag or python3-opencv missing?)")
    pil = pytest.importorskip("PIL.Image", reason="python3-pil reads the PGM")
    image = np.asarray(pil.open(folder / f"{name}.pgm"))
    python = {}
    for line in (folder / f"{name}_python.csv").read_text().splitlines()[1:]:
        tag, corner, u, v = line.split(",")
        python[(int(tag), 4 if corner == "c" else int(corner))] = (float(u), float(v))
    return image, python


@needs_apriltag
@pytest.mark.parametrize("name", ["one_tag", "four_tags"])
def test_tags_are_where_python3_apriltag_finds_them(name):
    image, python = tag_image(name)
    det = px.TagDetector(decimate=1.0, sigma=0.0, refine_edges=True, max_hamming=1)
    assert det.detect(image) == px.Status.ok
    ours = {}
    for t in det.detections:
        for k in range(4):
            ours[(t.id, k)] = t.corners[k]
        ours[(t.id, 4)] = t.center
    assert set(ours) == set(python)
    # python3-apriltag's pixel centres are at +0.5 (docs/vision.md); its file has 9 decimals.
    worst = max(np.hypot(*(ours[k] - np.array(python[k]) + 0.5)) for k in python)
    assert worst < 1e-6
    # The same grey as RGB (equal channels: BT.601 luma gives it back), read in place.
    rgb = np.repeat(image[:, :, None], 3, axis=2)
    assert det.detect(rgb) == px.Status.ok
    assert sorted(t.id for t in det.detections) == sorted({k[0] for k in python})


@needs_apriltag
def test_the_tag_detector_refuses_bad_parameters_by_name():
    with pytest.raises(ValueError, match="unknown tag family 'tag99'"):
        px.TagDetector(family="tag99")
    with pytest.raises(ValueError, match="decimate must be"):
        px.TagDetector(decimate=0.5)
    with pytest.raises(ValueError, match="max_hamming must be in"):
        px.TagDetector(max_hamming=3)
    with pytest.raises(TypeError, match="uint8"):
        px.TagDetector().detect(np.zeros((48, 64), np.float32))
    det = px.TagDetector()
    assert det.detect(np.full((48, 64), 128, np.uint8)) == px.Status.ok
    assert det.detections == [] and det.dropped == 0


# ---------------------------------------------------------------- the catch Monte Carlo

needs_catch = pytest.mark.skipif(not px.has_catch, reason="built without the catch runs")


@pytest.fixture(scope="module")
def cpp_catch():
    exe = os.environ.get("PARALLAX_PYTHON_REFERENCE")
    if not exe:
        pytest.skip("PARALLAX_PYTHON_REFERENCE is not set (ctest sets it)")
    done = subprocess.run([exe, "catch"], capture_output=True, text=True)
    if done.returncode == 77:
        pytest.skip("the C++ reference was built without the catch runs")
    done.check_returncode()
    table = {}
    for line in done.stdout.splitlines():
        name, *values = line.split()
        table.setdefault(name, []).append(np.array([float.fromhex(v) for v in values])
                                          if not name.endswith("status") else int(values[0]))
    return table


@needs_catch
def test_a_catch_run_is_the_cpp_run(cpp_catch):
    row, trace = px.catch_run(2, "verged", "kf", "pi", duration=3)
    names = ("speed_mps", "grasp_error_m", "grasp_error_deg", "track_p95_px", "feature_p95_px",
             "final_error_m")
    same_bits([row[n] for n in names], cpp_catch["catch.row"][0])
    assert px.Status.__members__[row["final_status"]] == px.Status(cpp_catch["catch.final_status"][0])
    assert (row["scenario"], row["seed"], row["sensor"], row["predictor"], row["law"]) == (
        2, 3, "verged", "kf", "pi")
    assert len(trace["t"]) == len(cpp_catch["catch.t"]) > 100
    same_bits(trace["t"], np.concatenate(cpp_catch["catch.t"]))
    for key in ("q", "twist", "predicted_px"):
        same_bits(trace[key].T, np.concatenate(cpp_catch[f"catch.{key}"]))
    assert trace["features_px"].shape == (len(trace["t"]), 16)  # 4 points, left and right
    assert trace["sensor_position"].shape == (len(trace["t"]), 3)
    assert set(np.unique(trace["status"])) <= {int(s) for s in px.Status.__members__.values()}
    # The trace's grasp error is the run's: its last sample is the run's last cycle.
    assert trace["grasp_error_mm"][-1] == pytest.approx(1000 * row["final_error_m"], rel=1e-12)
    assert trace["grasp_error_deg"].shape == (len(trace["t"]),)
    assert trace["limited"].dtype == np.bool_ and trace["limited"].shape == (len(trace["t"]),)
    if row["time_at_limit_s"] == 0:
        assert not trace["limited"].any()


@needs_catch
def test_a_catch_plan_has_the_rows_of_its_runs():
    cols = px.catch_plan(2, "verged", ["default", "kf"], "pi", duration=2, jobs=2)
    assert list(cols["predictor"]) == ["default", "kf", "default", "kf"]
    assert list(cols["law"]) == ["predictor_ff", "pi", "predictor_ff", "pi"]
    assert cols["scenario"].dtype == np.int64 and cols["grasp_error_m"].dtype == np.float64
    for i, (scenario, predictor) in enumerate(zip(cols["scenario"], cols["predictor"])):
        row, trace = px.catch_run(int(scenario), "verged", str(predictor),
                                  None if predictor == "default" else "pi", duration=2,
                                  trace=False)
        assert trace is None
        assert list(row) == list(cols)  # runs.csv's columns, in its order
        for name, column in cols.items():
            assert same_value(row[name], column[i]), name
    one_job = px.catch_plan(2, "verged", ["default", "kf"], "pi", duration=2, jobs=1)
    for name in cols:
        assert all(same_value(a, b) for a, b in zip(cols[name], one_job[name])), name


def same_value(a, b):
    """Equal, NaN included (a run without a catch has NaN and inf columns)."""
    if isinstance(a, float):
        return np.float64(a).tobytes() == np.float64(b).tobytes()
    return a == b


@needs_catch
def test_catch_errors_name_what_was_wrong(tmp_path):
    with pytest.raises(ValueError, match="unknown sensor bogus"):
        px.catch_run(0, "bogus")
    with pytest.raises(ValueError, match="unknown predictor xx"):
        px.catch_plan(1, "mono", "xx")
    with pytest.raises(ValueError, match="unknown law q"):
        px.catch_run(0, "mono", "kf", "q")
    for default in ("default", "default_cv"):
        with pytest.raises(ValueError, match="their own law"):
            px.catch_run(0, "mono", default, "pi")
    with pytest.raises(ValueError, match="setting"):
        px.catch_run(0, setting="ours")
    with pytest.raises(ValueError, match="duration"):
        px.catch_run(0, duration=-1)
    with pytest.raises(TypeError, match="sensors"):
        px.catch_plan(1, 3)
    bad = tmp_path / "path.csv"
    bad.write_text("t,x,y,z,qx,qy,qz,qw\n0,0,0,0.4,0,0,0,1\nzero,0,0,0.4,0,0,0,1\n")
    with pytest.raises(ValueError, match=re.escape(f"{bad}:3")):
        px.catch_run(0, trajectory=bad)


@needs_catch
def test_a_catch_run_releases_the_gil():
    # The main thread keeps taking time stamps while a worker runs; with the GIL held during
    # the run there would be none inside it but at its edges.
    import threading
    import time
    span = {}
    stamps = []

    def worker():
        span["from"] = time.monotonic()
        px.catch_plan(6, "verged", jobs=1)
        span["to"] = time.monotonic()

    t = threading.Thread(target=worker)
    t.start()
    while t.is_alive():
        stamps.append(time.monotonic())
    t.join()
    inside = [s for s in stamps if span["from"] < s < span["to"]]
    length = span["to"] - span["from"]
    assert length > 0.1
    assert inside and max(inside) - min(inside) > 0.5 * length, (
        f"the main thread ran {max(inside, default=0) - min(inside, default=0):.3f} s of "
        f"the run's {length:.3f} s")


# ---------------------------------------------------------------- docstrings


def test_the_docstrings_are_the_headers_comments():
    # Phrases copied by hand from the headers' /// comments.
    assert px.FeatureBank.observe.__doc__.count("Incorporates the frame captured at `t` [s]")
    assert "Pinhole intrinsics: `u = fx · x_d + cx`" in px.PinholeCamera.__doc__
    assert "focal lengths [px]" in px.PinholeCamera.fx.__doc__
    assert "Computes the command at time `t_now` [s] into `twist`" in px.MonoServo4.update.__doc__
    assert "Python: returns (Status, twist" in px.MonoServo4.update.__doc__
    assert "The DENSO VP-6242" in px.denso_vp6242.__doc__


def test_the_docstring_generator_reads_scopes_overloads_and_members(tmp_path):
    header = tmp_path / "h.hpp"
    header.write_text("""/// @file
/// Not a declaration's comment.
#pragma once
namespace a::b {
/// A thing.
template <class S, int N>
struct Thing {
  int width = 0, height = 0;  ///< the size [px]
  /// Moves it; the string "}" does not close a scope.
  void move(int dx) { const char* s = "{"; (void)s; }
  /// The first overload.
  int count() const;
  /// The second overload.
  int count(int k) const;

  int undocumented;
};
/// Free.
inline double twice(double x) {
  /// Inside a function: not collected.
  return 2 * x;
}
}  // namespace a::b
""", encoding="utf-8")
    out = tmp_path / "docstrings.hpp"
    script = pathlib.Path(__file__).resolve().parents[2] / "python" / "docstrings.py"
    subprocess.run([sys.executable, str(script), str(out), str(header)], check=True)
    text = out.read_text(encoding="utf-8")
    entries = dict(re.findall(r"char (\w+)\[\] = R\"doc\((.*?)\)doc\";", text, re.S))
    assert entries == {
        "a__b__Thing": "A thing.",
        "a__b__Thing__width": "the size [px]",
        "a__b__Thing__height": "the size [px]",
        "a__b__Thing__move": 'Moves it; the string "}" does not close a scope.',
        "a__b__Thing__count": "The first overload.\n\nThe second overload.",
        "a__b__twice": "Free.",
    }
