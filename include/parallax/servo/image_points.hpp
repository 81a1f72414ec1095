/// @file
/// Image points as servo features: N points seen by one camera (eq 2.21 stacked, eq 2.22) or
/// by a calibrated stereo rig, parallel or verged (eqs 2.47–2.50, 2.78–2.82 with errata 2
/// and 5). Their s is their measurement, so they take `Feature`'s identity maps.
#pragma once

#include "parallax/camera/stereo_rig.hpp"
#include "parallax/depth/fixed.hpp"
#include "parallax/depth/triangulation.hpp"
#include "parallax/interaction/point.hpp"
#include "parallax/interaction/stereo.hpp"
#include "parallax/servo/feature.hpp"

namespace parallax::servo {

/// N points seen by one camera: s = `[x_1, y_1, …]`, normalized; depth from `depth::Fixed`.
template <class S, int N>
struct MonoPoints : Feature<MonoPoints<S, N>> {
  using Scalar = S;
  static constexpr int kGroups = N;
  static constexpr int kRowsPerGroup = 2;
  static constexpr int kCameras = 1;
  static constexpr int kPoints = N;  ///< the same as kGroups
  static constexpr int kDim = 2 * N;
  static constexpr int kImagePoints = N;
  static_assert(N >= 1, "parallax::servo::MonoPoints: need at least one point");
  template <class Depth>
  static constexpr bool accepts_depth = std::is_same_v<Depth, depth::Fixed>;

  void validate() const {}

  /// L of mono points at a fixed depth (eq 2.21 stacked, eq 2.22); rows of unused points zero.
  Status interaction(const depth::Fixed& d, const Eigen::Matrix<S, 2 * N, 1>& s,
                     const std::array<bool, static_cast<std::size_t>(N)>& used,
                     Eigen::Matrix<S, 2 * N, 6>& l) const noexcept {
    // Eq 2.21 row by row, 1/Z once. The servo has checked s finite; a huge (finite) s that
    // overflows here is caught by the pseudo-inverse as non-finite input.
    const S iz = S(1) / static_cast<S>(d.z);
    if (!(static_cast<S>(d.z) >= min_interaction_depth<S>() && is_finite(iz))) {
      l.setZero();
      return Status::invalid_depth;
    }
    for (int i = 0; i < N; ++i) {
      if (!used[i]) {
        l.template middleRows<2>(2 * i).setZero();
        continue;
      }
      parallax::detail::point_rows(s(2 * i), s(2 * i + 1), iz, l.template middleRows<2>(2 * i));
    }
    return Status::ok;
  }
};

/// N points seen by a calibrated stereo rig: s = `[x_l, y_l, x_r, y_r]` per point,
/// normalized; depth by triangulation (`depth::Triangulated`).
template <class S, int N>
struct StereoPoints : Feature<StereoPoints<S, N>> {
  using Scalar = S;
  static constexpr int kGroups = N;
  static constexpr int kRowsPerGroup = 4;
  static constexpr int kCameras = 2;
  static constexpr int kPoints = N;
  static constexpr int kDim = 4 * N;
  static constexpr int kImagePoints = 2 * N;
  static_assert(N >= 1, "parallax::servo::StereoPoints: need at least one point");
  template <class Depth>
  static constexpr bool accepts_depth = std::is_same_v<Depth, depth::Triangulated>;

  StereoRig<S> rig = StereoRig<S>::parallel(S(0.1));

  void validate() const { rig.validate(); }

  /// L of stereo points with triangulated depth (eqs 2.47–2.50, 2.78–2.82); rows of unused
  /// points zero. A pair whose rays miss by more than `max_residual` gives outlier.
  Status interaction(const depth::Triangulated& d, const Eigen::Matrix<S, 4 * N, 1>& s,
                     const std::array<bool, static_cast<std::size_t>(N)>& used,
                     Eigen::Matrix<S, 4 * N, 6>& l) const noexcept {
    // The rig is checked and its optical centres formed once for all N points.
    const parallax::detail::RayOrigins<S> origins = parallax::detail::ray_origins(rig);
    if (origins.status != Status::ok) {
      l.setZero();
      return origins.status == Status::non_finite_input ? origins.status : Status::invalid_depth;
    }
    Points<S, N> p;
    for (int i = 0; i < N; ++i) {
      if (!used[i]) {
        p.col(i) = Vec3<S>(S(0), S(0), S(1));  // any valid point: its rows are zeroed below
        continue;
      }
      Vec3<S> pi;
      const Status st = d.point(rig, origins, Vec2<S>(s.template segment<2>(4 * i)),
                                Vec2<S>(s.template segment<2>(4 * i + 2)), pi);
      if (st != Status::ok) {
        l.setZero();
        return st;
      }
      p.col(i) = pi;  // finite: triangulation refuses a non-finite point
    }
    const Status st = parallax::detail::stereo_rows<S, N>(rig, velocity_twist(rig.left_T_sensor),
                                                          velocity_twist(rig.right_T_sensor), p, l);
    for (int i = 0; i < N; ++i)
      if (!used[i]) l.template middleRows<4>(4 * i).setZero();
    return st;
  }
};

}  // namespace parallax::servo
