/// @file
/// Part of the thesis application (apps/thesis/, not installed): the thesis's own scene,
/// 4 points, `double`, the DENSO arm and closed lists of its predictors and laws live here,
/// beside the programs that use them, not in the library.
/// The thesis's simulated experiments (§4.2) as closed-loop scenarios: §4.2.1, a fixed target
/// servoed from the initial to the desired pixels of the thesis with a mono camera, a parallel
/// rig and a verged rig; §4.2.2, the same start with a target moving on a sinusoid at 2 cm/s
/// and the grasp pixels of the thesis. The thesis gives pixels only; the poses come from
/// fitting a square target to them (`fit_pose`), which reproduces the thesis's pixels to
/// < 0.4 px: they are exact projections of a square (docs/simulation.md). Not on the control path.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "parallax/interaction/point.hpp"
#include "parallax/sim/closed_loop.hpp"

namespace parallax::thesis {

// The thesis application speaks the simulator's vocabulary (Scenario, CameraModel, ArmModel,
// Metrics, …): an application namespace, not the library's.
using namespace parallax::sim;

/// The three sensors compared in thesis §4.2.
enum class Camera { mono, parallel, verged };

/// The two named settings of every run (docs/simulation.md, "Two settings"):
/// `thesis`, the thesis's filters, gains, depth and baselines as it writes them; `parallax`,
/// ours (ego-motion input, tuned noises, Z*, …). Both on the same scene and grasp pose.
enum class Setting { thesis, parallax };

inline const char* to_string(Setting s) { return s == Setting::thesis ? "thesis" : "parallax"; }

inline const char* to_string(Camera c) {
  switch (c) {
    case Camera::mono:
      return "mono";
    case Camera::parallel:
      return "parallel";
    case Camera::verged:
      return "verged";
  }
  return "?";
}

/// Pixel sets of thesis §4.2: columns p1…p4 (top-left, top-right, bottom-left, bottom-right).
struct ThesisPixels {
  static Eigen::Matrix<double, 2, 4> initial() {  ///< s(t = 0), §4.2.1 (and §4.2.2's start)
    return (Eigen::Matrix<double, 2, 4>() << 382, 641, 382, 641, 382, 382, 642, 642).finished();
  }
  static Eigen::Matrix<double, 2, 4> fixed_desired() {  ///< s*, §4.2.1
    return (Eigen::Matrix<double, 2, 4>() << 517, 848, 578, 941, 532, 463, 867, 818).finished();
  }
  static Eigen::Matrix<double, 2, 4> grasp_desired() {  ///< s*, §4.2.2
    return (Eigen::Matrix<double, 2, 4>() << 134, 936, 134, 936, 143, 58, 881, 966).finished();
  }
};

/// Everything of §4.2 the thesis leaves open, with the values chosen here (docs/simulation.md
/// says why each). The defaults are the `parallax` setting; `setup_for(Setting::thesis)`
/// changes what the thesis states.
struct ThesisSetup {
  double target_side = 0.05;  ///< square target [m]
  /// b [m] of both rigs in the fixed-target task: the thesis's §4.2.1 stereo rig ("b is
  /// chosen to be 11 cm"); it names no vergence there, so the verged rig of that task is ours.
  double fixed_baseline = 0.11;
  /// b [m] of both rigs in the moving-target task: §4.2.2's parallel rig (8 cm), and its
  /// tilted rig, "the same stereo visual servoing system" with the cameras turned 30°.
  double moving_baseline = 0.08;
  double verged_angle = 30 * M_PI / 180;  ///< each camera toward the other [rad], §4.2.2
  /// The mono servo's constant depth [m]; ≤ 0 means Z*, the depth at the grasp pose. The
  /// thesis used 1 m (§4.2.1) for a scene whose scale it does not give; with this target
  /// that is 7–20 × too far (docs/simulation.md).
  double mono_depth = 0;
  /// The predictors' ego-motion input L̂·v of the executed twist (ours); the thesis's filters
  /// have none (false).
  bool ego_motion = true;
  double view_margin_px =
      20;  ///< §4.2.1: the grasp pose keeps every point this far inside every image [px]
  double moving_view_margin_px = 100;  ///< §4.2.2: the same, with room for the tracking lag [px]
  double fixed_gain = 0.4;   ///< λ, §4.2.1 (erratum 4: the thesis's −0.4 is λ = +0.4)
  double moving_gain = 3.0;  ///< λ, §4.2.2
  /// μ_I [1/s², on Σ e Δt]. The thesis's 0.5 (§4.2.2) multiplies a sum over samples of a
  /// period it does not give; 2 is the per-second value chosen here (docs/simulation.md).
  double integral_gain = 2.0;
  double target_speed = 0.02;         ///< [m/s], §4.2.2
  double fixed_converged_px = 5;      ///< §4.2.1 convergence: max feature error below this [px]
  double moving_converged_px = 5;     ///< §4.2.2: the same [px]
  double sinusoid_amplitude = 0.01;   ///< [m] (not in the thesis)
  double sinusoid_wavelength = 0.10;  ///< [m] (not in the thesis)
  double fixed_duration = 20;         ///< [s]
  double moving_duration = 15;        ///< [s]
  double control_rate = 1000;         ///< [Hz]
  double tracking_start_s = 0.5;      ///< start of the "after start-up" tracking window [s]
  /// The servo's `stale_timeout` [s]: features older than this stop it (its default, 0.25 s).
  double stale_timeout = 0.25;
  /// The servo's `integrate_ego_motion` (latency compensation by the executed motion).
  bool integrate_ego_motion = false;
  /// The servo's `prefer_measured_points` (a predicted point left out while 3 are measured).
  bool prefer_measured_points = false;
  /// μ of the servo's constant-damping pseudo-inverse, pinv::DampedLeastSquares (in the units
  /// of L̂'s singular values: normalized image coordinates per m and per rad).
  double damping = 0.01;
};

/// Which rig a task uses.
enum class Task { fixed, moving };

namespace detail {

/// RMS reprojection residual [px] of `target` at `c_T_t` against normalized `wanted`;
/// +inf if a point is not in front.
template <int N>
double residual_px(const PinholeCamera<double>& camera, const Points<double, N>& target,
                   const Eigen::Matrix<double, 2 * N, 1>& wanted, const Pose<double>& c_T_t) {
  double sq = 0;
  for (int i = 0; i < N; ++i) {
    const Vec3<double> p = c_T_t * Vec3<double>(target.col(i));
    if (!(p.z() > 1e-6)) return INFINITY;
    sq += (p.template head<2>() / p.z() - wanted.template segment<2>(2 * i)).squaredNorm();
  }
  return camera.fx * std::sqrt(sq / N);
}

}  // namespace detail

/// A pose fitted to pixels.
struct PoseFit {
  Pose<double> camera_T_target = Pose<double>::Identity();
  double rms_px = INFINITY;  ///< residual of the fit
  Status status = Status::not_converged;
};

/// The pose of a planar (or any) N-point target whose projection by `camera` best matches
/// `px` (a 2 × N matrix of pixels), by Gauss–Newton on SE(3) (virtual visual servoing: the
/// point interaction matrix eq 2.21 is the Jacobian of the projection w.r.t. the camera twist).
/// Starts at `guess` (the target in front of the camera); status ok when the residual stops
/// falling below 1e-9 px and every point stays in front.
template <int N>
PoseFit fit_pose(const PinholeCamera<double>& camera, const Points<double, N>& target,
                 const Eigen::Matrix<double, 2, N>& px, const Pose<double>& guess) {
  Eigen::Matrix<double, 2 * N, 1> wanted;
  for (int i = 0; i < N; ++i)
    wanted.template segment<2>(2 * i) = camera.to_normalized(Vec2<double>(px.col(i)));
  PoseFit fit;
  fit.camera_T_target = guess;
  double last = INFINITY;
  for (int iter = 0; iter < 500; ++iter) {
    Eigen::Matrix<double, 2 * N, 1> s;
    Eigen::Matrix<double, 2 * N, 6> l;
    for (int i = 0; i < N; ++i) {
      const Vec3<double> p = fit.camera_T_target * Vec3<double>(target.col(i));
      if (!(p.z() > 1e-6)) {
        fit.status = Status::behind_camera;
        return fit;
      }
      s.template segment<2>(2 * i) = p.template head<2>() / p.z();
      Eigen::Matrix<double, 2, 6> li;
      (void)point_interaction(s(2 * i), s(2 * i + 1), p.z(), li);
      l.template block<2, 6>(2 * i, 0) = li;
    }
    const Eigen::Matrix<double, 2 * N, 1> r = s - wanted;
    fit.rms_px = camera.fx * std::sqrt(r.squaredNorm() / N);
    if (last - fit.rms_px < 1e-9 && iter > 3) {
      fit.status = Status::ok;
      return fit;
    }
    last = fit.rms_px;
    // The camera moving with twist v changes s by L v; the step that cancels r is v = −L⁺ r.
    // Halved until the residual falls and every point stays in front (a full step from far
    // off can jump behind the camera).
    // L⁺ by the library's default policy (exact for this full-rank fit): Eigen's
    // CompleteOrthogonalDecomposition here cost every unit including this header ~10 s of
    // compile time.
    Eigen::Matrix<double, 6, 2 * N> l_pinv;
    (void)pinv::Guarded().compute(l, l_pinv);
    const Twist<double> v = -(l_pinv * r);
    for (double step = 1.0; step > 1e-3; step /= 2) {
      const Pose<double> next = twist_exp(v, step).inverse(Eigen::Isometry) * fit.camera_T_target;
      if (detail::residual_px(camera, target, wanted, next) < fit.rms_px || step < 2e-3) {
        fit.camera_T_target = next;
        break;
      }
    }
  }
  return fit;
}

/// The square target of side `side` [m], centred on its frame's origin in its z = 0 plane,
/// corners in the thesis's order p1…p4.
inline Points<double, 4> square_target(double side) {
  if (!(side > 0 && std::isfinite(side)))
    throw std::invalid_argument("parallax::sim::square_target: side must be finite and > 0 [m]");
  const double h = side / 2;
  Points<double, 4> p;
  p << -h, h, -h, h, -h, -h, h, h, 0, 0, 0, 0;
  return p;
}

/// The rig of one sensor in `task` (the mono camera has none; a parallel rig is returned for
/// it unused).
inline StereoRig<double> rig_for(Camera c, const ThesisSetup& setup, Task task = Task::moving) {
  const double b = task == Task::fixed ? setup.fixed_baseline : setup.moving_baseline;
  if (c == Camera::verged) return StereoRig<double>::verged(b, setup.verged_angle);
  return StereoRig<double>::parallel(b);
}

/// Smallest margin [px] by which the target's points lie inside every image of sensor `c`
/// (its rig in `task`) at `sensor_T_target` (negative: some point is out, or behind a camera).
inline double view_margin(Camera c, const ThesisSetup& setup, Task task, const CameraModel& cam,
                          const Pose<double>& sensor_T_target, const Points<double, 4>& pts) {
  const StereoRig<double> rig = rig_for(c, setup, task);
  double margin = INFINITY;
  for (int i = 0; i < 4; ++i) {
    const Vec3<double> p = sensor_T_target * Vec3<double>(pts.col(i));
    const Vec3<double> in_cameras[2] = {c == Camera::mono ? p : rig.left_T_sensor * p,
                                        c == Camera::mono ? p : rig.right_T_sensor * p};
    for (int k = 0; k < (c == Camera::mono ? 1 : 2); ++k) {
      const Projection<double> pr = cam.camera.project(in_cameras[k]);
      if (pr.status != Status::ok && pr.status != Status::outside_image) return -INFINITY;
      margin = std::min({margin, pr.uv.x(), pr.uv.y(), cam.camera.width - 1 - pr.uv.x(),
                         cam.camera.height - 1 - pr.uv.y()});
    }
  }
  return margin;
}

/// The grasp pose of `task`, one for every sensor: where the thesis's desired
/// pixels put the mono camera, moved back along its optical axis (in 5 mm steps) until every
/// point is at least `margin_px` inside every image of every sensor (mono, parallel and
/// verged rigs of `task`). Returns the target in the sensor frame; `backoff` [m] says how far
/// it moved. Throws if no such pose within 1 m.
inline Pose<double> grasp_pose(Task task, const ThesisSetup& setup, const CameraModel& cam,
                               const Eigen::Matrix<double, 2, 4>& desired_px, double margin_px,
                               double* backoff = nullptr) {
  const Points<double, 4> pts = square_target(setup.target_side);
  Pose<double> guess = Pose<double>::Identity();
  guess.translation() = Vec3<double>(0, 0, 3 * setup.target_side);
  const PoseFit fit = fit_pose<4>(cam.camera, pts, desired_px, guess);
  if (fit.status != Status::ok || fit.rms_px > 1.0)
    throw std::invalid_argument(
        "parallax::sim::grasp_pose: the desired pixels are not the view of a square");
  for (int k = 0; k <= 200; ++k) {
    Pose<double> s_T_t = fit.camera_T_target;
    s_T_t.translation().z() += 0.005 * k;
    bool seen = true;
    for (Camera c : {Camera::mono, Camera::parallel, Camera::verged})
      seen = seen && view_margin(c, setup, task, cam, s_T_t, pts) >= margin_px;
    if (seen) {
      if (backoff) *backoff = 0.005 * k;
      return s_T_t;
    }
  }
  throw std::invalid_argument(
      "parallax::sim::grasp_pose: no pose within 1 m behind the desired one lets every sensor "
      "see the whole target");
}

/// Thesis §4.2.1 (fixed target) for sensor `c`: the target starts where the thesis's initial
/// pixels put it (the same for every sensor: the sensor frame is the mono camera's frame) and
/// the grasp pose is `grasp_pose(Task::fixed, …, fixed_desired)`, the same for every sensor.
inline Scenario thesis_fixed_scenario(Camera c, const ThesisSetup& setup = {},
                                      const CameraModel& cam = {}) {
  Scenario sc;
  sc.target_points = square_target(setup.target_side);
  Pose<double> guess = Pose<double>::Identity();
  guess.translation() = Vec3<double>(0, 0, 3 * setup.target_side);
  const PoseFit start = fit_pose<4>(cam.camera, sc.target_points, ThesisPixels::initial(), guess);
  if (start.status != Status::ok)
    throw std::logic_error("parallax::sim::thesis_fixed_scenario: no pose fits the initial pixels");
  sc.sensor_T_target0 = start.camera_T_target;
  if (view_margin(c, setup, Task::fixed, cam, sc.sensor_T_target0, sc.target_points) < 0)
    throw std::invalid_argument(std::string("parallax::sim::thesis_fixed_scenario: the ") +
                                to_string(c) +
                                " sensor does not see the whole target at the start");
  sc.target_T_grasp =
      grasp_pose(Task::fixed, setup, cam, ThesisPixels::fixed_desired(), setup.view_margin_px)
          .inverse(Eigen::Isometry);
  sc.duration = setup.fixed_duration;
  sc.tracking_start_s = setup.tracking_start_s;
  sc.control_rate = setup.control_rate;
  sc.converged_px = setup.fixed_converged_px;
  return sc;
}

/// Thesis §4.2.2 (moving target) for sensor `c`: the §4.2.1 start, the target on a sinusoid at
/// `setup.target_speed` in the plane facing the sensor at t = 0 (along the sensor's x axis,
/// waving along its y axis), and the grasp pose from the thesis's grasp pixels (the same for
/// every sensor).
inline Scenario thesis_moving_scenario(Camera c, const ThesisSetup& setup = {},
                                       const CameraModel& cam = {}, const ArmModel& arm = {}) {
  Scenario sc = thesis_fixed_scenario(c, setup, cam);
  if (view_margin(c, setup, Task::moving, cam, sc.sensor_T_target0, sc.target_points) < 0)
    throw std::invalid_argument(std::string("parallax::sim::thesis_moving_scenario: the ") +
                                to_string(c) +
                                " sensor does not see the whole target at the start");
  sc.target_T_grasp = grasp_pose(Task::moving, setup, cam, ThesisPixels::grasp_desired(),
                                 setup.moving_view_margin_px)
                          .inverse(Eigen::Isometry);
  const Mat3<double> w_R_s = (arm.arm.forward(arm.q0) * arm.flange_T_sensor).linear();
  sc.motion = TargetMotion::sinusoid(Vec3<double>::Zero(), setup.target_speed, w_R_s.col(0),
                                     w_R_s.col(1), setup.sinusoid_amplitude,
                                     setup.sinusoid_wavelength, setup.moving_duration + 1);
  sc.duration = setup.moving_duration;
  sc.control_rate = setup.control_rate;
  sc.converged_px = setup.moving_converged_px;
  return sc;
}

}  // namespace parallax::thesis
