/// @file
/// Stereo marker pairs checked by triangulation: the left and right detections of one marker
/// (vision/marker_set.hpp gives them as normalized points) are used only if their rays meet
/// (`triangulate`'s residual, the same measure as the servo's `depth::Triangulated::
/// max_residual`) in front of both cameras of the calibrated rig. An inconsistent pair —
/// another object of the marker's colour in one image, a mismatch — is flagged invalid in both
/// images with its status (`outlier`, `behind_camera`, `degenerate`). `noexcept` and
/// allocation-free: for the per-frame path.
#pragma once

#include <array>
#include <vector>

#include "parallax/depth/triangulation.hpp"
#include "parallax/vision/marker_set.hpp"

namespace parallax::depth {

/// Per marker of a stereo pair: why its pair was refused (ok if used).
template <int N>
using PairStatus = std::array<Status, N>;

/// Stereo features of the first N markers seen by the left and right detectors. A pair is
/// used (both flags true) only if both markers were found, both pixels convert, and the rays
/// meet within `max_residual` (unitless, `Triangulation::residual`) in front of both cameras.
/// `pairs[i]` says why pair i was refused (stale_input: a marker not found; non_finite_input:
/// a pixel that does not convert; else the triangulation's status). Returns ok when every pair
/// is used, else the first refused pair's status.
template <int N>
Status stereo_marker_features(const std::vector<vision::Blob>& left,
                              const std::vector<vision::Blob>& right,
                              const PinholeCamera<double>& left_camera,
                              const PinholeCamera<double>& right_camera,
                              const StereoRig<double>& rig, Eigen::Matrix<double, 4 * N, 1>& s,
                              std::array<bool, 2 * N>& valid, PairStatus<N>& pairs,
                              double max_residual = 0.05,
                              vision::Centroid which = vision::Centroid::weighted) noexcept {
  PixelPoints<double, N> l, r;
  vision::detail::blob_pixels<N>(left, which, l);
  vision::detail::blob_pixels<N>(right, which, r);
  (void)stereo_features(left_camera, right_camera, l, r, s, valid);
  Status first = Status::ok;
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    Status st = Status::ok;
    const bool found_l = k < left.size() && left[k].found;
    const bool found_r = k < right.size() && right[k].found;
    if (!found_l || !found_r) {
      st = Status::stale_input;
    } else if (!valid[2 * k] || !valid[2 * k + 1]) {
      st = Status::non_finite_input;
    } else {
      st = triangulate(rig, Vec2<double>(s.template segment<2>(4 * i)),
                       Vec2<double>(s.template segment<2>(4 * i + 2)), 1e-6, max_residual)
               .status;
    }
    pairs[k] = st;
    if (st != Status::ok) {
      valid[2 * k] = valid[2 * k + 1] = false;
      s.template segment<4>(4 * i).setZero();
      if (first == Status::ok) first = st;
    }
  }
  return first;
}

}  // namespace parallax::depth

namespace parallax::vision {

// 0.1 spellings, kept for this minor version (CHANGELOG.md): the pair check triangulates, so
// it lives with the depth it computes.
template <int N>
using PairStatus [[deprecated("parallax::vision::PairStatus is now parallax::depth::PairStatus")]] =
    depth::PairStatus<N>;
template <int N>
[[deprecated(
    "parallax::vision::stereo_marker_features is now parallax::depth::stereo_marker_features "
    "(parallax/depth/marker_pairs.hpp)")]] Status
stereo_marker_features(const std::vector<Blob>& left, const std::vector<Blob>& right,
                       const PinholeCamera<double>& left_camera,
                       const PinholeCamera<double>& right_camera, const StereoRig<double>& rig,
                       Eigen::Matrix<double, 4 * N, 1>& s, std::array<bool, 2 * N>& valid,
                       depth::PairStatus<N>& pairs, double max_residual = 0.05,
                       Centroid which = Centroid::weighted) noexcept {
  return depth::stereo_marker_features<N>(left, right, left_camera, right_camera, rig, s, valid,
                                          pairs, max_residual, which);
}

}  // namespace parallax::vision
