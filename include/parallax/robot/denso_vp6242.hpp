/// @file
/// The DENSO VP-6242 arm of the thesis (§5.2, App. A) as a standard-DH chain that reproduces
/// the public VP-6242 URDF (flange = its `tool0`/`link6`, base = `base_link`), and the
/// thesis's hand–eye pose of the stereo sensor frame (§4.1).
#pragma once

#include "parallax/robot/serial_chain.hpp"

namespace parallax::robot {

/// A conservative default joint-speed limit [rad/s] (≈ 57°/s) for every joint: no public
/// joint-speed figures exist for the VP-6242; set real ones with `set_max_velocity`.
inline constexpr double kDensoDefaultMaxVelocity = 1.0;

/// The DENSO VP-6242, q in radians in the thesis's joint order. DH rows (offset, d, a, α):
/// (0, 0.280, 0, −π/2), (−π/2, 0, 0.210, 0), (−π/2, 0, 0.075, −π/2), (0, 0.210, 0, +π/2),
/// (0, 0, 0, −π/2), (+π, 0.070, 0, 0). Limits: J1 ±160°, J2 ±120°, J3 20°…160°, J4 ±160°,
/// J5 ±120°, J6 ±360°. J3: the URDF says 19°…160°, the thesis's Table A.1 20°…160°; erratum 14
/// says to take the narrower of the two, which is the thesis's.
template <class S>
SerialChain<S, 6> denso_vp6242() {
  const S pi = S(3.14159265358979323846);
  const S deg = pi / S(180);
  const std::array<DhRow<S>, 6> dh = {{{S(0), S(0.280), S(0), -pi / 2},
                                       {-pi / 2, S(0), S(0.210), S(0)},
                                       {-pi / 2, S(0), S(0.075), -pi / 2},
                                       {S(0), S(0.210), S(0), pi / 2},
                                       {S(0), S(0), S(0), -pi / 2},
                                       {pi, S(0.070), S(0), S(0)}}};
  Eigen::Matrix<S, 6, 1> lower, upper;
  lower << -160 * deg, -120 * deg, 20 * deg, -160 * deg, -120 * deg, -360 * deg;
  upper << 160 * deg, 120 * deg, 160 * deg, 160 * deg, 120 * deg, 360 * deg;
  return SerialChain<S, 6>(dh, lower, upper,
                           Eigen::Matrix<S, 6, 1>::Constant(S(kDensoDefaultMaxVelocity)));
}

/// The thesis's hand–eye pose (§4.1): the sensor frame {S} at the flange origin with
/// R = [[0, −1, 0], [−1, 0, 0], [0, 0, −1]] (flange_R_sensor), t = 0.
template <class S>
Pose<S> thesis_flange_T_sensor() {
  Pose<S> p = Pose<S>::Identity();
  p.linear() << S(0), S(-1), S(0), S(-1), S(0), S(0), S(0), S(0), S(-1);
  return p;
}

}  // namespace parallax::robot
