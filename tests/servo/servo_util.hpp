// A kinematic closed loop for the servo tests: the sensor frame moves exactly by the commanded
// twist (twist exponential), the target's points are fixed in the world.
#pragma once

#include "parallax/core/twist.hpp"
#include "parallax/servo/servo.hpp"
#include "test_util.hpp"

namespace ptest {

/// A 10 cm square target in the world, z = 0 plane, seen from above.
inline parallax::Points<double, 4> square_target() {
  parallax::Points<double, 4> p;
  p << -0.05, 0.05, 0.05, -0.05,  //
      -0.05, -0.05, 0.05, 0.05,   //
      0, 0, 0, 0;
  return p;
}

/// world_T_sensor looking down at the target from `height` [m], with a yaw and an offset.
inline parallax::Pose<double> view(double height, double yaw, double dx, double dy,
                                   double tilt = 0) {
  parallax::Pose<double> p = parallax::Pose<double>::Identity();
  p.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(M_PI + tilt, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  p.translation() = Eigen::Vector3d(dx, dy, height);
  return p;
}

inline Eigen::Matrix<double, 8, 1> mono_features(const parallax::Pose<double>& w_T_s,
                                                 const parallax::Points<double, 4>& pts) {
  Eigen::Matrix<double, 8, 1> s;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = w_T_s.inverse() * Eigen::Vector3d(pts.col(i));
    s.segment<2>(2 * i) = p.head<2>() / p.z();
  }
  return s;
}

inline Eigen::Matrix<double, 16, 1> stereo_features(const parallax::StereoRig<double>& rig,
                                                    const parallax::Pose<double>& w_T_s,
                                                    const parallax::Points<double, 4>& pts) {
  const parallax::Points<double, 4> p_s = w_T_s.inverse() * pts;
  Eigen::Matrix<double, 16, 1> s;
  rig.project(p_s, s);
  return s;
}

}  // namespace ptest
