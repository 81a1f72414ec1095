/// @file
/// The closed-loop simulator: the DENSO arm carrying a mono camera or a stereo rig, a rigid
/// N-point target moving in the world (N = the servo's point count), simulated cameras (pixel
/// noise, quantization, frame rate, latency, field-of-view loss), the servo at its own rate, the
/// sensor twist mapped to joint velocities (damped least squares) within the joint limits, and the
/// metrics of thesis Table 4.1. Not on the control path: it may allocate (traces). The loop
/// and s*; its parts are headers of their own: sim/camera_model.hpp, sim/arm_model.hpp,
/// sim/scenario.hpp, sim/metrics.hpp.
#pragma once

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "parallax/robot/joint_limits.hpp"
#include "parallax/robot/joint_space.hpp"
#include "parallax/servo/pose_check.hpp"
#include "parallax/servo/servo.hpp"
#include "parallax/sim/arm_model.hpp"
#include "parallax/sim/camera_model.hpp"
#include "parallax/sim/metrics.hpp"
#include "parallax/sim/scenario.hpp"

namespace parallax::sim {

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

/// The q-quantile (0 ≤ q ≤ 1) of `v` by the nearest-rank rule (the ⌈q·n⌉-th smallest); 0 if
/// `v` is empty. Reorders `v`.
inline double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  const std::size_t n = v.size();
  std::size_t k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(n)));
  k = k == 0 ? 0 : k - 1;
  if (k >= n) k = n - 1;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

/// The angle of a rotation [deg].
inline double angle_deg(const Mat3<double>& r) {
  return parallax::servo::detail::rotation_angle(r) * 180 / M_PI;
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

/// Whether a predictor reports each point's outcome of the last frame, as
/// `predict::FeatureBank::point_status` does (predict::None does not).
template <class P, class = void>
struct ReportsPointStatus : std::false_type {};
template <class P>
struct ReportsPointStatus<P, std::void_t<decltype(std::declval<const P&>().point_status(0))>>
    : std::true_type {};

/// The image points of the last frame the servo was shown that its predictor refused as
/// outliers (outside its filter's gate); 0 for a predictor that reports none.
template <class ServoT>
int refused_points(const ServoT& servo) {
  using Predictor = std::decay_t<decltype(servo.predictor())>;
  int refused = 0;
  if constexpr (ReportsPointStatus<Predictor>::value) {
    for (int i = 0; i < ServoT::kMeasurementDim / 2; ++i)
      refused += servo.predictor().point_status(i) == Status::outlier ? 1 : 0;
  }
  return refused;
}

/// The standard deviation of the mean of `frames` pose offsets along its least certain
/// direction [mm]: the largest eigenvalue of σ̂² Σ C_f / frames², with σ̂² = `residual_sq` /
/// `dof` the image noise the fits' residuals show and Σ C_f `cov_sum_mm2` the sum of their
/// unit-noise translation covariances (`servo::PoseOffset::translation_covariance`, in mm²).
/// 0 with no degree of freedom left over (the noise cannot be told).
inline double mean_offset_sd(const Mat3<double>& cov_sum_mm2, double residual_sq, int dof,
                             int frames) noexcept {
  if (dof <= 0 || frames <= 0 || !all_finite(cov_sum_mm2) || !std::isfinite(residual_sq)) return 0;
  Vec3<double> lambda;
  Mat3<double> axes;
  (void)parallax::detail::symmetric_eigen<double, 3>(cov_sum_mm2, lambda, axes);
  const double var = residual_sq / dof * lambda.maxCoeff() / (double(frames) * frames);
  return var > 0 ? std::sqrt(var) : 0;
}

/// The target's speed as the servo's pose fits show it: each fit places the grasp pose in the
/// base (the sensor's pose at capture, from the arm's own kinematics, times the fitted
/// offset), and a least-squares line through the places of the last `window` seconds gives a
/// velocity. `now()` is the newest window's speed, `max()` the fastest window's [mm/s].
class SeenSpeed {
 public:
  explicit SeenSpeed(double window) : window_(window) {}
  void add(double t, const Vec3<double>& place_mm) {
    samples_.push_back({t, place_mm});
    while (samples_.front().t < t - window_ + 1e-9) samples_.pop_front();
    if (samples_.size() < 3 || t - samples_.front().t < window_ / 2) return;
    double t_mean = 0;
    Vec3<double> p_mean = Vec3<double>::Zero();
    for (const Sample& s : samples_) {
      t_mean += s.t;
      p_mean += s.place;
    }
    t_mean /= double(samples_.size());
    p_mean /= double(samples_.size());
    double stt = 0;
    Vec3<double> stp = Vec3<double>::Zero();
    for (const Sample& s : samples_) {
      stt += (s.t - t_mean) * (s.t - t_mean);
      stp += (s.t - t_mean) * (s.place - p_mean);
    }
    now_ = (stp / stt).norm();
    max_ = std::max(max_, now_);
    measured_ = true;
  }
  bool measured() const { return measured_; }
  double now() const { return now_; }
  double max() const { return max_; }

 private:
  struct Sample {
    double t;
    Vec3<double> place;
  };
  double window_, now_ = 0, max_ = 0;
  bool measured_ = false;
  std::deque<Sample> samples_;
};

/// Whether the simulator checks this servo's pose at the end (`Scenario::pose_check_mm`): a
/// stereo servo with 3 or more points, or a fixed-depth mono one with 4 or more.
template <class ServoT>
constexpr bool kChecksPose =
    ServoT::kStereo ? ServoT::kMeasurementDim / 4 >= 3
                    : ServoT::kMeasurementDim / 2 >= 4 &&
                          std::is_same_v<decltype(ServoT::Config::depth), depth::Fixed>;

/// The pose offset from the frame `s` (its points `valid`) to the servo's s*: triangulated
/// for stereo, fitted at the servo's Z* for mono.
template <class ServoT, class Vec, class Mask>
servo::PoseOffset<double> pose_offset(const ServoT& servo, const Vec& s, const Mask& valid) {
  constexpr int M = ServoT::kMeasurementDim;
  if constexpr (ServoT::kStereo) {
    return parallax::servo::stereo_pose_offset<double, M / 4>(
        parallax::servo::rig_of(servo.config().features), s, servo.desired_measurement(), valid);
  } else {
    return parallax::servo::mono_pose_offset<double, M / 2>(
        s, servo.desired_measurement(),
        Eigen::Matrix<double, M / 2, 1>::Constant(servo.config().depth.z), valid);
  }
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
    detail::view<M, true>(
        cam,
        cam.true_rig && cam.taught_desired ? *cam.true_rig : parallax::servo::rig_of(cfg.features),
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
  // Jitter and dropped frames draw from a stream of their own (the noise stays as it was).
  std::mt19937_64 frame_gen(static_cast<std::uint64_t>(cam.seed) * 0x9E3779B97F4A7C15ULL + 17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  if (!(cam.latency >= 0 && cam.latency_jitter >= 0 && cam.drop_probability >= 0 &&
        cam.drop_probability < 1 && cam.frame_rate > 0))
    throw std::invalid_argument(
        "parallax::sim::CameraModel: latency and latency_jitter must be >= 0, drop_probability "
        "in [0, 1), frame_rate > 0");
  const double dt = 1.0 / sc.control_rate;
  const Pose<double> w_T_target0 =
      arm.forward(arm_model.q0) * arm_model.flange_T_sensor * sc.sensor_T_target0;
  const Vec3<double> start = sc.motion.state(0).position;
  // The target's pose in the base at time t: a recorded motion gives it whole; the others
  // displace the scenario's start.
  const auto target_at = [&](double time) {
    const TargetState ts = sc.motion.state(time);
    if (sc.motion.absolute()) {
      Pose<double> p = Pose<double>::Identity();
      p.linear() = ts.orientation.toRotationMatrix();
      p.translation() = ts.position;
      return std::make_pair(p, ts.velocity);
    }
    Pose<double> p = w_T_target0;
    p.translation() += ts.position - start;
    return std::make_pair(p, ts.velocity);
  };
  const Vec desired_px = detail::to_pixels<M>(cam, servo.desired_measurement());
  if constexpr (ServoT::kStereo) {
    if (cam.true_rig) cam.true_rig->validate();
  }
  const StereoRig<double> true_rig = [&] {
    if constexpr (ServoT::kStereo)
      return cam.true_rig ? *cam.true_rig : parallax::servo::rig_of(servo.config().features);
    else
      return StereoRig<double>::parallel(0.1);  // unused by a mono servo
  }();
  struct Frame {
    double t_capture, release;
    Vec s;
    typename ServoT::Mask valid;
    Pose<double> w_T_s;  // the sensor's pose at capture (the arm's own kinematics)
  };
  std::deque<Frame> pending;
  Metrics m;
  Joints q = arm_model.q0, qd = Joints::Zero();
  Twist<double> last_twist = Twist<double>::Zero();
  double next_frame = 0, sq_sum = 0, settled_since = INFINITY, dwell_since = INFINITY;
  long tracked = 0, steady_cycles = 0;
  std::vector<double> track_samples, feature_samples;
  Status last_status = Status::ok;
  double last_servo_error_px = 0;
  bool first_command = true;
  Vec3<double> pose_sum_mm = Vec3<double>::Zero();
  Mat3<double> pose_cov_sum = Mat3<double>::Zero();  // Σ of the fits' unit-noise covariances
  double pose_residual_sq = 0;
  int pose_frames = 0, pose_dof = 0;
  double newest_capture = -INFINITY;  // of the frames the servo was shown
  // The allowance for the motion no frame showed is part of the pose check (off with it).
  const bool unseen_check = sc.unseen_motion_check && std::isfinite(sc.pose_check_mm);
  detail::SeenSpeed seen_speed(sc.grasp_dwell_s);
  const long steps = static_cast<long>(std::llround(sc.duration * sc.control_rate));
  for (long k = 0; k <= steps; ++k) {
    const double t = k * dt;
    const Pose<double> w_T_s = arm.forward(q) * arm_model.flange_T_sensor;
    const auto [w_T_target, target_velocity] = target_at(t);
    const Pose<double> s_T_target = w_T_s.inverse(Eigen::Isometry) * w_T_target;
    Vec px_true;
    typename ServoT::Mask visible;
    if constexpr (ServoT::kStereo) {
      detail::view<M, true>(cam, true_rig, s_T_target, sc.target_points, px_true, visible);
    } else {
      detail::view<M, false>(cam, 0, s_T_target, sc.target_points, px_true, visible);
    }
    const bool occluded =
        cam.occluded_point >= 0 && t >= cam.occlusion_from && t < cam.occlusion_to;
    if (occluded) {  // hidden in every camera: not visible, so no tracking error either
      constexpr int kPer = ServoT::kStereo ? 2 : 1;
      for (int j = 0; j < kPer; ++j)
        if (kPer * cam.occluded_point + j < M / 2) visible[kPer * cam.occluded_point + j] = false;
    }
    if (t + 1e-12 >= next_frame && cam.drop_probability > 0 &&
        unit(frame_gen) < cam.drop_probability) {  // a frame lost whole
      ++m.dropped_frames;
      next_frame += 1.0 / cam.frame_rate;
    } else if (t + 1e-12 >= next_frame) {  // a camera frame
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
          delivered[i] = found[i] && !(occluded && !visible[i]) && std::isfinite(px(2 * i)) &&
                         std::isfinite(px(2 * i + 1));
          if (!delivered[i]) px.template segment<2>(2 * i).setZero();  // carries no measurement
        }
      } else {
        if (cam.noise_px > 0)
          for (int i = 0; i < M; ++i) px(i) += noise(gen);
        if (cam.quantize) px = px.array().round().matrix();
      }
      const double delay =
          cam.latency + (cam.latency_jitter > 0 ? cam.latency_jitter * unit(frame_gen) : 0.0);
      pending.push_back({t, t + delay, detail::to_normalized<M>(cam, px), delivered, w_T_s});
      if (std::count(delivered.begin(), delivered.end(), false) > 0) ++m.lost_point_frames;
      next_frame += 1.0 / cam.frame_rate;
    }
    while (!pending.empty() && pending.front().release <= t + 1e-12) {
      const Frame& frame = pending.front();
      servo.observe(frame.t_capture, frame.s, frame.valid);
      newest_capture = frame.t_capture;
      if constexpr (detail::kChecksPose<ServoT>) {
        const bool dwell = t >= sc.duration - sc.grasp_dwell_s - 1e-9;  // the pose check's
        const bool speed = unseen_check && frame.t_capture >= sc.feature_start_s;
        if (dwell || speed) {
          const auto po = detail::pose_offset(servo, frame.s, frame.valid);
          if (po.status == Status::ok && dwell) {
            pose_sum_mm += po.goal_T_sensor.translation() * 1000;
            pose_cov_sum += po.translation_covariance * 1e6;
            pose_residual_sq += po.residual_sq;
            pose_dof += po.residual_dof;
            ++pose_frames;
          }
          // The grasp pose's place in the base: the fit, placed by the sensor's pose at capture.
          if (po.status == Status::ok && unseen_check)
            seen_speed.add(
                frame.t_capture,
                (frame.w_T_s * po.goal_T_sensor.inverse(Eigen::Isometry)).translation() * 1000);
        }
      }
      pending.pop_front();
    }
    Twist<double> v;
    const Status st = servo.update(t, v);
    last_status = st;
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
      double track = 0, sq = 0, track_norm = 0;
      int used = 0;
      for (int i = 0; i < M / (2 * kPer); ++i) {
        bool in = true;
        for (int j = 0; j < kPer; ++j)
          in = in && visible[kPer * i + j] && !servo.predictor().lost(kPer * i + j);
        if (!in) continue;
        const auto d = (predicted_px - px_true).template segment<2 * kPer>(2 * kPer * i);
        track = std::max(track, d.cwiseAbs().maxCoeff());
        for (int j = 0; j < kPer; ++j)
          track_norm = std::max(track_norm, d.template segment<2>(2 * j).norm());
        sq += d.squaredNorm();
        used += kPer;
      }
      if (t >= sc.tracking_start_s && used > 0) track_samples.push_back(track_norm);
      last_servo_error_px = (predicted_px - desired_px).cwiseAbs().maxCoeff();
      m.max_tracking_error_px = std::max(m.max_tracking_error_px, track);
      if (t >= sc.tracking_start_s)
        m.max_tracking_error_after_start_px = std::max(m.max_tracking_error_after_start_px, track);
      if (used > 0) {
        sq_sum += sq / used;
        ++tracked;
      }
      const double err = (px_true - desired_px).cwiseAbs().maxCoeff();
      if (t >= sc.feature_start_s && target_velocity.norm() > 1e-3) {
        double fe = 0;
        for (int i = 0; i < M / 2; ++i)
          fe = std::max(fe, (px_true - desired_px).template segment<2>(2 * i).norm());
        feature_samples.push_back(fe);
      }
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
    const Pose<double> t_T_s = s_T_target.inverse(Eigen::Isometry);
    const double grasp_mm = (t_T_s.translation() - sc.target_T_grasp.translation()).norm() * 1000;
    const double grasp_deg =
        detail::angle_deg(sc.target_T_grasp.linear().transpose() * t_T_s.linear());
    m.grasp_error_mm = grasp_mm;
    m.final_angle_deg = grasp_deg;
    if (grasp_mm < sc.grasp_tolerance_mm && !std::isfinite(m.grasp_time_s)) m.grasp_time_s = t;
    if (!m.caught) {
      if (grasp_mm < sc.grasp_tolerance_mm && grasp_deg < sc.grasp_tolerance_deg) {
        if (!std::isfinite(dwell_since)) dwell_since = t;
        if (t - dwell_since >= sc.grasp_dwell_s - 1e-9) {
          m.caught = true;
          m.catch_time_s = t;
          m.catch_error_mm = grasp_mm;
          m.catch_error_deg = grasp_deg;
        }
      } else {
        dwell_since = INFINITY;
      }
    }
    (void)arm_model.twist_limits.limit(v, last_twist, dt);
    last_twist = v;
    if (t >= sc.duration * 2 / 3) {
      m.steady_twist += v;
      ++steady_cycles;
    }
    Joints qd_cmd;
    (void)robot::twist_to_joints(arm, q, arm_model.flange_T_sensor, v, arm_model.dls, qd_cmd);
    Joints qd_out;
    const bool limited = limits.limit(q, qd_cmd, qd, dt, qd_out) != Status::ok;
    if (limited) ++m.limit_events;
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
                        static_cast<int>(std::count(visible.begin(), visible.end(), true)),
                        grasp_mm, grasp_deg, limited});
    }
  }
  m.rms_tracking_error_px = tracked ? std::sqrt(sq_sum / tracked) : 0;
  if (steady_cycles > 0) m.steady_twist /= static_cast<double>(steady_cycles);
  m.settling_time_s = settled_since;
  m.grasped = m.grasp_error_mm < sc.grasp_tolerance_mm;
  if (!m.caught) {
    m.catch_error_mm = m.grasp_error_mm;
    m.catch_error_deg = m.final_angle_deg;
  }
  m.track_p50_px = detail::quantile(track_samples, 0.50);
  m.track_p95_px = detail::quantile(track_samples, 0.95);
  m.track_max_px = detail::quantile(track_samples, 1.0);
  m.feature_p50_px = detail::quantile(feature_samples, 0.50);
  m.feature_p95_px = detail::quantile(feature_samples, 0.95);
  m.feature_max_px = detail::quantile(feature_samples, 1.0);
  if (pose_frames > 0) {
    m.pose_offset_mm = pose_sum_mm.norm() / pose_frames;
    m.pose_offset_sd_mm =
        detail::mean_offset_sd(pose_cov_sum, pose_residual_sq, pose_dof, pose_frames);
  }
  m.newest_frame_outliers = detail::refused_points(servo);  // of the last frame observed
  m.unseen_s = std::isfinite(newest_capture) ? sc.duration - newest_capture : sc.duration;
  if (pose_frames > 0 && unseen_check)  // a turn back at the fastest speed seen
    m.unseen_motion_mm =
        seen_speed.measured() ? (seen_speed.now() + seen_speed.max()) * m.unseen_s : INFINITY;
  const double pose_bound_mm = m.pose_offset_mm + sc.pose_check_sigmas * m.pose_offset_sd_mm;
  m.final_status = last_status;
  if (last_status == Status::ok &&
      (last_servo_error_px > sc.converged_px || pose_bound_mm > sc.pose_check_mm ||
       pose_bound_mm + m.unseen_motion_mm > sc.miss_mm || m.newest_frame_outliers > 0))
    m.final_status = Status::not_converged;
  return m;
}

}  // namespace parallax::sim
