"""Parallax: stereo image-based visual servoing, from Python.

The C++ library (header-only, on Eigen) bound with pybind11; numpy arrays in and out. The
numbers are the C++ numbers: every call runs the same C++ code on the same doubles.
See docs/python.md.
"""

from ._parallax import *  # noqa: F401,F403
from ._parallax import __version__  # noqa: F401
from . import _parallax

__all__ = [name for name in dir(_parallax) if not name.startswith("_")] + [
    "MonoServo",
    "StereoServo",
    "MonoTrackingServo",
    "StereoTrackingServo",
    "StereoPoint3DServo",
    "SerialChain",
    "JointLimits",
]


def _servo(prefix, desired, rows_per_point, kwargs):
    n = len(desired) // rows_per_point
    if len(desired) % rows_per_point or not 3 <= n <= 8:
        raise ValueError(
            f"parallax: desired must hold {rows_per_point} numbers per point for 3 to 8 "
            f"points, got {len(desired)}"
        )
    return getattr(_parallax, f"{prefix}{n}")(desired=desired, **kwargs)


def MonoServo(desired, **kwargs):
    """A mono image-point servo for 3-8 points, chosen by the length of `desired` (2 per point).

    Keywords (all optional): depth [m], gain (λ [1/s], or (at_zero, at_infinity, slope)),
    stale_timeout [s], min_points, max_feature, damping, activation, and law: "proportional"
    (default, eq 2.4), "integral" (eqs 2.7 + 2.8; integral_gain, max_integral) or
    "feed_forward" (eqs 2.7 + 2.9; smoothing).
    """
    return _servo("MonoServo", desired, 2, kwargs)


def StereoServo(desired, rig, **kwargs):
    """A stereo image-point servo for 3-8 points, chosen by the length of `desired` (4 per point).

    Keywords: rig (StereoRig), and optionally min_depth [m], max_residual and those of MonoServo
    but depth.
    """
    return _servo("StereoServo", desired, 4, dict(kwargs, rig=rig))


def MonoTrackingServo(desired, **kwargs):
    """A mono tracking servo for 3-8 points, chosen by the length of `desired` (2 per point): a
    constant-velocity Kalman filter per image point and the law chosen by `law`
    ("predictor_feed_forward", the default; "integral"; "feed_forward", eq 2.9; "proportional").

    Keywords: those of MonoServo, the filters' (acceleration, measurement_sigma,
    initial_variance, max_missing_frames, ego_motion, integrate_ego_motion) and the law's
    (integral_gain, max_integral for "integral"; smoothing for "feed_forward").
    """
    return _servo("MonoTrackingServo", desired, 2, kwargs)


def StereoTrackingServo(desired, rig, **kwargs):
    """A stereo tracking servo for 3-8 points, chosen by the length of `desired` (4 per point).

    Keywords: rig (StereoRig), min_depth, max_residual, and those of MonoTrackingServo but depth.
    """
    return _servo("StereoTrackingServo", desired, 4, dict(kwargs, rig=rig))


def StereoPoint3DServo(desired, rig, **kwargs):
    """A servo on 3-8 points triangulated by a stereo rig, s = (X, Y, Z) [m] per point in the
    sensor frame, chosen by the length of `desired` (3 per point). `observe` takes the stereo
    image points (4 normalized numbers per point), as StereoServo's does.

    Keywords: those of StereoServo.
    """
    return _servo("StereoPoint3DServo", desired, 3, dict(kwargs, rig=rig))


def _by_joints(prefix, n, what):
    """The bound class `prefix`6 or `prefix`7 for n joints; ValueError naming `what` else."""
    if n not in (6, 7):
        raise ValueError(f"parallax: {prefix} takes 6 or 7 {what}, got {n}")
    return getattr(_parallax, f"{prefix}{n}")


def SerialChain(dh, lower, upper, max_velocity):
    """A revolute serial chain in standard DH form, 6 or 7 joints by the rows of `dh`.

    dh: N x 4 rows (offset, d, a, alpha) [rad, m, m, rad]; lower, upper [rad] and
    max_velocity [rad/s]: N numbers each. ValueError naming the joint for a bad value.
    """
    return _by_joints("SerialChain", len(dh), "DH rows")(dh, lower, upper, max_velocity)


def JointLimits(lower, upper, max_velocity, max_acceleration):
    """Joint speed, acceleration and position limits of 6 or 7 joints, by the length of `lower`.

    [rad, rad/s, rad/s^2]; ValueError with the C++ message for a bad value.
    """
    return _by_joints("JointLimits", len(lower), "joints")(lower, upper, max_velocity,
                                                          max_acceleration)
