/// @file
/// Skew matrices, the velocity twist transform (thesis eq 2.50 corrected, erratum 5), and the
/// exact exponential of a twist held for a time step.
#pragma once

#include <cmath>

#include "parallax/core/types.hpp"

namespace parallax {

/// The skew-symmetric matrix `[w]×` with `[w]× p = w × p`.
template <class S>
Mat3<S> skew(const Vec3<S>& w) noexcept {
  Mat3<S> m;
  m << S(0), -w.z(), w.y(),  //
      w.z(), S(0), -w.x(),   //
      -w.y(), w.x(), S(0);
  return m;
}

/// The 6 × 6 matrix that maps the twist of a rigid body expressed in frame b to the same twist
/// expressed in frame a: `[R, [t]× R; 0, R]` with `(R, t)` of `a_T_b` (ViSP's `aVb`).
/// Thesis eqs 2.49–2.50 print `t` in the upper-right block; it is `[t]× R` (erratum 5, and the
/// thesis's own eqs 2.78–2.79).
template <class S>
Mat6<S> velocity_twist(const Pose<S>& a_T_b) noexcept {
  const Eigen::Matrix<S, 4, 4>& m = a_T_b.matrix();  // [R t; 0 1]; loops for build cost
  const S t0 = m(0, 3), t1 = m(1, 3), t2 = m(2, 3);
  Mat6<S> v;
  for (int j = 0; j < 3; ++j) {
    const S r0 = m(0, j), r1 = m(1, j), r2 = m(2, j);
    for (int i = 0; i < 3; ++i) {
      v(i, j) = v(i + 3, j + 3) = m(i, j);
      v(i + 3, j) = S(0);
    }
    v(0, j + 3) = t1 * r2 - t2 * r1;  // column j of [t]× R is t × r_j
    v(1, j + 3) = t2 * r0 - t0 * r2;
    v(2, j + 3) = t0 * r1 - t1 * r0;
  }
  return v;
}

/// Rotation `exp([w]×)` (Rodrigues), exact for any angle, with a Taylor form near zero [rad].
template <class S>
Mat3<S> so3_exp(const Vec3<S>& w) noexcept {
  const S theta2 = w.squaredNorm();
  const Mat3<S> k = skew(w);
  S a;  // sin θ / θ
  S b;  // (1 − cos θ) / θ²
  if (theta2 < S(1e-8)) {
    a = S(1) - theta2 / S(6);
    b = S(0.5) - theta2 / S(24);
  } else {
    const S theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (S(1) - std::cos(theta)) / theta2;
  }
  return Mat3<S>::Identity() + a * k + b * k * k;
}

/// The pose increment `b0_T_b1` of a body whose twist `twist_b` (expressed in its own, moving
/// frame b, [m/s, rad/s]) is held constant for `dt` [s]: the exact SE(3) exponential
/// `exp(dt · ξ^)`, not the first-order `I + dt · ξ^`. Compose as `w_T_b1 = w_T_b0 * increment`.
template <class S>
Pose<S> twist_exp(const Twist<S>& twist_b, S dt) noexcept {
  const Vec3<S> v = twist_b.template head<3>() * dt;
  const Vec3<S> w = twist_b.template tail<3>() * dt;
  const S theta2 = w.squaredNorm();
  const Mat3<S> k = skew(w);
  S b;  // (1 − cos θ) / θ²
  S c;  // (θ − sin θ) / θ³
  if (theta2 < S(1e-8)) {
    b = S(0.5) - theta2 / S(24);
    c = S(1) / S(6) - theta2 / S(120);
  } else {
    const S theta = std::sqrt(theta2);
    b = (S(1) - std::cos(theta)) / theta2;
    c = (theta - std::sin(theta)) / (theta2 * theta);
  }
  const Mat3<S> left_jacobian = Mat3<S>::Identity() + b * k + c * k * k;
  Pose<S> out = Pose<S>::Identity();
  out.linear() = so3_exp(w);
  out.translation().noalias() = left_jacobian * v;
  return out;
}

}  // namespace parallax
