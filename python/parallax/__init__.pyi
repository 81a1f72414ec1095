# Type stubs of the parallax Python module (docs/python.md). Arrays are numpy float64 arrays;
# shapes are in the comments.
import enum
from typing import Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]

class Status(enum.Enum):
    ok = 0
    invalid_depth = 1
    degenerate = 2
    non_finite_input = 3
    saturated = 4
    stale_input = 5
    outlier = 6
    not_converged = 7
    behind_camera = 8
    outside_image = 9
    invalid_argument = 10

class BrownConrady:
    k1: float; k2: float; p1: float; p2: float; k3: float; k4: float; k5: float; k6: float
    s1: float; s2: float; s3: float; s4: float; tau_x: float; tau_y: float
    def __init__(self, k1: float = ..., k2: float = ..., p1: float = ..., p2: float = ...,
                 k3: float = ..., k4: float = ..., k5: float = ..., k6: float = ...,
                 s1: float = ..., s2: float = ..., s3: float = ..., s4: float = ...,
                 tau_x: float = ..., tau_y: float = ...) -> None: ...

class Equidistant:
    k1: float; k2: float; k3: float; k4: float
    def __init__(self, k1: float = ..., k2: float = ..., k3: float = ...,
                 k4: float = ...) -> None: ...

class Projection:
    uv: Array  # (2,) pixel [px]
    xy: Array  # (2,) ideal normalized point
    status: Status

class PinholeCamera:
    fx: float; fy: float; cx: float; cy: float; width: int; height: int
    distortion: Optional[BrownConrady]
    fisheye: Optional[Equidistant]
    def __init__(self, fx: float, fy: float, cx: float, cy: float, width: int = ...,
                 height: int = ..., distortion: Optional[BrownConrady] = ...,
                 fisheye: Optional[Equidistant] = ...) -> None: ...
    def project(self, p_camera: ArrayLike, min_depth: float = ...) -> Projection: ...
    def to_normalized(self, uv: ArrayLike) -> Tuple[Array, Status]: ...
    def to_pixel(self, xy: ArrayLike) -> Array: ...
    @staticmethod
    def logitech_c270() -> "PinholeCamera": ...

class StereoRig:
    left_T_sensor: Array   # (4, 4)
    right_T_sensor: Array  # (4, 4)
    def __init__(self, left_T_sensor: ArrayLike, right_T_sensor: ArrayLike) -> None: ...
    @staticmethod
    def parallel(baseline: float) -> "StereoRig": ...
    @staticmethod
    def verged(baseline: float, theta: float) -> "StereoRig": ...
    def baseline(self) -> float: ...
    def project(self, p_sensor: ArrayLike, min_depth: float = ...) -> Tuple[Array, Status]: ...

class Triangulation:
    point: Array  # (3,) in {S} [m]
    valid: bool
    status: Status
    residual: float

def point_interaction(x: float, y: float, Z: float) -> Tuple[Array, Status]: ...  # (2, 6)
def stereo_point_interaction(rig: StereoRig, p_sensor: ArrayLike) -> Tuple[Array, Status]: ...
def triangulate(rig: StereoRig, xy_left: ArrayLike, xy_right: ArrayLike,
                min_depth: float = ..., max_residual: float = ...) -> Triangulation: ...

Gain = Union[float, Tuple[float, float, float]]

class MarkerColor:
    name: str
    rgb: Tuple[int, int, int]
    rgb_tolerance: int
    hue_tolerance_deg: float
    min_saturation: float
    min_value: float
    def __init__(self, name: str, r: int, g: int, b: int, rgb_tolerance: int = ...,
                 hue_tolerance_deg: float = ..., min_saturation: float = ...,
                 min_value: float = ...) -> None: ...

def default_markers() -> list[MarkerColor]: ...

class Blob:
    found: bool
    u: float; v: float; u_weighted: float; v_weighted: float
    area: int
    box: Tuple[int, int, int, int]  # u_min, v_min, u_max, v_max (inclusive)

class MarkerDetector:
    blobs: list[Blob]
    colors: list[MarkerColor]
    method: str
    def __init__(self, max_width: int, max_height: int,
                 colors: Optional[Sequence[MarkerColor]] = ..., method: str = ...,
                 min_area: int = ..., max_labels: int = ...) -> None: ...
    # image: (H, W, 3) uint8 RGB or BGR, or (H, W) uint8 grey; read in place when each row's
    # pixels are contiguous. Releases the GIL.
    def detect(self, image: npt.NDArray[np.uint8], format: str = ...) -> Status: ...
    def centroids(self, weighted: bool = ...) -> Array: ...  # (N, 2), NaN where not found

has_apriltag: bool  # TagDetector exists only when True

class TagDetection:
    id: int
    hamming: int
    decision_margin: float
    center: Array  # (2,)
    corners: Array  # (4, 2): bottom-left, bottom-right, top-right, top-left as printed

class TagDetector:
    detections: list[TagDetection]
    dropped: int
    def __init__(self, family: str = ..., decimate: float = ..., sigma: float = ...,
                 refine_edges: bool = ..., decode_sharpening: float = ..., threads: int = ...,
                 max_hamming: int = ..., max_tags: int = ...) -> None: ...
    # image: (H, W) uint8 grey or (H, W, 3) uint8 RGB / BGR. Releases the GIL.
    def detect(self, image: npt.NDArray[np.uint8], format: str = ...) -> Status: ...

class FeatureBank:
    points: int
    time: float
    tracked_count: int
    velocities: Array  # (2, N)
    # filter: any of the six filters above (the prototype: its model and config), 1-8 points
    def __init__(self, filter: object, points: int, max_missing_frames: int = ...) -> None: ...
    def reset(self, t: float, z0: ArrayLike, valid: Optional[Sequence[bool]] = ...) -> Status: ...
    def observe(self, t: float, z: ArrayLike, valid: Optional[Sequence[bool]] = ...,
                ego: Optional[ArrayLike] = ...) -> Status: ...
    def positions_at(self, t: float, ego: Optional[ArrayLike] = ...) -> Array: ...  # (2, N)
    def frames_missing(self, i: int) -> int: ...
    def missing(self, i: int) -> bool: ...
    def lost(self, i: int) -> bool: ...
    def point_status(self, i: int) -> Status: ...
    def filter(self, i: int) -> object: ...  # a copy of point i's filter

class _SerialChain:
    joints: int
    lower: Array
    upper: Array
    max_velocity: Array
    dh: Array  # (N, 4): offset, d, a, alpha
    def __init__(self, dh: ArrayLike, lower: ArrayLike, upper: ArrayLike,
                 max_velocity: ArrayLike) -> None: ...
    def forward(self, q: ArrayLike) -> Tuple[Array, Status]: ...  # (4, 4)
    def jacobian_base(self, q: ArrayLike) -> Tuple[Array, Status]: ...  # (6, N)
    def jacobian_flange(self, q: ArrayLike) -> Tuple[Array, Status]: ...  # (6, N)
    def within_limits(self, q: ArrayLike) -> bool: ...
    def set_max_velocity(self, joint: int, velocity: float) -> None: ...

class SerialChain6(_SerialChain): ...
class SerialChain7(_SerialChain): ...

def SerialChain(dh: ArrayLike, lower: ArrayLike, upper: ArrayLike,
                max_velocity: ArrayLike) -> _SerialChain: ...
def denso_vp6242() -> SerialChain6: ...
def puma_260() -> SerialChain6: ...
def thesis_flange_T_sensor() -> Array: ...  # (4, 4)

def twist_to_joints(chain: _SerialChain, q: ArrayLike, flange_T_sensor: ArrayLike,
                    twist: ArrayLike, damping: float = ...,
                    activation: float = ...) -> Tuple[Array, Status]: ...  # (N,)

class TwistLimits:
    max_linear: float
    max_angular: float
    max_axis: Array  # (6,)
    max_linear_acceleration: float
    max_angular_acceleration: float
    def __init__(self, max_linear: float = ..., max_angular: float = ...,
                 max_axis: Optional[ArrayLike] = ..., max_linear_acceleration: float = ...,
                 max_angular_acceleration: float = ...) -> None: ...
    def saturate(self, twist: ArrayLike) -> Tuple[Array, Status]: ...
    def limit(self, twist: ArrayLike, previous: ArrayLike, dt: float) -> Tuple[Array, Status]: ...

class _JointLimits:
    lower: Array
    upper: Array
    max_velocity: Array
    max_acceleration: Array
    def __init__(self, lower: ArrayLike, upper: ArrayLike, max_velocity: ArrayLike,
                 max_acceleration: ArrayLike) -> None: ...
    def within(self, q: ArrayLike) -> bool: ...
    def limit(self, q: ArrayLike, qdot: ArrayLike, previous: ArrayLike,
              dt: float) -> Tuple[Array, Status]: ...

class JointLimits6(_JointLimits): ...
class JointLimits7(_JointLimits): ...

def JointLimits(lower: ArrayLike, upper: ArrayLike, max_velocity: ArrayLike,
                max_acceleration: ArrayLike) -> _JointLimits: ...

has_urdf: bool  # load_urdf and UrdfChain exist only when True

class UrdfError(RuntimeError): ...

class UrdfJoint:
    name: str
    type: str  # "revolute", "continuous" or "prismatic"
    origin: Array  # (4, 4)
    axis: Array  # (3,)
    lower: float
    upper: float
    max_velocity: float

class UrdfChain:
    joints: int
    joint_list: list[UrdfJoint]
    tip_offset: Array  # (4, 4)
    def forward(self, q: ArrayLike) -> Tuple[Array, Status]: ...  # (4, 4)
    def jacobian_base(self, q: ArrayLike) -> Tuple[Array, Status]: ...  # (6, joints)
    def jacobian_tip(self, q: ArrayLike) -> Tuple[Array, Status]: ...  # (6, joints)

def load_urdf(path: str, base_link: str, tip_link: str) -> UrdfChain: ...

class _Filter:
    # Keywords of every constructor: FilterConfig's (measurement_sigma, initial_variance, gate,
    # max_consecutive_outliers, divergence_low, divergence_high, divergence_steps, forgetting,
    # max_dt, min_dt, max_variance, ukf_alpha, ukf_beta, ukf_kappa).
    position: Array  # (2,)
    velocity: Array  # (2,)
    state: Array
    covariance: Array
    nis: float
    reinitializations: int
    diverged: bool
    initializing: bool
    def reset(self, z: ArrayLike) -> Status: ...
    def predict(self, dt: float, ego: Optional[ArrayLike] = ...) -> Status: ...
    def update(self, z: ArrayLike) -> Status: ...
    def position_ahead(self, tau: float, ego: Optional[ArrayLike] = ...) -> Array: ...

class KalmanFilterCV(_Filter):
    def __init__(self, acceleration: float = ..., **config: float) -> None: ...
class KalmanFilterCA(_Filter):
    def __init__(self, jerk: float = ..., **config: float) -> None: ...
class RecursiveLeastSquaresCV(_Filter):
    def __init__(self, forgetting: float = ..., **config: float) -> None: ...
class ExtendedKalmanFilterCT(_Filter):
    def __init__(self, linear_acceleration: float = ..., angular_acceleration: float = ...,
                 **config: float) -> None: ...
class UnscentedKalmanFilterCT(_Filter):
    def __init__(self, linear_acceleration: float = ..., angular_acceleration: float = ...,
                 **config: float) -> None: ...
class ImmFilterCV(_Filter):
    def __init__(self, quiet: float, manoeuvre: float, quiet_sojourn: float = ...,
                 manoeuvre_sojourn: float = ..., manoeuvre_prior: float = ...,
                 **config: float) -> None: ...
    def probability(self, model: int) -> float: ...
    def model_state(self, model: int) -> Array: ...

has_calib: bool  # the calibration-file functions exist only when True

class CalibFileError(RuntimeError): ...

class StereoCalibration:
    left: PinholeCamera
    right: PinholeCamera
    rig: StereoRig
    def __init__(self, left: PinholeCamera, right: PinholeCamera, rig: StereoRig) -> None: ...

def load_camera(path: str) -> PinholeCamera: ...
def save_camera(path: str, camera: PinholeCamera, format: str = ..., name: str = ...) -> None: ...
def load_stereo(path: str, metres_per_unit: float = ...) -> StereoCalibration: ...
def load_stereo_opencv(intrinsics_path: str, extrinsics_path: str,
                       metres_per_unit: float = ...) -> StereoCalibration: ...
def load_stereo_ros(left_path: str, right_path: str) -> StereoCalibration: ...
def save_stereo(path: str, calibration: StereoCalibration) -> None: ...

class _Servo:
    points: int
    dim: int
    def observe(self, t_capture: float, measurement: ArrayLike,
                valid: Optional[Sequence[bool]] = ...) -> Status: ...
    def update(self, t_now: float) -> Tuple[Status, Array]: ...  # twist (6,)
    def set_desired(self, desired: ArrayLike) -> Status: ...
    @property
    def state(self) -> dict: ...

class MonoServo3(_Servo): ...
class MonoServo4(_Servo): ...
class MonoServo5(_Servo): ...
class MonoServo6(_Servo): ...
class MonoServo7(_Servo): ...
class MonoServo8(_Servo): ...
class StereoServo3(_Servo): ...
class StereoServo4(_Servo): ...
class StereoServo5(_Servo): ...
class StereoServo6(_Servo): ...
class StereoServo7(_Servo): ...
class StereoServo8(_Servo): ...
class StereoPoint3DServo3(_Servo): ...
class StereoPoint3DServo4(_Servo): ...
class StereoPoint3DServo5(_Servo): ...
class StereoPoint3DServo6(_Servo): ...
class StereoPoint3DServo7(_Servo): ...
class StereoPoint3DServo8(_Servo): ...
class MonoTrackingServo3(_Servo): ...
class MonoTrackingServo4(_Servo): ...
class MonoTrackingServo5(_Servo): ...
class MonoTrackingServo6(_Servo): ...
class MonoTrackingServo7(_Servo): ...
class MonoTrackingServo8(_Servo): ...
class StereoTrackingServo3(_Servo): ...
class StereoTrackingServo4(_Servo): ...
class StereoTrackingServo5(_Servo): ...
class StereoTrackingServo6(_Servo): ...
class StereoTrackingServo7(_Servo): ...
class StereoTrackingServo8(_Servo): ...

# law: "proportional" (default), "integral" (eqs 2.7 + 2.8), "feed_forward" (eq 2.9)
def MonoServo(desired: ArrayLike, *, depth: float = ..., gain: Gain = ...,
              stale_timeout: float = ..., min_points: Optional[int] = ...,
              max_feature: float = ..., damping: float = ..., activation: float = ...,
              law: str = ..., integral_gain: float = ..., max_integral: float = ...,
              smoothing: float = ...) -> _Servo: ...
def StereoServo(desired: ArrayLike, rig: StereoRig, *, min_depth: float = ...,
                max_residual: float = ..., gain: Gain = ..., stale_timeout: float = ...,
                min_points: Optional[int] = ..., max_feature: float = ..., damping: float = ...,
                activation: float = ..., law: str = ..., integral_gain: float = ...,
                max_integral: float = ..., smoothing: float = ...) -> _Servo: ...
# law: "predictor_feed_forward" (default), "integral", "feed_forward" (eq 2.9), "proportional"
def MonoTrackingServo(desired: ArrayLike, *, law: str = ..., depth: float = ...,
                      gain: Gain = ..., acceleration: float = ...,
                      measurement_sigma: float = ..., initial_variance: float = ...,
                      max_missing_frames: int = ..., ego_motion: bool = ...,
                      integrate_ego_motion: bool = ..., integral_gain: float = ...,
                      max_integral: float = ..., smoothing: float = ...,
                      stale_timeout: float = ..., min_points: Optional[int] = ...,
                      max_feature: float = ..., damping: float = ...,
                      activation: float = ...) -> _Servo: ...
def StereoTrackingServo(desired: ArrayLike, rig: StereoRig, *, law: str = ...,
                        min_depth: float = ..., max_residual: float = ..., gain: Gain = ...,
                        acceleration: float = ..., measurement_sigma: float = ...,
                        initial_variance: float = ..., max_missing_frames: int = ...,
                        ego_motion: bool = ..., integrate_ego_motion: bool = ...,
                        integral_gain: float = ..., max_integral: float = ...,
                        smoothing: float = ..., stale_timeout: float = ...,
                        min_points: Optional[int] = ..., max_feature: float = ...,
                        damping: float = ..., activation: float = ...) -> _Servo: ...
# desired: 3 numbers (X, Y, Z [m]) per point; observe: 4 normalized numbers per point
def StereoPoint3DServo(desired: ArrayLike, rig: StereoRig, *, min_depth: float = ...,
                       max_residual: float = ..., gain: Gain = ..., stale_timeout: float = ...,
                       min_points: Optional[int] = ..., max_feature: float = ...,
                       damping: float = ..., activation: float = ..., law: str = ...,
                       integral_gain: float = ..., max_integral: float = ...,
                       smoothing: float = ...) -> _Servo: ...

has_catch: bool  # catch_run and catch_plan exist only when True

# parallax_catch (docs/catching.md). row: runs.csv's columns by name; trace: t (T,), q (T, 6),
# sensor_position (T, 3), twist (T, 6), features_px / predicted_px / error_px (T, M),
# status / visible (T,) int, grasp_error_mm / grasp_error_deg (T,) float, limited (T,) bool.
# Both release the GIL.
def catch_run(scenario: int = ..., sensor: str = ..., predictor: str = ...,
              law: Optional[str] = ..., *, from_pixels: bool = ..., setting: str = ...,
              seed_base: int = ..., duration: Optional[float] = ...,
              speed_max: Optional[float] = ..., trajectory: Optional[str] = ...,
              trace: bool = ...) -> Tuple[dict, Optional[dict]]: ...
# runs.csv as {column name: (R,) float64, int64 or str array}
def catch_plan(scenarios: int = ..., sensors: Union[str, Sequence[str]] = ...,
               predictors: Union[str, Sequence[str]] = ..., laws: Union[str, Sequence[str]] = ...,
               *, from_pixels: bool = ..., setting: str = ..., seed_base: int = ...,
               duration: Optional[float] = ..., speed_max: Optional[float] = ...,
               trajectory: Optional[str] = ..., jobs: int = ...) -> dict: ...
