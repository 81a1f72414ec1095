/// @file
/// Detected markers → the servo's feature vector and validity mask. The marker
/// colours of a `MarkerDetector`, in their fixed order, are the feature points 1…N; each
/// centroid goes through the camera model (`mono_features` / `stereo_features`: pixels →
/// normalized, undistorted). A marker not found in an image flags its image point invalid.
/// For a stereo pair the left and right detections of one marker are checked against the
/// calibrated rig: their rays must meet (`triangulate`'s residual, the same measure as the
/// servo's `depth::Triangulated::max_residual`) in front of both cameras; an inconsistent pair
/// — another object of the marker's colour in one image, a mismatch — is flagged invalid in
/// both images with its status (`outlier`, `behind_camera`, `degenerate`).
/// `noexcept` and allocation-free: for the per-frame path.
#pragma once

#include <array>
#include <limits>
#include <vector>

#include "parallax/camera/features.hpp"
#include "parallax/depth/triangulation.hpp"
#include "parallax/vision/markers.hpp"

namespace parallax::vision {

/// Which centroid of a `Blob` becomes the feature.
enum class Centroid : std::uint8_t {
  weighted,  ///< `u_weighted, v_weighted` (sub-pixel; the default)
  mean,      ///< `u, v`: eqs 5.1–5.2 as printed
};

namespace detail {
template <int N>
void blob_pixels(const std::vector<Blob>& blobs, Centroid which,
                 PixelPoints<double, N>& uv) noexcept {
  for (int i = 0; i < N; ++i) {
    const Blob* b =
        i < static_cast<int>(blobs.size()) ? &blobs[static_cast<std::size_t>(i)] : nullptr;
    const bool ok = b != nullptr && b->found;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    uv(0, i) = ok ? (which == Centroid::weighted ? b->u_weighted : b->u) : nan;
    uv(1, i) = ok ? (which == Centroid::weighted ? b->v_weighted : b->v) : nan;
  }
}
}  // namespace detail

/// Mono features of the first N markers of `blobs` (a detector's `blobs()`) in `camera`.
/// `valid[i]` is false for a marker not found (or whose pixel does not undistort); returns ok
/// when all N converted, else the first failure's status (`stale_input` for a marker not found).
template <int N>
Status mono_marker_features(const std::vector<Blob>& blobs, const PinholeCamera<double>& camera,
                            Eigen::Matrix<double, 2 * N, 1>& s, std::array<bool, N>& valid,
                            Centroid which = Centroid::weighted) noexcept {
  PixelPoints<double, N> uv;
  detail::blob_pixels<N>(blobs, which, uv);
  const Status st = mono_features(camera, uv, s, valid);
  for (int i = 0; i < N; ++i)
    if (i >= static_cast<int>(blobs.size()) || !blobs[static_cast<std::size_t>(i)].found)
      return Status::stale_input;
  return st;
}

/// Per marker of a stereo pair: why its pair was refused (ok if used).
template <int N>
using PairStatus = std::array<Status, N>;

/// Stereo features of the first N markers seen by the left and right detectors. A pair is
/// used (both flags true) only if both markers were found, both pixels convert, and the rays
/// meet within `max_residual` (unitless, `Triangulation::residual`) in front of both cameras.
/// `pairs[i]` says why pair i was refused. Returns ok when every pair is used, else the first
/// refused pair's status.
template <int N>
Status stereo_marker_features(const std::vector<Blob>& left, const std::vector<Blob>& right,
                              const PinholeCamera<double>& left_camera,
                              const PinholeCamera<double>& right_camera,
                              const StereoRig<double>& rig, Eigen::Matrix<double, 4 * N, 1>& s,
                              std::array<bool, 2 * N>& valid, PairStatus<N>& pairs,
                              double max_residual = 0.05,
                              Centroid which = Centroid::weighted) noexcept {
  PixelPoints<double, N> l, r;
  detail::blob_pixels<N>(left, which, l);
  detail::blob_pixels<N>(right, which, r);
  (void)stereo_features(left_camera, right_camera, l, r, s, valid);
  Status first = Status::ok;
  for (int i = 0; i < N; ++i) {
    Status st = Status::ok;
    const bool found_l =
        i < static_cast<int>(left.size()) && left[static_cast<std::size_t>(i)].found;
    const bool found_r =
        i < static_cast<int>(right.size()) && right[static_cast<std::size_t>(i)].found;
    if (!found_l || !found_r) {
      st = Status::stale_input;
    } else if (!valid[static_cast<std::size_t>(2 * i)] ||
               !valid[static_cast<std::size_t>(2 * i + 1)]) {
      st = Status::non_finite_input;
    } else {
      const Triangulation<double> t =
          triangulate(rig, Vec2<double>(s.template segment<2>(4 * i)),
                      Vec2<double>(s.template segment<2>(4 * i + 2)), 1e-6, max_residual);
      st = t.status;
    }
    pairs[static_cast<std::size_t>(i)] = st;
    if (st != Status::ok) {
      valid[static_cast<std::size_t>(2 * i)] = valid[static_cast<std::size_t>(2 * i + 1)] = false;
      s.template segment<4>(4 * i).setZero();
      if (first == Status::ok) first = st;
    }
  }
  return first;
}

}  // namespace parallax::vision
