/// @file
/// The PUMA 260 of thesis App. B as a standard-DH chain: Table B.2's rows
/// (d, θ, a, α) = (0, θ1, 0, 90°), (0, θ2, a₂, 0), (−d₃, θ3, 0, 90°), (d₄, θ4, 0, −90°),
/// (0, θ5, 0, 90°), (d₆, θ6, 0, 0). The thesis gives no lengths (erratum 16). They come from the
/// public "PUMA260: Link Lengths and Joint Angle Limits" lab sheet, in inches; docs/robots.md
/// cites it and says how its letters map to Table B.2:
/// - a₂ = c = 8.0 in (upper arm);
/// - d₃ = b = 2.5 in (shoulder offset);
/// - d₄ = e = 8.0 in (forearm);
/// - d₆ = f = 2.5 in (wrist centre to the front of the flange).
/// Eq B.1 (⁰T₃) is wrong in its third row (erratum 16); the corrected ⁰T₃ is checked against
/// this chain in tests/robot/test_serial_chain.cpp.
#pragma once

#include "parallax/robot/serial_chain.hpp"

namespace parallax::robot {

/// PUMA 260 lengths [m] (1 in = 0.0254 m), from the lab sheet (docs/robots.md).
inline constexpr double kPuma260A2 = 8.0 * 0.0254;
inline constexpr double kPuma260D3 = 2.5 * 0.0254;
inline constexpr double kPuma260D4 = 8.0 * 0.0254;
inline constexpr double kPuma260D6 = 2.5 * 0.0254;

/// The PUMA 260 of Table B.2, q in radians from Table B.2's zero. The limits are ±2π on every
/// joint, not the robot's. The lab sheet gives its ranges from its own home pose, and the
/// thesis does not say where that pose lies in Table B.2's angles. Speed limits are 1 rad/s
/// (no public per-joint figure; the sheet gives 1.25 m/s at the tool). Set real values with
/// `set_max_velocity`.
template <class S>
SerialChain<S, 6> puma_260() {
  const S pi = S(3.14159265358979323846);
  const std::array<DhRow<S>, 6> dh = {{{S(0), S(0), S(0), pi / 2},
                                       {S(0), S(0), S(kPuma260A2), S(0)},
                                       {S(0), S(-kPuma260D3), S(0), pi / 2},
                                       {S(0), S(kPuma260D4), S(0), -pi / 2},
                                       {S(0), S(0), S(0), pi / 2},
                                       {S(0), S(kPuma260D6), S(0), S(0)}}};
  const Eigen::Matrix<S, 6, 1> lim = Eigen::Matrix<S, 6, 1>::Constant(2 * pi);
  return SerialChain<S, 6>(dh, -lim, lim, Eigen::Matrix<S, 6, 1>::Constant(S(1)));
}

}  // namespace parallax::robot
