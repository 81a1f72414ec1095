/// @file
/// Where the sensor is against its goal pose, from what a stereo rig sees: each point seen now
/// and at the goal is triangulated (`triangulate`, the midpoint of the rays; eq 2.44 on a
/// parallel rig), and the rigid motion between the two sets (Kabsch's least-squares fit, which
/// the thesis does not use) is the sensor's pose in the goal's frame. Its translation is the
/// distance a gripper at the sensor would be from the grasp.
///
/// The image-feature error cannot tell this for every pose: an orbit about the target moves
/// the image points by a fraction of a pixel per centimetre (docs/catching.md, failure class 5),
/// while the triangulated points move by the orbit itself. So a servo that says it converged
/// can be checked here; the simulator does so at the end of a run (`sim::Scenario::
/// pose_check_mm`). Allocation-free and noexcept; a non-finite or degenerate view gives a
/// status, never NaN.
#pragma once

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <array>
#include <cmath>

#include "parallax/camera/stereo_rig.hpp"
#include "parallax/core/types.hpp"
#include "parallax/depth/triangulation.hpp"

namespace parallax::servo {

/// The sensor's pose against its goal, estimated from the images.
template <class S>
struct PoseOffset {
  /// ok; degenerate with fewer than 3 points seen in both images; the
  /// triangulation's status for a point it refuses (behind a camera, parallel rays,
  /// non-finite input), with the rest zero.
  Status status = Status::degenerate;
  Pose<S> goal_T_sensor = Pose<S>::Identity();  ///< the sensor now, in the goal's frame
  S distance = S(0);                            ///< |translation of goal_T_sensor| [m]
  S angle = S(0);                               ///< rotation angle of goal_T_sensor [rad]
  int points = 0;                               ///< points used
};

/// The pose offset of a stereo rig's sensor from the view `now` to the view `goal`, both
/// stacked `[x_l, y_l, x_r, y_r]` per point (ideal normalized coordinates, the layout of
/// `StereoPoints` and `StereoPoints3D`). `seen[2 i]` and `seen[2 i + 1]` say whether point i's
/// left and right images were measured now; a point is used if both were. At least 3
/// non-collinear points are needed.
template <class S, int N>
PoseOffset<S> stereo_pose_offset(
    const StereoRig<S>& rig, const Eigen::Matrix<S, 4 * N, 1>& now,
    const Eigen::Matrix<S, 4 * N, 1>& goal,
    const std::array<bool, static_cast<std::size_t>(2 * N)>& seen) noexcept {
  static_assert(N >= 3, "parallax::servo::stereo_pose_offset: a pose needs at least 3 points");
  PoseOffset<S> out;
  Eigen::Matrix<S, 3, N> p_now, p_goal;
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
    ++n;
  }
  if (n < 3) return out;  // degenerate
  // Kabsch's least-squares rotation (the scale-free case of Umeyama's) from the SVD of the
  // cross-covariance of the centred sets. Written out over the used columns rather than
  // through Eigen::umeyama, whose float instantiation trips g++ 12's -Warray-bounds.
  Vec3<S> c_now = Vec3<S>::Zero(), c_goal = Vec3<S>::Zero();
  for (int i = 0; i < n; ++i) {
    c_now += p_now.col(i);
    c_goal += p_goal.col(i);
  }
  c_now /= S(n);
  c_goal /= S(n);
  Mat3<S> scatter = Mat3<S>::Zero(), cross = Mat3<S>::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3<S> a = p_now.col(i) - c_now, b = p_goal.col(i) - c_goal;
    scatter += a * a.transpose();
    cross += b * a.transpose();
  }
  // Points on one line leave the turn about it free: refused, as is a spread that is not
  // finite. The second principal spread must be at least 1e-6 of the first (1e-3 in extent).
  const Vec3<S> spread = Eigen::JacobiSVD<Mat3<S>>(scatter).singularValues();
  if (!(spread(1) > S(1e-6) * spread(0))) return out;  // degenerate
  const Eigen::JacobiSVD<Mat3<S>> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Vec3<S> d = Vec3<S>::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < S(0)) d(2) = S(-1);
  const Mat3<S> r = svd.matrixU() * d.asDiagonal() * svd.matrixV().transpose();
  const Vec3<S> p = c_goal - r * c_now;
  if (!(r.allFinite() && p.allFinite())) {
    out.status = Status::non_finite_input;
    return out;
  }
  out.goal_T_sensor.linear() = r;
  out.goal_T_sensor.translation() = p;
  out.distance = p.norm();
  out.angle = Eigen::AngleAxis<S>(r).angle();
  out.points = n;
  out.status = Status::ok;
  return out;
}

}  // namespace parallax::servo
