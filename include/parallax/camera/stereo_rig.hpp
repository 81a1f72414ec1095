/// @file
/// The geometry of a stereo pair: each camera's pose relative to the sensor frame {S} (the
/// thesis's {C}, middle of the baseline). Parallel and verged (toe-in) rigs as thesis Chapter 2
/// (eqs 2.26–2.29, 2.56–2.63; erratum 9: cameras along x, verged about their own y).
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "parallax/core/types.hpp"

namespace parallax {

/// Extrinsics of a calibrated stereo pair. `left_T_sensor` maps sensor-frame coordinates into
/// the left camera frame (x right, y down, z forward), likewise `right_T_sensor`.
template <class S>
struct StereoRig {
  Pose<S> left_T_sensor = Pose<S>::Identity();
  Pose<S> right_T_sensor = Pose<S>::Identity();

  /// The shortest baseline a rig may have [m]: 1 µm. Below it depth from disparity has no
  /// meaning and b/disparity underflows.
  static constexpr S min_baseline() noexcept { return S(1e-6); }

  /// Parallel rig: cameras at (∓b/2, 0, 0) in {S}, both with the orientation of {S}.
  /// @param baseline b ≥ `min_baseline()` [m]
  static StereoRig parallel(S baseline) { return verged(baseline, S(0), "parallel"); }

  /// Verged (toe-in) rig: cameras at (∓b/2, 0, 0) in {S}, each turned about its own y axis
  /// toward the other by θ, so the left optical axis is (sin θ, 0, cos θ) in {S} (eq 2.59) and
  /// the right one (−sin θ, 0, cos θ) (eq 2.57).
  /// @param baseline b ≥ `min_baseline()` [m]; @param theta θ in (−π/2, π/2) [rad], θ > 0
  /// converging
  static StereoRig verged(S baseline, S theta) { return verged(baseline, theta, "verged"); }

  /// A rig from any two extrinsics; checks that both are finite rigid transforms with distinct
  /// optical centres. Throws `std::invalid_argument` otherwise.
  static StereoRig from_extrinsics(const Pose<S>& left_T_sensor, const Pose<S>& right_T_sensor) {
    StereoRig rig;
    rig.left_T_sensor = left_T_sensor;
    rig.right_T_sensor = right_T_sensor;
    rig.validate();
    return rig;
  }

  /// Throws `std::invalid_argument` unless both poses are finite, their rotations orthonormal
  /// with determinant +1 (to 1e-6 for double, 1e-4 for float), and the centres distinct.
  void validate() const {
    check_pose(left_T_sensor, "left_T_sensor");
    check_pose(right_T_sensor, "right_T_sensor");
    if (!(baseline() >= min_baseline()))
      throw std::invalid_argument(
          "parallax::StereoRig: the two optical centres coincide (baseline must be >= 1e-6 m)");
  }

  /// Optical centre of the left camera in {S} [m].
  Vec3<S> left_center() const { return left_T_sensor.inverse(Eigen::Isometry).translation(); }
  /// Optical centre of the right camera in {S} [m].
  Vec3<S> right_center() const { return right_T_sensor.inverse(Eigen::Isometry).translation(); }
  /// Distance between the optical centres [m].
  S baseline() const { return (right_center() - left_center()).norm(); }

  /// Ideal normalized stereo features `[x_l, y_l, x_r, y_r]` of a point given in {S} [m].
  /// Returns behind_camera (and zeros) unless the point is at depth > `min_depth` [m] in both
  /// cameras; non_finite_input for a NaN or infinite point; invalid_depth when X/Z overflows.
  Status project(const Vec3<S>& p_sensor, Vec4<S>& s, S min_depth = S(1e-6)) const noexcept {
    s.setZero();
    if (!all_finite(p_sensor)) return Status::non_finite_input;
    const Vec3<S> pl = left_T_sensor * p_sensor;
    const Vec3<S> pr = right_T_sensor * p_sensor;
    if (!(pl.z() > min_depth) || !(pr.z() > min_depth)) return Status::behind_camera;
    s << pl.x() / pl.z(), pl.y() / pl.z(), pr.x() / pr.z(), pr.y() / pr.z();
    if (!all_finite(s)) {  // a finite point whose X/Z overflows: depth too small for it
      s.setZero();
      return Status::invalid_depth;
    }
    return Status::ok;
  }

  /// The stacked features `[x_l, y_l, x_r, y_r]` of N points given in {S} (one per column).
  /// On the first point that is not ok the whole vector is zeroed and its status returned.
  template <int N>
  Status project(const Eigen::Matrix<S, 3, N>& p_sensor, Eigen::Matrix<S, 4 * N, 1>& s,
                 S min_depth = S(1e-6)) const noexcept {
    Vec4<S> f;
    for (int i = 0; i < N; ++i) {
      const Status st = project(Vec3<S>(p_sensor.col(i)), f, min_depth);
      if (st != Status::ok) {
        s.setZero();
        return st;
      }
      s.template segment<4>(4 * i) = f;
    }
    return Status::ok;
  }

 private:
  static StereoRig verged(S baseline, S theta, const char* name) {
    if (!(is_finite(baseline) && baseline >= min_baseline())) {
      std::ostringstream m;
      m << "parallax::StereoRig::" << name << ": baseline must be finite and >= 1e-6 [m], got "
        << baseline;
      throw std::invalid_argument(m.str());
    }
    const S half_pi = S(1.57079632679489661923);
    if (!(is_finite(theta) && std::abs(theta) < half_pi)) {
      std::ostringstream m;
      m << "parallax::StereoRig::" << name
        << ": theta must be finite and in (-pi/2, pi/2) [rad], got " << theta;
      throw std::invalid_argument(m.str());
    }
    Pose<S> sensor_T_left = Pose<S>::Identity();
    sensor_T_left.linear() = Eigen::AngleAxis<S>(theta, Vec3<S>::UnitY()).toRotationMatrix();
    sensor_T_left.translation() = Vec3<S>(-baseline / S(2), S(0), S(0));
    Pose<S> sensor_T_right = Pose<S>::Identity();
    sensor_T_right.linear() = Eigen::AngleAxis<S>(-theta, Vec3<S>::UnitY()).toRotationMatrix();
    sensor_T_right.translation() = Vec3<S>(baseline / S(2), S(0), S(0));
    StereoRig rig;
    rig.left_T_sensor = sensor_T_left.inverse(Eigen::Isometry);
    rig.right_T_sensor = sensor_T_right.inverse(Eigen::Isometry);
    return rig;
  }

  static void check_pose(const Pose<S>& p, const char* name) {
    const S tol = sizeof(S) >= sizeof(double) ? S(1e-6) : S(1e-4);
    if (!all_finite(p.matrix()))
      throw std::invalid_argument(std::string("parallax::StereoRig: ") + name + " must be finite");
    const Mat3<S> r = p.linear();
    if (!((r.transpose() * r - Mat3<S>::Identity()).cwiseAbs().maxCoeff() < tol) ||
        !(std::abs(r.determinant() - S(1)) < tol))
      throw std::invalid_argument(std::string("parallax::StereoRig: ") + name +
                                  " must have an orthonormal rotation with determinant +1");
  }
};

}  // namespace parallax
