/// @file
/// The joint-space servo (thesis eqs 2.23–2.25) and the alternative of mapping the sensor
/// twist through the robot Jacobian by damped least squares.
#pragma once

#include "parallax/core/pinv.hpp"
#include "parallax/core/twist.hpp"
#include "parallax/robot/serial_chain.hpp"

namespace parallax::robot {

/// Any chain with N joints known at compile time works here: `SerialChain<S, N>`,
/// or a URDF's `FixedUrdfChain<N>` (robot/urdf.hpp). What it needs: `Scalar`, `kJoints`,
/// `Joints`, `jacobian_flange(q)` (6 × N, in the flange or tip frame) and `within_limits(q)`.

/// The total Jacobian J_T = L · V(sensor ← flange) · J_flange(q) (eq 2.24), with
/// V(sensor ← flange) = velocity_twist(sensor_T_flange): ṡ = J_T q̇ (eq 2.23).
template <class S, int M, class Chain, int N = Chain::kJoints>
Eigen::Matrix<S, M, N> total_jacobian(const Eigen::Matrix<S, M, 6>& interaction, const Chain& robot,
                                      const Eigen::Matrix<S, N, 1>& q,
                                      const Pose<S>& flange_T_sensor) noexcept {
  static_assert(N == Chain::kJoints,
                "parallax::robot::total_jacobian: q must have the chain's joint count");
  const Mat6<S> s_V_f = velocity_twist(Pose<S>(flange_T_sensor.inverse(Eigen::Isometry)));
  const Eigen::Matrix<S, 6, N> jf = robot.jacobian_flange(q);
  Eigen::Matrix<S, 6, N> vj;
  vj.noalias() = s_V_f * jf;
  Eigen::Matrix<S, M, N> jt;
  jt.noalias() = interaction * vj;
  return jt;
}

/// q̇ = −κ J_T⁺ e (eq 2.25), κ > 0. Returns the pseudo-inverse's status; q̇ is zero unless it
/// is usable (ok, or a damped degenerate result) and finite. A q outside the robot's position
/// limits gives invalid_argument and q̇ = 0 (the chain's kinematics are not the
/// robot's there, e.g. q = 1e300).
template <class S, int M, class Chain, class Pinv, int N = Chain::kJoints>
Status joint_space_law(const Eigen::Matrix<S, M, 6>& interaction,
                       const Eigen::Matrix<S, M, 1>& error, const Chain& robot,
                       const Eigen::Matrix<S, N, 1>& q, const Pose<S>& flange_T_sensor, S kappa,
                       const Pinv& pinv, Eigen::Matrix<S, N, 1>& qdot) noexcept {
  static_assert(N == Chain::kJoints,
                "parallax::robot::joint_space_law: q must have the chain's joint count");
  qdot.setZero();
  if (!all_finite(error) || !all_finite(q) || !is_finite(kappa)) return Status::non_finite_input;
  if (!(kappa > S(0)) || !robot.within_limits(q)) return Status::invalid_argument;
  const Eigen::Matrix<S, M, N> jt = total_jacobian(interaction, robot, q, flange_T_sensor);
  Eigen::Matrix<S, N, M> jt_pinv;
  const pinv::Info<S> info = pinv.compute(jt, jt_pinv);
  if (info.status == Status::non_finite_input ||
      (info.status == Status::degenerate && !(info.damping > S(0))))
    return info.status == Status::ok ? Status::degenerate : info.status;
  qdot.noalias() = -kappa * (jt_pinv * error);
  if (!all_finite(qdot)) {
    qdot.setZero();
    return Status::non_finite_input;
  }
  return Status::ok;
}

/// The alternative: q̇ = J_flange⁺ · V(flange ← sensor) · v_sensor with a damped least-squares
/// inverse (`damping` μ [units of J's singular values], with an activation threshold so it is
/// exact away from singularities). A q outside the position limits gives invalid_argument and
/// q̇ = 0.
template <class S, class Chain, int N = Chain::kJoints>
Status twist_to_joints(const Chain& robot, const Eigen::Matrix<S, N, 1>& q,
                       const Pose<S>& flange_T_sensor, const Twist<S>& twist_sensor,
                       const pinv::DampedLeastSquares& dls, Eigen::Matrix<S, N, 1>& qdot) noexcept {
  static_assert(N == Chain::kJoints,
                "parallax::robot::twist_to_joints: q must have the chain's joint count");
  qdot.setZero();
  if (!all_finite(q) || !all_finite(twist_sensor)) return Status::non_finite_input;
  if (!robot.within_limits(q)) return Status::invalid_argument;
  const Twist<S> twist_flange = velocity_twist(flange_T_sensor) * twist_sensor;
  const Eigen::Matrix<S, 6, N> jf = robot.jacobian_flange(q);
  Eigen::Matrix<S, N, 6> jf_pinv;
  const pinv::Info<S> info = dls.compute(jf, jf_pinv);
  if (info.status == Status::non_finite_input) return info.status;
  qdot.noalias() = jf_pinv * twist_flange;
  if (!all_finite(qdot)) {
    qdot.setZero();
    return Status::non_finite_input;
  }
  return info.status == Status::degenerate && info.damping > S(0) ? Status::saturated : info.status;
}

}  // namespace parallax::robot
