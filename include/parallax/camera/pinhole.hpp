/// @file
/// The pinhole camera: intrinsics, pixel ↔ normalized conversion, projection of camera-frame
/// points (thesis eqs 2.10–2.11, 2.26–2.29), with optional lens distortion: OpenCV's
/// Brown–Conrady model (plumb_bob, rational, thin prism, tilt) or the equidistant fisheye.
#pragma once

#include <cmath>
#include <optional>
#include <stdexcept>

#include "parallax/camera/distortion.hpp"
#include "parallax/core/types.hpp"

namespace parallax {

/// A camera-frame point projected to the image.
template <class S>
struct Projection {
  Vec2<S> uv = Vec2<S>::Zero();  ///< pixel [px] (zero unless status is ok or outside_image)
  Vec2<S> xy = Vec2<S>::Zero();  ///< ideal normalized point X/Z, Y/Z (before distortion)
  Status status =
      Status::ok;  ///< ok, behind_camera, outside_image, invalid_depth, non_finite_input
};

/// Pinhole intrinsics: `u = fx · x_d + cx`, `v = fy · y_d + cy` with (x_d, y_d) the distorted
/// normalized point (the thesis's `fx = f*·α`, `fy = f*`, `(cx, cy) = (σ_u, σ_v)`).
/// Default-constructible with public members; call `validate()` after setting them by hand.
template <class S>
struct PinholeCamera {
  S fx = S(1), fy = S(1);     ///< focal lengths [px]
  S cx = S(0), cy = S(0);     ///< principal point [px]
  int width = 0, height = 0;  ///< image size [px]; 0 × 0 means unbounded (no outside_image)
  std::optional<BrownConrady<S>> distortion;  ///< OpenCV's model; none: ideal pinhole
  std::optional<Equidistant<S>> fisheye;      ///< the fisheye model instead (not both)

  /// Throws `std::invalid_argument` naming the bad parameter.
  void validate() const {
    if (!(is_finite(fx) && fx > S(0)) || !(is_finite(fy) && fy > S(0)) || !is_finite(S(1) / fx) ||
        !is_finite(S(1) / fy))
      throw std::invalid_argument(
          "parallax::PinholeCamera: fx and fy must be finite and > 0 [px] (and not denormal)");
    if (!is_finite(cx) || !is_finite(cy))
      throw std::invalid_argument("parallax::PinholeCamera: cx and cy must be finite [px]");
    if (width < 0 || height < 0)
      throw std::invalid_argument("parallax::PinholeCamera: width and height must be >= 0 [px]");
    if (distortion && !distortion->finite())
      throw std::invalid_argument(
          "parallax::PinholeCamera: distortion coefficients (k1 ... k6, p1, p2, s1 ... s4, "
          "tau_x, tau_y) must be finite");
    if (fisheye && !fisheye->finite())
      throw std::invalid_argument(
          "parallax::PinholeCamera: fisheye coefficients k1 ... k4 must be finite");
    if (distortion && fisheye)
      throw std::invalid_argument(
          "parallax::PinholeCamera: set distortion or fisheye, not both (one lens model)");
  }

  /// Pixel → ideal normalized point; undistorts when a model is set. On failure (non-finite
  /// pixel, undistortion not converged) it returns zero; use the overload with a `Status` to
  /// tell that apart from a real point on the optical axis.
  Vec2<S> to_normalized(const Vec2<S>& uv) const noexcept {
    Vec2<S> xy;
    to_normalized(uv, xy);
    return xy;
  }

  /// True when the intrinsics are usable: fx, fy finite and > 0, cx, cy finite (what
  /// `validate()` checks, without throwing). Every conversion checks it, so a camera
  /// whose `validate()` was never called gives invalid_argument, never ±inf.
  bool usable() const noexcept {
    return is_finite(fx) && fx > S(0) && is_finite(fy) && fy > S(0) && is_finite(cx) &&
           is_finite(cy) && is_finite(S(1) / fx) && is_finite(S(1) / fy);  // not denormal
  }

  /// Pixel → ideal normalized point with the outcome (ok, non_finite_input, not_converged,
  /// invalid_argument for unusable intrinsics).
  Status to_normalized(const Vec2<S>& uv, Vec2<S>& xy) const noexcept {
    if (!usable()) {
      xy.setZero();
      return Status::invalid_argument;
    }
    if (!all_finite(uv)) {
      xy.setZero();
      return Status::non_finite_input;
    }
    const Vec2<S> xd((uv.x() - cx) / fx, (uv.y() - cy) / fy);
    if (!all_finite(xd)) {  // a finite pixel whose offset or quotient overflows
      xy.setZero();
      return Status::non_finite_input;
    }
    if (distortion) {
      const Undistorted<S> u = distortion->undistort(xd);
      xy = u.xy;
      return u.status;
    }
    if (fisheye) {
      const Undistorted<S> u = fisheye->undistort(xd);
      xy = u.xy;
      return u.status;
    }
    xy = xd;
    return Status::ok;
  }

  /// Ideal normalized point → pixel; distorts when a model is set.
  Vec2<S> to_pixel(const Vec2<S>& xy) const noexcept {
    return pixel_of(distortion ? distortion->distort(xy) : fisheye ? fisheye->distort(xy) : xy);
  }

  /// True when the ideal normalized point is inside the lens model's one-to-one range
  /// (`BrownConrady::physical`, `Equidistant::physical`; always true without a model).
  bool physical(const Vec2<S>& xy) const noexcept {
    if (distortion) return distortion->physical(xy);
    if (fisheye) return fisheye->physical(xy);
    return true;
  }

  /// A camera-frame point [m] → pixel. Points with Z ≤ `min_depth` [m] are `behind_camera`
  /// (no pixel); points that land outside [0, width) × [0, height) keep their pixel and are
  /// flagged `outside_image`; a finite point whose X/Z (or pixel) overflows is `invalid_depth`;
  /// a point beyond the distortion model's monotonic range (`BrownConrady::physical`: past
  /// the fold, where the polynomial turns back) is `degenerate`, with no pixel; unusable
  /// intrinsics or a negative `min_depth` give `invalid_argument`.
  Projection<S> project(const Vec3<S>& p_camera, S min_depth = S(1e-6)) const noexcept {
    Projection<S> out;
    if (!usable() || !(min_depth >= S(0))) {  // a negative (or NaN) min_depth would let
      out.status = Status::invalid_argument;  // a point behind the camera through
      return out;
    }
    if (!all_finite(p_camera)) {
      out.status = Status::non_finite_input;
      return out;
    }
    if (!(p_camera.z() > min_depth)) {
      out.status = Status::behind_camera;
      return out;
    }
    out.xy = p_camera.template head<2>() / p_camera.z();
    // plumb_bob (the common case) is told apart once for both calls below.
    const bool plumb = distortion && !distortion->extended();
    if (all_finite(out.xy) && !(plumb ? distortion->physical_plumb(out.xy) : physical(out.xy))) {
      out.xy.setZero();
      out.status = Status::degenerate;
      return out;
    }
    out.uv = plumb ? pixel_of(distortion->distort_plumb(out.xy)) : to_pixel(out.xy);
    if (!all_finite(out.uv) || !all_finite(out.xy)) {  // X/Z overflowed: depth too small
      out.uv.setZero();
      out.xy.setZero();
      out.status = Status::invalid_depth;
      return out;
    }
    if (width > 0 && height > 0 &&
        !(out.uv.x() >= S(0) && out.uv.x() < S(width) && out.uv.y() >= S(0) &&
          out.uv.y() < S(height))) {
      out.status = Status::outside_image;
    }
    return out;
  }

  /// True when the pixel lies in the image (always true for an unbounded camera).
  bool contains(const Vec2<S>& uv) const noexcept {
    if (width <= 0 || height <= 0) return all_finite(uv);
    return uv.x() >= S(0) && uv.x() < S(width) && uv.y() >= S(0) && uv.y() < S(height);
  }

  /// The simulation camera that the thesis's §4.2 pixel coordinates imply: 1024 × 1024 px,
  /// fx = fy = 800 px, principal point (512, 512), no distortion. This is Corke's Machine Vision
  /// Toolbox default `CentralCamera` (f = 8 mm, 10 µm pixels) that the thesis says it simulated
  /// with (§4.2); its features (e.g. the initial square 382…641 px centred on 512) fit it.
  static PinholeCamera thesis_simulation() {
    PinholeCamera c;
    c.fx = S(800);
    c.fy = S(800);
    c.cx = S(512);
    c.cy = S(512);
    c.width = 1024;
    c.height = 1024;
    return c;
  }

  /// The Logitech C270 as calibrated in thesis Table 5.1 (Bouguet toolbox): fc, cc and kc as
  /// printed, 320 × 240 px (the resolution that the principal point (162.6, 118.9) implies).
  static PinholeCamera logitech_c270() {
    PinholeCamera c;
    c.fx = S(408.93022);
    c.fy = S(408.45085);
    c.cx = S(162.62803);
    c.cy = S(118.94100);
    c.width = 320;
    c.height = 240;
    BrownConrady<S> kc;
    kc.k1 = S(-0.01386);
    kc.k2 = S(0.17520);
    kc.p1 = S(-0.00125);
    kc.p2 = S(-0.00132);
    kc.k3 = S(0.0);
    c.distortion = kc;
    return c;
  }

 private:
  /// A distorted normalized point → pixel.
  Vec2<S> pixel_of(const Vec2<S>& xd) const noexcept {
    return Vec2<S>(fx * xd.x() + cx, fy * xd.y() + cy);
  }
};

}  // namespace parallax
