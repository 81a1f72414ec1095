/// @file
/// The closed-loop simulator: the DENSO arm carrying a mono camera or a stereo rig, a rigid
/// N-point target moving in the world (N = the servo's point count), simulated cameras (pixel
/// noise, quantization, frame rate, latency, field-of-view loss), the servo at its own rate, the
/// sensor twist mapped to joint velocities (damped least squares) within the joint limits, and the
/// metrics of thesis Table 4.1. Not on the control path: it may allocate (traces).
#pragma once

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallax/camera/pinhole.hpp"
#include "parallax/control/limits.hpp"
#include "parallax/robot/denso_vp6242.hpp"
#include "parallax/robot/joint_limits.hpp"
#include "parallax/robot/joint_space.hpp"
#include "parallax/servo/servo.hpp"
#include "parallax/sim/target_motion.hpp"

namespace parallax::sim {

using Joints6 = Eigen::Matrix<double, 6, 1>;

/// What a simulated camera frame delivers, when it is not the exact projection plus noise:
/// e.g. `sim::PixelFrontEnd` (sim/pixel_front_end.hpp) renders the images and detects the
/// markers in them. Called once per camera frame by `run_closed_loop`.
class FrontEnd {
 public:
  virtual ~FrontEnd() = default;
  /// The frame at time `t` [s]: `camera_T_target[k]` is the true pose of the target in camera
  /// k (`cameras` = 1: the mono camera; 2: left, right). Writes `px` and `valid` for the
  /// `points` target points in the simulator's order (mono: p1, p2, …, 2 doubles each;
  /// stereo: l1, r1, l2, r2, …), pixels as `PinholeCamera::project` gives them (distorted).
  /// A point the front end did not find is `valid = false` (its pixels are then ignored).
  virtual void measure(double t, const Pose<double>* camera_T_target, int cameras, int points,
                       double* px, bool* valid) = 0;
};

/// The simulated cameras (every camera of the rig is this one).
struct CameraModel {
  PinholeCamera<double> camera = PinholeCamera<double>::thesis_simulation();
  double noise_px = 0.0;     ///< σ of Gaussian pixel noise (exact projections only)
  bool quantize = false;     ///< round pixels to integers (exact projections only)
  double frame_rate = 30.0;  ///< [Hz]
  double latency = 0.0;      ///< capture → servo [s]
  unsigned seed = 1;
  /// Where the rig's cameras really are, if not where the servo's calibration
  /// (`Config::features.rig`) puts them: a calibration error (thesis §5.6.2). The
  /// images and the metrics' true pixels come from this rig (and s*, see `taught_desired`);
  /// the servo's interaction matrix and triangulation from its own.
  std::optional<StereoRig<double>> true_rig;
  /// With `true_rig`: true, s* is taught by showing (what the true cameras see at the grasp
  /// pose); false, s* is computed from the servo's calibrated rig, as pixels written down
  /// from the model would be.
  bool taught_desired = true;
  /// If set, each frame's pixels come from it, not from the exact projection (`noise_px` and
  /// `quantize` are then not applied). Not owned; one front end per concurrent run.
  FrontEnd* front_end = nullptr;
};

/// An arm of any chain type with N joints known at compile time: what sits between
/// the servo and it. `Chain` is `robot::SerialChain<double, N>` or a URDF's
/// `robot::FixedUrdfChain<N>` (robot/urdf.hpp): anything with `Joints`, `kJoints`,
/// `forward`, `jacobian_flange`, `lower`, `upper`, `max_velocity` and `within_limits`.
template <class Chain>
struct ArmModelOf {
  using Joints = typename Chain::Joints;
  Chain arm;
  Pose<double> flange_T_sensor =
      Pose<double>::Identity();                     ///< the sensor in the flange (tip) frame
  Joints q0 = Joints::Zero();                       ///< where the run starts
  Joints max_acceleration = Joints::Constant(8.0);  ///< [rad/s²]
  pinv::DampedLeastSquares dls = pinv::DampedLeastSquares(1e-2, 2e-2);
  control::TwistLimits<double> twist_limits{};
};

/// The thesis's arm: the DENSO VP-6242 with the thesis's hand–eye pose.
struct ArmModel : ArmModelOf<robot::SerialChain<double, 6>> {
  ArmModel() : ArmModelOf<robot::SerialChain<double, 6>>{robot::denso_vp6242<double>()} {
    flange_T_sensor = robot::thesis_flange_T_sensor<double>();
    q0 << 0.0, 0.0, 2.3, 0.0, 0.8, 0.0;  // elbow clear of J3's limit
  }
};

/// The task: target geometry and motion, where the sensor starts and where it should end.
struct Scenario {
  /// The target's points in its own frame [m], one per column, in the servo's feature order;
  /// as many as the servo has points (checked by `run_closed_loop`).
  Eigen::Matrix3Xd target_points;
  Pose<double> sensor_T_target0 =
      Pose<double>::Identity();  ///< the target as the sensor sees it at t = 0
  Pose<double> target_T_grasp =
      Pose<double>::Identity();  ///< the sensor pose at the grasp, in the target frame
  TargetMotion motion = TargetMotion::fixed(Vec3<double>::Zero());  ///< displacement of the target
  double duration = 10.0;                                           ///< [s]
  double control_rate = 1000.0;                                     ///< [Hz]
  double converged_px = 5.0;        ///< convergence: max feature error below this [px]
  double grasp_tolerance_mm = 5.0;  ///< grasped: sensor within this of the grasp pose
  /// `Metrics::max_tracking_error_after_start_px` counts from this time on [s]: past a
  /// predictor's start-up (two frames for its first velocity, then its transient).
  double tracking_start_s = 0.5;
};

/// Thesis Table 4.1's columns and ours.
struct Metrics {
  /// The first time the max feature error |s − s*| (true pixels) is below `converged_px`.
  double convergence_time_s = INFINITY;
  /// From then on it stays below (inf if it is above at the end, or the servo stopped).
  double settling_time_s = INFINITY;
  double final_error_px = INFINITY;  ///< max feature error at the end [px]
  double steady_error_px = 0;        ///< max feature error over the last third of the run [px]
  double angular_speed_t0_deg_s = 0, linear_speed_t0_cm_s = 0;
  double max_tracking_error_px = 0, rms_tracking_error_px = 0;
  /// The same max, over the cycles from `Scenario::tracking_start_s` on [px].
  double max_tracking_error_after_start_px = 0;
  double grasp_error_mm = INFINITY, grasp_time_s = INFINITY;
  bool grasped = false;
  int limit_events = 0;    ///< control cycles in which a joint limit acted
  int stopped_cycles = 0;  ///< control cycles in which the servo answered other than ok
  /// Camera frames in which some image point was not delivered (out of view, or not found by
  /// the front end).
  int lost_point_frames = 0;
  /// The mean commanded sensor twist (after the twist limits) over the last third of the run
  /// (vx, vy, vz [m/s], ωx, ωy, ωz [rad/s]): what persists once the servo has settled,
  /// e.g. the ω_z a rig calibration error leaves (thesis §5.6.2).
  Twist<double> steady_twist = Twist<double>::Zero();
  bool limits_respected = true;  ///< no joint ever outside its position limits
};

/// One row of a run's trace.
struct TraceRow {
  double t;
  Eigen::VectorXd q;             ///< joints [rad or m]
  Vec3<double> sensor_position;  ///< in the robot base [m]
  Twist<double> twist;           ///< sensor frame
  Eigen::VectorXd features_px;   ///< true pixels now
  Eigen::VectorXd predicted_px;  ///< what the servo used
  Eigen::VectorXd error_px;      ///< e in pixels
  Status status = Status::ok;    ///< the servo's answer this cycle
  int visible = 0;               ///< image points in view
};

namespace detail {

/// Pixels of the target seen from the sensor pose, for a mono camera at the sensor origin or
/// a stereo rig; `valid` per image point (in front and in the image).
template <int M, bool kStereo, class RigOrNull>
void view(const CameraModel& cam, const RigOrNull& rig, const Pose<double>& sensor_T_target,
          const Eigen::Matrix3Xd& pts, Eigen::Matrix<double, M, 1>& px,
          std::array<bool, M / 2>& valid) {
  constexpr int kPoints = kStereo ? M / 4 : M / 2;
  if (pts.cols() != kPoints)
    throw std::invalid_argument("parallax::sim: the scenario has " + std::to_string(pts.cols()) +
                                " target points, the servo " + std::to_string(kPoints));
  for (int i = 0; i < kPoints; ++i) {
    const Vec3<double> p = sensor_T_target * Vec3<double>(pts.col(i));
    if constexpr (kStereo) {
      const Projection<double> l = cam.camera.project(rig.left_T_sensor * p);
      const Projection<double> r = cam.camera.project(rig.right_T_sensor * p);
      px.template segment<2>(4 * i) = l.uv;
      px.template segment<2>(4 * i + 2) = r.uv;
      valid[2 * i] = l.status == Status::ok;
      valid[2 * i + 1] = r.status == Status::ok;
    } else {
      const Projection<double> m = cam.camera.project(p);
      px.template segment<2>(2 * i) = m.uv;
      valid[i] = m.status == Status::ok;
    }
  }
}

template <int M>
Eigen::Matrix<double, M, 1> to_normalized(const CameraModel& cam,
                                          const Eigen::Matrix<double, M, 1>& px) {
  Eigen::Matrix<double, M, 1> s;
  for (int i = 0; i < M / 2; ++i)
    s.template segment<2>(2 * i) =
        cam.camera.to_normalized(Vec2<double>(px.template segment<2>(2 * i)));
  return s;
}

template <int M>
Eigen::Matrix<double, M, 1> to_pixels(const CameraModel& cam,
                                      const Eigen::Matrix<double, M, 1>& s) {
  Eigen::Matrix<double, M, 1> px;
  for (int i = 0; i < M / 2; ++i)
    px.template segment<2>(2 * i) = cam.camera.to_pixel(Vec2<double>(s.template segment<2>(2 * i)));
  return px;
}

}  // namespace detail

/// The desired features s* (normalized) of a scenario for the servo's feature policy: the
/// exact view of the target from the grasp pose (through `cam.true_rig` if set and
/// `cam.taught_desired`).
template <class ServoT>
typename ServoT::FeatureVector desired_features(const typename ServoT::Config& cfg,
                                                const CameraModel& cam, const Scenario& sc) {
  constexpr int M = ServoT::kMeasurementDim;
  Eigen::Matrix<double, M, 1> px;
  std::array<bool, M / 2> valid;
  const Pose<double> grasp_T_target = sc.target_T_grasp.inverse(Eigen::Isometry);
  if constexpr (ServoT::kStereo) {
    detail::view<M, true>(cam,
                          cam.true_rig && cam.taught_desired ? *cam.true_rig : cfg.features.rig,
                          grasp_T_target, sc.target_points, px, valid);
  } else {
    detail::view<M, false>(cam, 0, grasp_T_target, sc.target_points, px, valid);
  }
  for (bool v : valid)
    if (!v)
      throw std::invalid_argument("parallax::sim: a target point is out of view at the grasp pose");
  typename ServoT::FeatureVector s;
  typename ServoT::GroupMask all;
  all.fill(true);
  if (cfg.features.features(cfg.depth, detail::to_normalized<M>(cam, px), all, s) != Status::ok)
    throw std::invalid_argument("parallax::sim: the feature type cannot form s* at the grasp pose");
  return s;
}

/// Runs one closed loop; fills `trace` (every `trace_every` cycles) if given.
template <class ServoT, class Chain>
Metrics run_closed_loop(ServoT& servo, const CameraModel& cam, const ArmModelOf<Chain>& arm_model,
                        const Scenario& sc, std::vector<TraceRow>* trace = nullptr,
                        int trace_every = 10) {
  constexpr int M = ServoT::kMeasurementDim;  // the servo's measured image points, stacked
  constexpr int kJ = Chain::kJoints;
  using Vec = Eigen::Matrix<double, M, 1>;
  using Joints = typename Chain::Joints;
  const auto& arm = arm_model.arm;
  cam.camera.validate();  // the simulator stores and uses these: checked once
  const robot::JointLimits<double, kJ> limits{arm.lower(), arm.upper(), arm.max_velocity(),
                                              arm_model.max_acceleration};
  limits.validate();
  std::mt19937_64 gen(cam.seed);
  std::normal_distribution<double> noise(0.0, cam.noise_px > 0 ? cam.noise_px : 1.0);
  const double dt = 1.0 / sc.control_rate;
  const Pose<double> w_T_target0 =
      arm.forward(arm_model.q0) * arm_model.flange_T_sensor * sc.sensor_T_target0;
  const Vec3<double> start = sc.motion.state(0).position;
  const Vec desired_px = detail::to_pixels<M>(cam, servo.desired_measurement());
  if constexpr (ServoT::kStereo) {
    if (cam.true_rig) cam.true_rig->validate();
  }
  const StereoRig<double> true_rig = [&] {
    if constexpr (ServoT::kStereo)
      return cam.true_rig ? *cam.true_rig : servo.config().features.rig;
    else
      return StereoRig<double>::parallel(0.1);  // unused by a mono servo
  }();
  struct Frame {
    double t_capture, release;
    Vec s;
    typename ServoT::Mask valid;
  };
  std::deque<Frame> pending;
  Metrics m;
  Joints q = arm_model.q0, qd = Joints::Zero();
  Twist<double> last_twist = Twist<double>::Zero();
  double next_frame = 0, sq_sum = 0, settled_since = INFINITY;
  long tracked = 0, steady_cycles = 0;
  bool first_command = true;
  const long steps = static_cast<long>(std::llround(sc.duration * sc.control_rate));
  for (long k = 0; k <= steps; ++k) {
    const double t = k * dt;
    const Pose<double> w_T_s = arm.forward(q) * arm_model.flange_T_sensor;
    Pose<double> w_T_target = w_T_target0;
    w_T_target.translation() += sc.motion.state(t).position - start;
    const Pose<double> s_T_target = w_T_s.inverse(Eigen::Isometry) * w_T_target;
    Vec px_true;
    typename ServoT::Mask visible;
    if constexpr (ServoT::kStereo) {
      detail::view<M, true>(cam, true_rig, s_T_target, sc.target_points, px_true, visible);
    } else {
      detail::view<M, false>(cam, 0, s_T_target, sc.target_points, px_true, visible);
    }
    if (t + 1e-12 >= next_frame) {  // a camera frame
      Vec px = px_true;
      typename ServoT::Mask delivered = visible;
      if (cam.front_end) {
        constexpr int kCameras = ServoT::kStereo ? 2 : 1;
        Pose<double> c_T_t[2] = {s_T_target, s_T_target};
        if constexpr (ServoT::kStereo) {
          c_T_t[0] = true_rig.left_T_sensor * s_T_target;
          c_T_t[1] = true_rig.right_T_sensor * s_T_target;
        }
        bool found[M / 2];
        cam.front_end->measure(t, c_T_t, kCameras, M / (2 * kCameras), px.data(), found);
        for (int i = 0; i < M / 2; ++i) {
          delivered[i] = found[i] && std::isfinite(px(2 * i)) && std::isfinite(px(2 * i + 1));
          if (!delivered[i]) px.template segment<2>(2 * i).setZero();  // carries no measurement
        }
      } else {
        if (cam.noise_px > 0)
          for (int i = 0; i < M; ++i) px(i) += noise(gen);
        if (cam.quantize) px = px.array().round().matrix();
      }
      pending.push_back({t, t + cam.latency, detail::to_normalized<M>(cam, px), delivered});
      if (std::count(delivered.begin(), delivered.end(), false) > 0) ++m.lost_point_frames;
      next_frame += 1.0 / cam.frame_rate;
    }
    while (!pending.empty() && pending.front().release <= t + 1e-12) {
      servo.observe(pending.front().t_capture, pending.front().s, pending.front().valid);
      pending.pop_front();
    }
    Twist<double> v;
    const Status st = servo.update(t, v);
    if (st != Status::ok) ++m.stopped_cycles;
    if (st == Status::ok) {
      if (first_command) {
        m.angular_speed_t0_deg_s = v.tail<3>().norm() * 180 / M_PI;
        m.linear_speed_t0_cm_s = v.head<3>().norm() * 100;
        first_command = false;
      }
      const Vec predicted_px = detail::to_pixels<M>(cam, Vec(servo.state().measurement));
      // Over the image points the servo used: a lost point's feature is replaced by its s*
      // (Servo::update), which is no prediction, and its true pixel is out of view.
      constexpr int kPer = ServoT::kStereo ? 2 : 1;
      double track = 0, sq = 0;
      int used = 0;
      for (int i = 0; i < M / (2 * kPer); ++i) {
        bool in = true;
        for (int j = 0; j < kPer; ++j)
          in = in && visible[kPer * i + j] && !servo.predictor().lost(kPer * i + j);
        if (!in) continue;
        const auto d = (predicted_px - px_true).template segment<2 * kPer>(2 * kPer * i);
        track = std::max(track, d.cwiseAbs().maxCoeff());
        sq += d.squaredNorm();
        used += kPer;
      }
      m.max_tracking_error_px = std::max(m.max_tracking_error_px, track);
      if (t >= sc.tracking_start_s)
        m.max_tracking_error_after_start_px = std::max(m.max_tracking_error_after_start_px, track);
      if (used > 0) {
        sq_sum += sq / used;
        ++tracked;
      }
      const double err = (px_true - desired_px).cwiseAbs().maxCoeff();
      m.final_error_px = err;
      if (t >= sc.duration * 2 / 3) m.steady_error_px = std::max(m.steady_error_px, err);
      if (err < sc.converged_px) {
        if (!std::isfinite(m.convergence_time_s)) m.convergence_time_s = t;
        if (!std::isfinite(settled_since)) settled_since = t;
      } else {
        settled_since = INFINITY;
      }
    } else {
      settled_since = INFINITY;
    }
    const double grasp_mm =
        (s_T_target.inverse(Eigen::Isometry).translation() - sc.target_T_grasp.translation())
            .norm() *
        1000;
    m.grasp_error_mm = grasp_mm;
    if (grasp_mm < sc.grasp_tolerance_mm && !std::isfinite(m.grasp_time_s)) m.grasp_time_s = t;
    (void)arm_model.twist_limits.limit(v, last_twist, dt);
    last_twist = v;
    if (t >= sc.duration * 2 / 3) {
      m.steady_twist += v;
      ++steady_cycles;
    }
    Joints qd_cmd;
    (void)robot::twist_to_joints(arm, q, arm_model.flange_T_sensor, v, arm_model.dls, qd_cmd);
    Joints qd_out;
    if (limits.limit(q, qd_cmd, qd, dt, qd_out) != Status::ok) ++m.limit_events;
    qd = qd_out;
    // What the sensor really does this cycle (after the twist and joint limits): the
    // predictors' ego-motion input.
    const Twist<double> executed =
        velocity_twist(arm_model.flange_T_sensor.inverse(Eigen::Isometry)) *
        (arm.jacobian_flange(q) * qd);
    (void)servo.set_executed_twist(executed);
    q += qd * dt;
    if (!limits.within(q)) m.limits_respected = false;
    if (trace && k % trace_every == 0) {
      trace->push_back({t, Eigen::VectorXd(q), w_T_s.translation(), v, px_true,
                        detail::to_pixels<M>(cam, Vec(servo.state().measurement)),
                        detail::to_pixels<M>(cam, Vec(servo.state().measurement)) - desired_px, st,
                        static_cast<int>(std::count(visible.begin(), visible.end(), true))});
    }
  }
  m.rms_tracking_error_px = tracked ? std::sqrt(sq_sum / tracked) : 0;
  if (steady_cycles > 0) m.steady_twist /= static_cast<double>(steady_cycles);
  m.settling_time_s = settled_since;
  m.grasped = m.grasp_error_mm < sc.grasp_tolerance_mm;
  return m;
}

}  // namespace parallax::sim
