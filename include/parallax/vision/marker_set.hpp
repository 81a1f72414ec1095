/// @file
/// Detected markers → the servo's feature vector and validity mask. The marker
/// colours of a `MarkerDetector`, in their fixed order, are the feature points 1…N; each
/// centroid goes through the camera model (`mono_features` / `stereo_features`: pixels →
/// normalized, undistorted). A marker not found in an image flags its image point invalid.
/// The check of a stereo pair by triangulation (`depth::stereo_marker_features`) is depth's,
/// in depth/marker_pairs.hpp. `noexcept` and allocation-free: for the per-frame path.
#pragma once

#include <array>
#include <limits>
#include <vector>

#include "parallax/camera/features.hpp"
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

}  // namespace parallax::vision
