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

/// Mono features of N points from their pixels `uv` [px] in `camera`. A point whose pixel is
/// not finite or does not undistort is flagged false in `valid` and written as zero (the
/// servo ignores it through the mask). Returns ok when every point converted, else the first
/// point's failure (non_finite_input or not_converged).
template <class S, int N>
Status mono_features(const PinholeCamera<S>& camera, const PixelPoints<S, N>& uv,
                     Eigen::Matrix<S, 2 * N, 1>& s,
                     std::array<bool, static_cast<std::size_t>(N)>& valid) noexcept {
  Status first = Status::ok;
  for (int i = 0; i < N; ++i) {
    Vec2<S> xy;
    const Status st = camera.to_normalized(Vec2<S>(uv(0, i), uv(1, i)), xy);
    valid[static_cast<std::size_t>(i)] = st == Status::ok;
    if (st != Status::ok) {
      xy.setZero();
      if (first == Status::ok) first = st;
    }
    s(2 * i) = xy(0);
    s(2 * i + 1) = xy(1);
  }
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
    for (int side = 0; side < 2; ++side) {
      const PinholeCamera<S>& cam = side == 0 ? left : right;
      const PixelPoints<S, N>& uv = side == 0 ? left_uv : right_uv;
      Vec2<S> xy;
      const Status st = cam.to_normalized(Vec2<S>(uv(0, i), uv(1, i)), xy);
      valid[static_cast<std::size_t>(2 * i + side)] = st == Status::ok;
      if (st != Status::ok) {
        xy.setZero();
        if (first == Status::ok) first = st;
      }
      s(4 * i + 2 * side) = xy(0);
      s(4 * i + 2 * side + 1) = xy(1);
    }
  }
  return first;
}

}  // namespace parallax
