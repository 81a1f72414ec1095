/// @file
/// The triangulated 3-D point as a servo feature: s = P, the point in the sensor frame {S}
/// [m], three rows per point, with L = [−I₃ [P]ₓ] (Ṗ = −v − ω × P for a point at rest and
/// the sensor's twist (v, ω) in {S}). This is the "3-D" stereo servo that Cervera, Berry and
/// Martinet compare with stereo image points (IROS 2003): its L does not depend on the
/// cameras, and its error is straight in space rather than in the images. The cameras and the
/// predictors still see image points: each point is measured as `[x_l, y_l, x_r, y_r]` and
/// triangulated here (the feature's `features`), so the predictor banks and the simulator are
/// those of `StereoPoints`.
#pragma once

#include "parallax/camera/stereo_rig.hpp"
#include "parallax/depth/triangulation.hpp"
#include "parallax/interaction/stereo.hpp"
#include "parallax/servo/feature.hpp"

namespace parallax::servo {

/// N points triangulated by a calibrated stereo rig; s = `[X, Y, Z]` per point in {S} [m].
template <class S, int N>
struct StereoPoints3D : Feature<StereoPoints3D<S, N>> {
  using Scalar = S;
  static constexpr int kGroups = N;
  static constexpr int kRowsPerGroup = 3;
  static constexpr int kCameras = 2;
  static_assert(N >= 2, "parallax::servo::StereoPoints3D: need at least two points for 6 rows");
  template <class Depth>
  static constexpr bool accepts_depth = std::is_same_v<Depth, depth::Triangulated>;
  using Vector = Eigen::Matrix<S, 3 * N, 1>;
  using Measurement = Eigen::Matrix<S, 4 * N, 1>;
  using Mask = std::array<bool, static_cast<std::size_t>(N)>;

  StereoRig<S> rig = StereoRig<S>::parallel(S(0.1));

  void validate() const { rig.validate(); }

  /// Triangulates each used point's `[x_l, y_l, x_r, y_r]` (midpoint of the rays, eq 2.44 on
  /// a parallel rig) into P in {S}. Status as `StereoPoints::interaction`'s.
  Status features(const depth::Triangulated& d, const Measurement& m, const Mask& used,
                  Vector& s) const noexcept {
    for (int i = 0; i < N; ++i) {
      if (!used[i]) continue;
      Vec3<S> p;
      const Status st = d.point(rig, Vec2<S>(m.template segment<2>(4 * i)),
                                Vec2<S>(m.template segment<2>(4 * i + 2)), p);
      if (st != Status::ok) return st;
      s.template segment<3>(3 * i) = p;
    }
    return Status::ok;
  }

  /// Projects each P into both cameras (normalized); behind_camera if one is not in front.
  Status measurement(const Vector& s, Measurement& m) const noexcept {
    for (int i = 0; i < N; ++i) {
      const Vec3<S> p = s.template segment<3>(3 * i);
      const Vec3<S> l = rig.left_T_sensor * p, r = rig.right_T_sensor * p;
      if (!(l.z() > S(0) && r.z() > S(0))) {
        m.setZero();
        return Status::behind_camera;
      }
      m.template segment<4>(4 * i) << l.x() / l.z(), l.y() / l.z(), r.x() / r.z(), r.y() / r.z();
    }
    return all_finite(m) ? Status::ok : Status::non_finite_input;
  }

  /// L = [−I₃ [P]ₓ] per used point, rows of unused points zero; invalid_depth for a point
  /// that is not in front of the rig (Z ≤ min_depth) and non_finite_input for a non-finite one.
  Status interaction(const depth::Triangulated& d, const Vector& s, const Mask& used,
                     Eigen::Matrix<S, 3 * N, 6>& l) const noexcept {
    l.setZero();
    if (!all_finite(s)) return Status::non_finite_input;
    for (int i = 0; i < N; ++i) {
      if (!used[i]) continue;
      const S x = s(3 * i), y = s(3 * i + 1), z = s(3 * i + 2);
      if (!(z > static_cast<S>(d.min_depth))) {
        l.setZero();
        return Status::invalid_depth;
      }
      l.template block<3, 3>(3 * i, 0) = -Mat3<S>::Identity();
      l.template block<3, 3>(3 * i, 3) << S(0), -z, y,  //
          z, S(0), -x,                                  //
          -y, x, S(0);
    }
    return Status::ok;
  }

  /// ṁ = L_image(P)·v: the stereo image motion the sensor's twist causes at each used P
  /// (eqs 2.47–2.50), the predictors' ego-motion input. `l` (the 3-D L) is not needed.
  template <class Interaction>
  void measurement_rate(const depth::Triangulated&, const Vector& s, const Mask& used,
                        const Interaction&, const Twist<S>& v, Measurement& m_dot) const noexcept {
    Eigen::Matrix<S, 4, 6> li;
    for (int i = 0; i < N; ++i) {
      if (!used[i] ||
          stereo_point_interaction(rig, Vec3<S>(s.template segment<3>(3 * i)), li) != Status::ok) {
        m_dot.template segment<4>(4 * i).setZero();
        continue;
      }
      m_dot.template segment<4>(4 * i).noalias() = li * v;
    }
  }

  /// Ṗ from the target's own stereo image motion ṁ: ṁ = J·Ṗ with J = −L_image(P)[:, 0:3]
  /// (a point moving by Ṗ looks like the sensor moving by −Ṗ), solved in least squares,
  /// Ṗ = (JᵀJ)⁻¹Jᵀṁ. Zero for an unused point or a singular J.
  void feature_rate(const depth::Triangulated&, const Vector& s, const Mask& used,
                    const Measurement& m_dot, Vector& s_dot) const noexcept {
    Eigen::Matrix<S, 4, 6> li;
    for (int i = 0; i < N; ++i) {
      s_dot.template segment<3>(3 * i).setZero();
      if (!used[i] ||
          stereo_point_interaction(rig, Vec3<S>(s.template segment<3>(3 * i)), li) != Status::ok)
        continue;
      const Eigen::Matrix<S, 4, 3> j = -li.template leftCols<3>();
      const Mat3<S> jtj = j.transpose() * j;
      const Vec3<S> rhs = j.transpose() * m_dot.template segment<4>(4 * i);
      const Vec3<S> p_dot = jtj.ldlt().solve(rhs);
      if (all_finite(p_dot)) s_dot.template segment<3>(3 * i) = p_dot;
    }
  }
};

}  // namespace parallax::servo
