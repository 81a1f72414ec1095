/// @file
/// The servo classes of the Python module: `MonoServoN` (N points seen by one camera at a fixed
/// depth Z, thesis eq 2.21) and `StereoServoN` (N points seen by a calibrated stereo rig, depth by
/// triangulation, thesis eqs 2.47–2.50, 2.78–2.82) and `StereoPoint3DServoN` (the N points
/// triangulated, s = P in the sensor frame), for N = 3 … 8. Each of the units
/// servo_mono_*.cpp and servo_stereo_*.cpp registers three of them, so that no unit costs more to
/// compile than the heaviest program (docs/performance.md). The tracking servos (4 points, a
/// constant-velocity Kalman filter per image point, two laws) are in servo_tracking_*.cpp, one
/// per unit.
#pragma once

#include <initializer_list>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "parallax/camera/stereo_rig.hpp"
#include "parallax/predict/kalman.hpp"
#include "parallax/servo/stereo_point_3d.hpp"
#include "servo_common.hpp"

namespace parallax::python {

/// The feature keywords of a mono servo: `depth`, the fixed Z [m] of every point.
constexpr std::initializer_list<const char*> kMonoKeys = {"depth"};
template <class Config>
void configure_mono(Config& c, const py::kwargs& rest) {
  if (rest.contains("depth")) c.depth.z = rest["depth"].cast<double>();
}

/// The feature keywords of a stereo servo: `rig` (required), `min_depth`, `max_residual`.
constexpr std::initializer_list<const char*> kStereoKeys = {"rig", "min_depth", "max_residual"};
template <class Config>
void configure_stereo(Config& c, const py::kwargs& rest) {
  if (!rest.contains("rig")) throw py::type_error("parallax: a stereo servo needs rig=");
  c.features.rig = rest["rig"].cast<StereoRig<double>>();
  if (rest.contains("min_depth")) c.depth.min_depth = rest["min_depth"].cast<double>();
  if (rest.contains("max_residual")) c.depth.max_residual = rest["max_residual"].cast<double>();
}

template <int N>
void bind_mono(py::module_& m) {
  using ServoT = servo::Servo<servo::MonoPoints<double, N>, depth::Fixed>;
  const std::string name = "MonoServo" + std::to_string(N);
  bind_servo<ServoT>(m, name.c_str(),
                     "A servo on mono image points (default policies); keyword 'depth': the "
                     "fixed Z [m] of every point (default 1).",
                     [](typename ServoT::Config& c, const py::kwargs& rest) {
                       refuse_unknown(rest, kMonoKeys);
                       configure_mono(c, rest);
                     });
}

template <int N>
void bind_stereo(py::module_& m) {
  using ServoT = servo::Servo<servo::StereoPoints<double, N>, depth::Triangulated>;
  const std::string name = "StereoServo" + std::to_string(N);
  bind_servo<ServoT>(
      m, name.c_str(),
      "A servo on stereo image points (default policies); keywords 'rig' (StereoRig, required), "
      "'min_depth' [m] (0.01) and 'max_residual' (0.05) of the triangulation.",
      [](typename ServoT::Config& c, const py::kwargs& rest) {
        refuse_unknown(rest, kStereoKeys);
        configure_stereo(c, rest);
      });
}

template <int N>
void bind_stereo_3d(py::module_& m) {
  using ServoT = servo::Servo<servo::StereoPoints3D<double, N>, depth::Triangulated>;
  const std::string name = "StereoPoint3DServo" + std::to_string(N);
  bind_servo<ServoT>(
      m, name.c_str(),
      "A servo on N points triangulated by a calibrated stereo rig, s = P = (X, Y, Z) [m] per "
      "point in the sensor frame, L = [-I [P]x] (the 3-D point feature; default policies). "
      "observe() takes the stereo image points, (x_l, y_l, x_r, y_r) normalized per point. "
      "Keywords as StereoServoN: 'rig' (required), 'min_depth', 'max_residual'.",
      [](typename ServoT::Config& c, const py::kwargs& rest) {
        refuse_unknown(rest, kStereoKeys);
        configure_stereo(c, rest);
      });
}

/// The predictor of the tracking servos: a constant-velocity Kalman filter per image point
/// (predict::Bank), with the ego-motion input; from the keywords `acceleration` (its white
/// acceleration σ [normalized units/s²]), `measurement_sigma`, `initial_variance`,
/// `max_missing_frames`, `ego_motion` and `integrate_ego_motion`.
using TrackingBank = predict::Bank<predict::KalmanFilter<predict::ConstantVelocity<double>>>;

template <class Config>
void configure_tracking(Config& c, const py::kwargs& rest) {
  c.predictor.model = predict::ConstantVelocity<double>(
      rest.contains("acceleration") ? rest["acceleration"].cast<double>() : 0.05);
  if (rest.contains("measurement_sigma"))
    c.predictor.config.measurement_sigma = rest["measurement_sigma"].cast<double>();
  else
    c.predictor.config.measurement_sigma = 0.005;  // ≈ 4 px at f = 800 px
  if (rest.contains("initial_variance"))
    c.predictor.config.initial_variance = rest["initial_variance"].cast<double>();
  else
    c.predictor.config.initial_variance = 1e-4;
  if (rest.contains("max_missing_frames"))
    c.predictor.max_missing_frames = rest["max_missing_frames"].cast<int>();
  if (rest.contains("ego_motion")) c.predictor.ego_motion = rest["ego_motion"].cast<bool>();
  if (rest.contains("integrate_ego_motion"))
    c.integrate_ego_motion = rest["integrate_ego_motion"].cast<bool>();
  c.predictor.config.validate();
}

constexpr std::initializer_list<const char*> kTrackingKeys = {
    "acceleration", "measurement_sigma",    "initial_variance", "max_missing_frames",
    "ego_motion",   "integrate_ego_motion", "integral_gain",    "max_integral"};

/// The law's own keywords: the integral law's `integral_gain` and `max_integral`.
template <class Law>
void configure_law(Law& law, const py::kwargs& rest) {
  if constexpr (std::is_same_v<Law, control::ProportionalIntegral>) {
    if (rest.contains("integral_gain")) law.integral_gain = rest["integral_gain"].cast<double>();
    if (rest.contains("max_integral")) law.max_integral = rest["max_integral"].cast<double>();
  } else if (rest.contains("integral_gain") || rest.contains("max_integral")) {
    throw py::type_error("parallax: integral_gain and max_integral are the integral law's");
  }
}

template <class Law>
void bind_mono_tracking(py::module_& m, const char* name, const char* doc) {
  using ServoT = servo::Servo<servo::MonoPoints<double, 4>, depth::Fixed, interaction::Current,
                              TrackingBank, Law>;
  bind_servo<ServoT>(m, name, doc, [](typename ServoT::Config& c, const py::kwargs& rest) {
    std::vector<const char*> keys(kTrackingKeys);
    keys.insert(keys.end(), kMonoKeys);
    refuse_unknown(rest, keys);
    configure_mono(c, rest);
    configure_tracking(c, rest);
    configure_law(c.law, rest);
  });
}

template <class Law>
void bind_stereo_tracking(py::module_& m, const char* name, const char* doc) {
  using ServoT = servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated,
                              interaction::Current, TrackingBank, Law>;
  bind_servo<ServoT>(m, name, doc, [](typename ServoT::Config& c, const py::kwargs& rest) {
    std::vector<const char*> keys(kTrackingKeys);
    keys.insert(keys.end(), kStereoKeys);
    refuse_unknown(rest, keys);
    configure_stereo(c, rest);
    configure_tracking(c, rest);
    configure_law(c.law, rest);
  });
}

}  // namespace parallax::python
