/// @file
/// Pixel points → the servo's stacked feature vector, through the camera models (pixels to
/// ideal normalized coordinates, undistorted when a model is set; design.md §1):
/// mono `[x_1, y_1, …, x_N, y_N]`, stereo `[x_l, y_l, x_r, y_r]` point after point, with the
/// validity mask in the servo's order (`Servo::Mask`: mono one flag per point; stereo image
/// point 2i left, 2i + 1 right of point i). `noexcept`, allocation-free: for the per-frame path.
#pragma once

#include <array>
#include <cstddef>

#include "parallax/camera/pinhole.hpp"

namespace parallax {

/// Pixels of N points seen by one camera, one per column [px].
template <class S, int N>
using PixelPoints = Eigen::Matrix<S, 2, N>;

namespace detail {
/// One image point: pixel (u, v) → normalized (x, y) written at `s(at)`, `s(at + 1)`, its flag
/// into `valid`; zero and false on failure, whose status is kept in `first` if it is the first.
template <class S, class Vec>
void feature_of(const PinholeCamera<S>& camera, S u, S v, Vec& s, int at, bool& valid,
                Status& first) noexcept {
  Vec2<S> xy;
  const Status st = camera.to_normalized(Vec2<S>(u, v), xy);
  valid = st == Status::ok;
  if (!valid) {
    xy.setZero();
    if (first == Status::ok) first = st;
  }
  s(at) = xy(0);
  s(at + 1) = xy(1);
}
}  // namespace detail

/// Mono features of N points from their pixels `uv` [px] in `camera`
/// (x = (u − cx)/fx, y = (v − cy)/fy, then undistorted: thesis eqs 2.10–2.11 inverted, with
/// fx = f*·α, fy = f*, (cx, cy) = (σ_u, σ_v)).
/// A point whose pixel is not finite or does not undistort is flagged false in `valid` and
/// written as zero (the servo ignores it through the mask). Returns ok when every point
/// converted, else the first failing point's status (non_finite_input or not_converged).
template <class S, int N>
Status mono_features(const PinholeCamera<S>& camera, const PixelPoints<S, N>& uv,
                     Eigen::Matrix<S, 2 * N, 1>& s,
                     std::array<bool, static_cast<std::size_t>(N)>& valid) noexcept {
  Status first = Status::ok;
  for (int i = 0; i < N; ++i)
    detail::feature_of(camera, uv(0, i), uv(1, i), s, 2 * i, valid[static_cast<std::size_t>(i)],
                       first);
  return first;
}

/// Stereo features of N points from their pixels in the left and right cameras [px]
/// (`valid` as `Servo::Mask`: 2i left, 2i + 1 right). As `mono_features` per image point.
template <class S, int N>
Status stereo_features(const PinholeCamera<S>& left, const PinholeCamera<S>& right,
                       const PixelPoints<S, N>& left_uv, const PixelPoints<S, N>& right_uv,
                       Eigen::Matrix<S, 4 * N, 1>& s,
                       std::array<bool, static_cast<std::size_t>(2 * N)>& valid) noexcept {
  Status first = Status::ok;
  for (int i = 0; i < N; ++i) {
    detail::feature_of(left, left_uv(0, i), left_uv(1, i), s, 4 * i,
                       valid[static_cast<std::size_t>(2 * i)], first);
    detail::feature_of(right, right_uv(0, i), right_uv(1, i), s, 4 * i + 2,
                       valid[static_cast<std::size_t>(2 * i + 1)], first);
  }
  return first;
}

}  // namespace parallax
