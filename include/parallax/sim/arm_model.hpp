/// @file
/// The simulated arm of the closed loop: any chain with a compile-time joint count, its
/// hand–eye pose, start, acceleration limits, the joint mapping's damping and the twist
/// limits; and the thesis's DENSO VP-6242.
#pragma once

#include "parallax/control/limits.hpp"
#include "parallax/core/pinv.hpp"
#include "parallax/robot/denso_vp6242.hpp"

namespace parallax::sim {

using Joints6 = Eigen::Matrix<double, 6, 1>;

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

}  // namespace parallax::sim
