/// @file
/// Stereo interaction matrices with respect to the twist of the sensor frame {S}: the general
/// stacking through velocity twists, valid for any calibrated rig (thesis eqs 2.47–2.50 and
/// 2.78–2.82, with errata 2 and 5), and the parallel rig's closed form (eq 2.45).
#pragma once

#include "parallax/camera/stereo_rig.hpp"
#include "parallax/core/twist.hpp"
#include "parallax/detail/small_matrix.hpp"
#include "parallax/interaction/point.hpp"

namespace parallax {

/// Stacked normalized stereo features of N points, `[x_l, y_l, x_r, y_r]` point after point.
template <class S, int N>
using StereoFeatures = Eigen::Matrix<S, 4 * N, 1>;

/// Points in {S}, one per column [m].
template <class S, int N>
using Points = Eigen::Matrix<S, 3, N>;

namespace detail {

/// Rows of one camera: `L_c(x_c, y_c, Z_c) · velocity_twist(c_T_s)` (eqs 2.47, 2.80).
template <class S>
Status camera_rows(const Pose<S>& c_T_s, const Mat6<S>& c_V_s, const Vec3<S>& p_s,
                   Eigen::Matrix<S, 2, 6>& rows) noexcept {
  const Eigen::Matrix<S, 4, 4>& m = c_T_s.matrix();
  Vec3<S> p_c;
  for (int i = 0; i < 3; ++i)
    p_c(i) = m(i, 0) * p_s(0) + m(i, 1) * p_s(1) + m(i, 2) * p_s(2) + m(i, 3);
  if (!(p_c.z() > S(0))) {
    rows.setZero();
    return Status::behind_camera;
  }
  // point_interaction(X/Z, Y/Z, Z) with one division: x = X · (1/Z).
  const S iz = S(1) / p_c.z();
  Eigen::Matrix<S, 2, 6> l;
  const Status st = checked_point_rows(p_c.x() * iz, p_c.y() * iz, p_c.z(), iz, l);
  if (st != Status::ok) {
    rows.setZero();
    return st;
  }
  // rows = l · V with V = [R, [t]×R; 0, R]: its zero block skipped (54 products, not 72;
  // measured). The sums run in the same order as a full product's, the zero terms left out.
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 3; ++j) {
      rows(i, j) = l(i, 0) * c_V_s(0, j) + l(i, 1) * c_V_s(1, j) + l(i, 2) * c_V_s(2, j);
      rows(i, 3 + j) = l(i, 0) * c_V_s(0, 3 + j) + l(i, 1) * c_V_s(1, 3 + j) +
                       l(i, 2) * c_V_s(2, 3 + j) + l(i, 3) * c_V_s(3, 3 + j) +
                       l(i, 4) * c_V_s(4, 3 + j) + l(i, 5) * c_V_s(5, 3 + j);
    }
  }
  return Status::ok;
}

/// `stereo_point_interaction` of N finite points on a finite rig, the cameras' velocity twists
/// given.
template <class S, int N>
Status stereo_rows(const StereoRig<S>& rig, const Mat6<S>& l_V_s, const Mat6<S>& r_V_s,
                   const Points<S, N>& p_sensor, Eigen::Matrix<S, 4 * N, 6>& l) noexcept {
  Eigen::Matrix<S, 2, 6> rows;
  for (int i = 0; i < N; ++i) {
    const Vec3<S> p = p_sensor.col(i);
    Status st = detail::camera_rows(rig.left_T_sensor, l_V_s, p, rows);
    if (st == Status::ok) {
      l.template middleRows<2>(4 * i) = rows;
      st = detail::camera_rows(rig.right_T_sensor, r_V_s, p, rows);
    }
    if (st != Status::ok) {
      l.setZero();
      return st;
    }
    l.template middleRows<2>(4 * i + 2) = rows;
  }
  return Status::ok;
}

}  // namespace detail

/// `L` (4 × 6) with `[ẋ_l, ẏ_l, ẋ_r, ẏ_r] = L · (v, ω)_S`, the twist of the sensor frame
/// expressed in {S}, for a point `p_sensor` given in {S} [m]. Each camera's eq 2.21 matrix
/// (eqs 2.81–2.82 with erratum 2: row 2, column 4 is 1 + y², not 1 + x²) is mapped through
/// `velocity_twist(c_T_sensor)` = `[R, [t]×R; 0, R]` (eq 2.50, erratum 5).
/// Returns zero when the point is not in front of both cameras or not finite; use the
/// overload with a `Status` to tell.
template <class S>
Eigen::Matrix<S, 4, 6> stereo_point_interaction(const StereoRig<S>& rig,
                                                const Vec3<S>& p_sensor) noexcept {
  Eigen::Matrix<S, 4, 6> l;
  stereo_point_interaction(rig, p_sensor, l);
  return l;
}

/// As above, writing into `l` and returning ok, behind_camera, invalid_depth or
/// non_finite_input (with `l` zero unless ok).
template <class S>
Status stereo_point_interaction(const StereoRig<S>& rig, const Vec3<S>& p_sensor,
                                Eigen::Matrix<S, 4, 6>& l) noexcept {
  Points<S, 1> p = p_sensor;
  return stereo_point_interaction<S, 1>(rig, p, l);
}

/// Stacks N points (4N × 6, eq 2.46). The velocity twists of the two cameras are computed
/// once. On the first bad point the whole matrix is zeroed and that status returned.
template <class S, int N>
Status stereo_point_interaction(const StereoRig<S>& rig, const Points<S, N>& p_sensor,
                                Eigen::Matrix<S, 4 * N, 6>& l) noexcept {
  if (!all_finite(p_sensor) || !all_finite(rig.left_T_sensor.matrix()) ||
      !all_finite(rig.right_T_sensor.matrix())) {
    l.setZero();
    return Status::non_finite_input;
  }
  return detail::stereo_rows(rig, velocity_twist(rig.left_T_sensor),
                             velocity_twist(rig.right_T_sensor), p_sensor, l);
}

/// The parallel rig's closed form (eq 2.45) from the measured normalized features of one
/// point: `x_l`, `x_r`, the common `y = y_l = y_r`, and the baseline b [m]. With disparity
/// a = x_l − x_r (Z = b/a, eq 2.44) and x̄ = (x_l + x_r)/2 = X/Z:
///   [ −a/b   0    x_l a/b   x_l y   −(1 + x_l x̄)   y  ]
///   [  0   −a/b   y a/b     1 + y²  −y x̄          −x̄ ]   (and the same with x_r)
/// Returns zero for a ≤ 0 (zero or negative disparity), b ≤ 0 or non-finite input.
template <class S>
Eigen::Matrix<S, 4, 6> parallel_stereo_interaction(S x_l, S x_r, S y, S baseline) noexcept {
  Eigen::Matrix<S, 4, 6> l;
  l.setZero();
  if (!is_finite(x_l) || !is_finite(x_r) || !is_finite(y) || !is_finite(baseline) ||
      !(baseline > S(0)))
    return l;
  const S a = x_l - x_r;
  if (!(a > S(0))) return l;
  const S ab = a / baseline;  // 1/Z
  const S xm = (x_l + x_r) / S(2);
  l << -ab, S(0), x_l * ab, x_l * y, -(S(1) + x_l * xm), y,  //
      S(0), -ab, y * ab, S(1) + y * y, -y * xm, -xm,         //
      -ab, S(0), x_r * ab, x_r * y, -(S(1) + x_r * xm), y,   //
      S(0), -ab, y * ab, S(1) + y * y, -y * xm, -xm;
  if (!all_finite(l)) l.setZero();
  return l;
}

}  // namespace parallax
