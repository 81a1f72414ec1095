/// @file
/// Where the sensor is against its goal pose, from what its cameras see. A stereo rig's points
/// seen now and at the goal are triangulated (`triangulate`, the midpoint of the rays; eq 2.44
/// on a parallel rig), and the rigid motion between the two sets (the least-squares fit by
/// Horn's unit quaternion, which the thesis does not use), refined on the reprojection error in
/// both images (Gauss–Newton through eq 2.46), is the sensor's pose in the goal's frame. One
/// camera's are fitted instead: the goal's points at their known depths, moved by the pose that
/// reprojects them onto the view now (Gauss–Newton through eq 2.21). The translation is the
/// distance a gripper at the sensor would be from the grasp; its covariance says how well the
/// view fixes it (`PoseOffset::translation_covariance`).
///
/// The image-feature error cannot tell this for every pose: an orbit about the target moves
/// the image points by a fraction of a pixel per centimetre (docs/catching.md, failure class 5),
/// while the triangulated points move by the orbit itself. So a servo that says it converged
/// can be checked here; the simulator does so at the end of a run (`sim::Scenario::
/// pose_check_mm`). Allocation-free and noexcept; a non-finite or degenerate view gives a
/// status, never NaN.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "parallax/camera/stereo_rig.hpp"
#include "parallax/core/twist.hpp"
#include "parallax/core/types.hpp"
#include "parallax/depth/triangulation.hpp"
#include "parallax/detail/small_matrix.hpp"
#include "parallax/interaction/point.hpp"
#include "parallax/interaction/stereo.hpp"

namespace parallax::servo {

/// The sensor's pose against its goal, estimated from the images.
template <class S>
struct PoseOffset {
  /// ok; degenerate with too few points (3 seen in both images for stereo, 4 for mono) or
  /// points on a line; the triangulation's status for a point it refuses (behind a camera,
  /// parallel rays, non-finite input); for mono, invalid_depth for a goal depth that is not
  /// finite and > 0; behind_camera for a pose that puts a point behind a camera, and
  /// not_converged when the fit (for stereo, its refinement) does not settle. With the rest
  /// zero unless ok.
  Status status = Status::degenerate;
  Pose<S> goal_T_sensor = Pose<S>::Identity();  ///< the sensor now, in the goal's frame
  S distance = S(0);                            ///< |translation of goal_T_sensor| [m]
  S angle = S(0);                               ///< rotation angle of goal_T_sensor [rad]
  int points = 0;                               ///< points used
  /// How well the view fixes the translation: its covariance in the goal's frame for image
  /// noise of unit variance on every normalized coordinate, (Jᵀ J)⁻¹'s translation block with
  /// J the Jacobian of the view's image points in the sensor's twist at the fitted pose (the
  /// points' interaction matrices, eqs 2.21 and 2.46). Times σ² (σ = noise px / f) it is the
  /// Cramér–Rao bound of any unbiased fit of this view. Large along a direction the image
  /// hardly shows, such as one camera's tilt and shift of a small target.
  Mat3<S> translation_covariance = Mat3<S>::Zero();
  /// The squared reprojection residuals of the goal's points moved by the fitted pose, against
  /// the view now [normalized²], and their degrees of freedom (coordinates used − 6): their
  /// ratio estimates the image noise σ² without being told it.
  S residual_sq = S(0);
  int residual_dof = 0;
};

namespace detail {

/// The rotation angle of a rotation matrix [rad], in [0, π].
template <class S>
S rotation_angle(const Mat3<S>& r) noexcept {
  const Vec3<S> axis(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  return std::atan2(axis.norm() / S(2), (r.trace() - S(1)) / S(2));
}

/// The translation block (the first three rows and columns) of H⁻¹ from H's `ldlt_in_place`
/// factors, by three solves of H x = e_a.
template <class S>
Mat3<S> ldlt_translation_block(const Eigen::Matrix<S, 6, 6>& l,
                               const Eigen::Matrix<S, 6, 1>& inv_d) noexcept {
  Mat3<S> out;
  for (int c = 0; c < 3; ++c) {
    Eigen::Matrix<S, 6, 1> x = Eigen::Matrix<S, 6, 1>::Unit(c);
    parallax::detail::ldlt_solve_in_place<S, 6>(l, inv_d, x);
    out.col(c) = x.template head<3>();
  }
  return S(0.5) * (out + out.transpose());
}

/// Gauss–Newton on the reprojection error over the six degrees of freedom of the sensor, as
/// in virtual visual servoing: the goal's points `p_goal` (the first `n` columns, in the goal's
/// frame) are moved into the sensor now by p = R P* + t, from the estimate given in `r`, `t`,
/// and fitted to the view `x_now` (D coordinates per point). `model(p, rows, x)` writes a
/// point's D × 6 interaction rows in the sensor's twist and its projection, or returns why it
/// cannot. Each step is the least-squares twist (v, ω) of the sensor in its own frame, and the
/// points move by p' = exp(ω)ᵀ (p − v). It stops when the step is below 0.01 √ε of a metre and
/// a radian (1.5e-10 in double), or when the cost it would still remove, ξᵀ Jᵀ J ξ, is below 1e-4
/// of the cost: the step is then about 1 % of the fit's own standard deviation.
/// On ok, `out` gets the pose, its translation covariance and the residual.
template <class S, int N, int D, class Model>
void reprojection_fit(const Eigen::Matrix<S, 3, N>& p_goal, const Eigen::Matrix<S, D, N>& x_now,
                      int n, Mat3<S>& r, Vec3<S>& t, int max_iterations, const Model& model,
                      PoseOffset<S>& out) noexcept {
  // Loops and detail/small_matrix.hpp's LDLᵀ, not Eigen's decompositions: the fit is
  // instantiated in every unit that simulates a servo, and this keeps its build cost small.
  Eigen::Matrix<S, D, 6> l;
  Eigen::Matrix<S, D, 1> x;
  Eigen::Matrix<S, 6, 6> h;  // the normal equations Σ Lᵀ L · ξ = Σ Lᵀ (x − x̂), lower part
  Eigen::Matrix<S, 6, 1> inv_d;
  S residual = S(0);  // Σ |x − x̂|² at the last estimate
  const S tol = S(0.01) * std::sqrt(std::numeric_limits<S>::epsilon());
  bool settled = false;
  for (int it = 0; it < max_iterations && !settled; ++it) {
    Eigen::Matrix<S, 6, 1> g = Eigen::Matrix<S, 6, 1>::Zero();
    h.setZero();
    residual = S(0);
    for (int i = 0; i < n; ++i) {
      const Status st = model(Vec3<S>(r * p_goal.col(i) + t), l, x);
      if (st != Status::ok) {
        out.status = st;
        return;
      }
      const Eigen::Matrix<S, D, 1> e = x_now.col(i) - x;
      residual += e.squaredNorm();
      for (int a = 0; a < 6; ++a) {
        for (int k = 0; k < D; ++k) g(a) += l(k, a) * e(k);
        for (int b = 0; b <= a; ++b)
          for (int k = 0; k < D; ++k) h(a, b) += l(k, a) * l(k, b);
      }
    }
    // Points on a line (or too near one) leave a direction free: refused (a pivot of h's
    // LDLᵀ below 1e-12 of the largest).
    if (!parallax::detail::ldlt_in_place<S, 6>(h, inv_d) ||
        !(inv_d.maxCoeff() < S(1e12) * inv_d.minCoeff())) {
      out.status = Status::degenerate;
      return;
    }
    Eigen::Matrix<S, 6, 1> xi = g;
    parallax::detail::ldlt_solve_in_place<S, 6>(h, inv_d, xi);
    if (!all_finite(xi)) {
      out.status = Status::non_finite_input;
      return;
    }
    const Vec3<S> v = xi.template head<3>(), w = xi.template tail<3>();
    const Mat3<S> step = so3_exp(w);
    r = step.transpose() * r;
    t = step.transpose() * (t - v);
    settled = (v.norm() < tol && w.norm() < tol) || xi.dot(g) <= S(1e-4) * residual;
  }
  if (!settled) {
    out.status = Status::not_converged;
    return;
  }
  // The step that settled was about 1 % of the fit's standard deviation, so these normal
  // equations are those at the fit.
  out.translation_covariance = r.transpose() * ldlt_translation_block(h, inv_d) * r;
  out.residual_sq = residual;
  out.residual_dof = D * n - 6;
  out.goal_T_sensor.linear() = r.transpose();
  out.goal_T_sensor.translation() = -(r.transpose() * t);
  out.distance = t.norm();
  out.angle = rotation_angle(r);
  out.points = n;
  out.status = Status::ok;
}

}  // namespace detail

/// The pose offset of a stereo rig's sensor from the view `now` to the view `goal`, both
/// stacked `[x_l, y_l, x_r, y_r]` per point (ideal normalized coordinates, the layout of
/// `StereoPoints` and `StereoPoints3D`). `seen[2 i]` and `seen[2 i + 1]` say whether point i's
/// left and right images were measured now; a point is used if both were. At least 3
/// non-collinear points are needed. The rigid fit of the triangulated points starts
/// Gauss–Newton on the reprojection error in both images (at most 50 steps; see
/// `detail::reprojection_fit`), so the answer is the least-squares pose of the image points.
template <class S, int N>
PoseOffset<S> stereo_pose_offset(
    const StereoRig<S>& rig, const Eigen::Matrix<S, 4 * N, 1>& now,
    const Eigen::Matrix<S, 4 * N, 1>& goal,
    const std::array<bool, static_cast<std::size_t>(2 * N)>& seen) noexcept {
  static_assert(N >= 3, "parallax::servo::stereo_pose_offset: a pose needs at least 3 points");
  PoseOffset<S> out;
  Eigen::Matrix<S, 3, N> p_now, p_goal;
  int used[N];
  int n = 0;
  for (int i = 0; i < N; ++i) {
    if (!(seen[static_cast<std::size_t>(2 * i)] && seen[static_cast<std::size_t>(2 * i + 1)]))
      continue;
    const Triangulation<S> a = triangulate(rig, Vec2<S>(now.template segment<2>(4 * i)),
                                           Vec2<S>(now.template segment<2>(4 * i + 2)));
    const Triangulation<S> b = triangulate(rig, Vec2<S>(goal.template segment<2>(4 * i)),
                                           Vec2<S>(goal.template segment<2>(4 * i + 2)));
    if (a.status != Status::ok || b.status != Status::ok) {
      out.status = a.status != Status::ok ? a.status : b.status;
      return out;
    }
    p_now.col(n) = a.point;
    p_goal.col(n) = b.point;
    used[n] = i;
    ++n;
  }
  if (n < 3) return out;  // degenerate
  // The least-squares rotation between the centred sets, by Horn's unit quaternion: the
  // eigenvector of the largest eigenvalue of a symmetric 4 × 4 matrix of their
  // cross-covariance. It is the same rotation as Kabsch's SVD; detail/small_matrix.hpp's
  // Jacobi eigensolver is far cheaper to compile than Eigen's SVD, and this is instantiated in
  // every unit that simulates a stereo servo.
  Vec3<S> c_now = Vec3<S>::Zero(), c_goal = Vec3<S>::Zero();
  for (int i = 0; i < n; ++i) {
    c_now += p_now.col(i);
    c_goal += p_goal.col(i);
  }
  c_now /= S(n);
  c_goal /= S(n);
  Mat3<S> scatter = Mat3<S>::Zero(), m = Mat3<S>::Zero();  // Σ a aᵀ; Σ a bᵀ
  for (int i = 0; i < n; ++i) {
    const Vec3<S> a = p_now.col(i) - c_now, b = p_goal.col(i) - c_goal;
    scatter += a * a.transpose();
    m += a * b.transpose();
  }
  // Points on one line leave the turn about it free: refused, as is a spread that is not
  // finite. The second principal spread must be at least 1e-6 of the first (1e-3 in extent).
  if (!(all_finite(scatter) && all_finite(m))) {
    out.status = Status::non_finite_input;
    return out;
  }
  Vec3<S> spread;
  Mat3<S> axes;
  (void)parallax::detail::symmetric_eigen<S, 3>(scatter, spread, axes);
  std::sort(spread.data(), spread.data() + 3);
  if (!(spread(1) > S(1e-6) * spread(2))) return out;  // degenerate
  Eigen::Matrix<S, 4, 4> h;
  h << m(0, 0) + m(1, 1) + m(2, 2), m(1, 2) - m(2, 1), m(2, 0) - m(0, 2), m(0, 1) - m(1, 0),
      m(1, 2) - m(2, 1), m(0, 0) - m(1, 1) - m(2, 2), m(0, 1) + m(1, 0), m(2, 0) + m(0, 2),
      m(2, 0) - m(0, 2), m(0, 1) + m(1, 0), m(1, 1) - m(0, 0) - m(2, 2), m(1, 2) + m(2, 1),
      m(0, 1) - m(1, 0), m(2, 0) + m(0, 2), m(1, 2) + m(2, 1), m(2, 2) - m(0, 0) - m(1, 1);
  Eigen::Matrix<S, 4, 1> lambda;
  Eigen::Matrix<S, 4, 4> q;
  (void)parallax::detail::symmetric_eigen<S, 4>(h, lambda, q);
  int best = 0;
  for (int k = 1; k < 4; ++k)
    if (lambda(k) > lambda(best)) best = k;
  const Eigen::Quaternion<S> turn(q(0, best), q(1, best), q(2, best), q(3, best));
  const Mat3<S> r = turn.normalized().toRotationMatrix();
  const Vec3<S> p = c_goal - r * c_now;
  if (!(all_finite(r) && all_finite(p))) {
    out.status = Status::non_finite_input;
    return out;
  }
  // The rigid fit weighs every triangulated coordinate alike, though depth is far less
  // certain than the image: refined by Gauss–Newton on the reprojection error in both images
  // (the points' stereo rows, eq 2.46), it is the least-squares pose of the image points,
  // whose spread is the translation covariance (checked against noisy views in the tests).
  Eigen::Matrix<S, 4, N> x_now;
  for (int i = 0; i < n; ++i) x_now.col(i) = now.template segment<4>(4 * used[i]);
  Mat3<S> c_r = r.transpose();
  Vec3<S> c_t = -(c_r * p);
  detail::reprojection_fit<S, N, 4>(
      p_goal, x_now, n, c_r, c_t, 50,
      [&rig](const Vec3<S>& q, Eigen::Matrix<S, 4, 6>& rows, Vec4<S>& x) noexcept {
        const Status st = stereo_point_interaction(rig, q, rows);
        return st != Status::ok ? st : rig.project(q, x);
      },
      out);  // on failure only out.status is set
  return out;
}

/// The pose offset of a mono camera's sensor from the view `now` to the view `goal`, both
/// stacked `[x, y]` per point (ideal normalized coordinates, the layout of `ImagePoints`),
/// given each point's depth at the goal [m] (a fixed-depth servo's Z* for all). Point i is
/// used if `seen[i]`; at least 4 points not on one line are needed.
///
/// The goal's points, Z*·(x*, y*, 1), are fitted to `now` by Gauss–Newton on the reprojection
/// error over the six degrees of freedom of the camera, from the goal pose: each step is the
/// least-squares twist through the points' interaction matrix (eq 2.21) at the current
/// estimate, as in virtual visual servoing. It starts at the goal, so it finds the pose near
/// it; a sensor far from its goal (a quarter turn) may give not_converged or a wrong pose.
///
/// One camera sees an orbit about the target only as a fraction of a pixel (docs/catching.md,
/// failure class 5), so its noise is larger than the stereo fit's: average it over frames.
template <class S, int N>
PoseOffset<S> mono_pose_offset(const Eigen::Matrix<S, 2 * N, 1>& now,
                               const Eigen::Matrix<S, 2 * N, 1>& goal,
                               const Eigen::Matrix<S, N, 1>& goal_depths,
                               const std::array<bool, static_cast<std::size_t>(N)>& seen,
                               int max_iterations = 50) noexcept {
  static_assert(N >= 4, "parallax::servo::mono_pose_offset: one camera's pose needs 4 points");
  PoseOffset<S> out;
  Eigen::Matrix<S, 3, N> p_goal;
  Eigen::Matrix<S, 2, N> x_now;
  int n = 0;
  for (int i = 0; i < N; ++i) {
    if (!seen[static_cast<std::size_t>(i)]) continue;
    const S z = goal_depths(i);
    if (!(all_finite(now.template segment<2>(2 * i)) &&
          all_finite(goal.template segment<2>(2 * i)) && std::isfinite(z))) {
      out.status = Status::non_finite_input;
      return out;
    }
    if (!(z > S(0))) {
      out.status = Status::invalid_depth;
      return out;
    }
    p_goal.col(n) << z * goal(2 * i), z * goal(2 * i + 1), z;
    x_now.col(n) = now.template segment<2>(2 * i);
    ++n;
  }
  if (n < 4) return out;  // degenerate
  // c_R_g, c_t_g: the goal's points in the camera now, p = R P* + t, from the goal.
  Mat3<S> r = Mat3<S>::Identity();
  Vec3<S> t = Vec3<S>::Zero();
  detail::reprojection_fit<S, N, 2>(
      p_goal, x_now, n, r, t, max_iterations,
      [](const Vec3<S>& q, Eigen::Matrix<S, 2, 6>& rows, Vec2<S>& x) noexcept {
        if (!(q.z() > min_interaction_depth<S>())) return Status::behind_camera;
        const S iz = S(1) / q.z();
        x << q.x() * iz, q.y() * iz;
        parallax::detail::point_rows(x(0), x(1), iz, rows);
        return Status::ok;
      },
      out);  // on failure only out.status is set
  return out;
}

}  // namespace parallax::servo
