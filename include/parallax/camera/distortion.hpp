/// @file
/// Lens distortion models on normalized image coordinates: `NoDistortion` and the
/// Brown–Conrady model in OpenCV / Bouguet order and definitions (thesis Table 5.1, `kc`).
#pragma once

#include <cmath>

#include "parallax/core/types.hpp"

namespace parallax {

/// A normalized point recovered from a distorted one, with the outcome of the iteration.
template <class S>
struct Undistorted {
  Vec2<S> xy = Vec2<S>::Zero();  ///< undistorted normalized point (zero unless usable)
  Status status = Status::ok;    ///< ok, not_converged, or non_finite_input
  int iterations = 0;            ///< Newton iterations used
};

/// The identity model, for cameras without (or with already removed) distortion.
template <class S>
struct NoDistortion {
  Vec2<S> distort(const Vec2<S>& xy) const noexcept { return xy; }
  Undistorted<S> undistort(const Vec2<S>& xd) const noexcept {
    Undistorted<S> out;
    if (!all_finite(xd)) {
      out.status = Status::non_finite_input;
      return out;
    }
    out.xy = xd;
    return out;
  }
};

/// Brown–Conrady radial-tangential distortion, OpenCV / Bouguet `kc = [k1 k2 p1 p2 k3]`:
/// with r² = x² + y² and κ = 1 + k1 r² + k2 r⁴ + k3 r⁶,
///   x_d = x κ + 2 p1 x y + p2 (r² + 2x²),   y_d = y κ + p1 (r² + 2y²) + 2 p2 x y.
/// Coordinates are normalized (unitless, x = X/Z).
template <class S>
struct BrownConrady {
  S k1 = S(0), k2 = S(0), p1 = S(0), p2 = S(0), k3 = S(0);

  /// The distorted normalized point of an ideal one.
  Vec2<S> distort(const Vec2<S>& xy) const noexcept {
    const S x = xy.x(), y = xy.y();
    const S r2 = x * x + y * y;
    const S radial = S(1) + r2 * (k1 + r2 * (k2 + r2 * k3));
    return Vec2<S>(x * radial + S(2) * p1 * x * y + p2 * (r2 + S(2) * x * x),
                   y * radial + p1 * (r2 + S(2) * y * y) + S(2) * p2 * x * y);
  }

  /// ∂ distort / ∂ (x, y).
  Mat2<S> jacobian(const Vec2<S>& xy) const noexcept {
    const S x = xy.x(), y = xy.y();
    const S r2 = x * x + y * y;
    const S radial = S(1) + r2 * (k1 + r2 * (k2 + r2 * k3));
    const S dradial_dr2 = k1 + r2 * (S(2) * k2 + S(3) * r2 * k3);
    Mat2<S> j;
    j(0, 0) = radial + S(2) * x * x * dradial_dr2 + S(2) * p1 * y + S(6) * p2 * x;
    j(0, 1) = S(2) * x * y * dradial_dr2 + S(2) * p1 * x + S(2) * p2 * y;
    j(1, 0) = S(2) * x * y * dradial_dr2 + S(2) * p1 * x + S(2) * p2 * y;
    j(1, 1) = radial + S(2) * y * y * dradial_dr2 + S(6) * p1 * y + S(2) * p2 * x;
    return j;
  }

  /// Inverts `distort` by Newton's method from x = x_d. Converged when the residual
  /// ‖distort(x) − x_d‖ is below `tolerance` (normalized units; 1e-12 is ~1e-9 px at
  /// f = 800 px). Anything else — a singular Jacobian, divergence, the iteration cap — returns
  /// `Status::not_converged` with a zero point, never a silently wrong one.
  Undistorted<S> undistort(const Vec2<S>& xd, int max_iterations = 20,
                           S tolerance = default_tolerance()) const noexcept {
    Undistorted<S> out;
    if (!all_finite(xd)) {
      out.status = Status::non_finite_input;
      return out;
    }
    Vec2<S> x = xd;
    for (int it = 0; it <= max_iterations; ++it) {
      const Vec2<S> residual = distort(x) - xd;
      if (!all_finite(residual)) break;
      if (residual.norm() <= tolerance) {
        if (!physical(x)) break;  // a preimage beyond the fold: not the lens's point
        out.xy = x;
        out.iterations = it;
        return out;
      }
      if (it == max_iterations) break;
      const Mat2<S> j = jacobian(x);
      if (!(std::abs(j.determinant()) > std::numeric_limits<S>::epsilon())) break;
      x -= j.inverse() * residual;
    }
    out.status = Status::not_converged;
    out.iterations = max_iterations;
    return out;
  }

  /// True inside the model's monotonic range: the radial map r ↦ r·κ(r) is strictly
  /// increasing on [0, r] (r = ‖xy‖), and at the point the radial factor and the Jacobian
  /// determinant are positive — the region a real lens maps one-to-one. Beyond the first fold
  /// (e.g. r > 1/√(3|k1|) for k1 < 0 alone) the polynomial turns back, so `project` refuses
  /// such a point and `undistort` rejects such a preimage.
  bool physical(const Vec2<S>& xy) const noexcept {
    const S r2 = xy.squaredNorm();
    if (!is_finite(r2)) return false;
    const S radial = S(1) + r2 * (k1 + r2 * (k2 + r2 * k3));
    return radial > S(0) && monotonic_to(r2) && jacobian(xy).determinant() > S(0);
  }

  /// True when d(r κ(r))/dr = g(u) = 1 + 3 k1 u + 5 k2 u² + 7 k3 u³ (u = r²) is positive on
  /// [0, r2]: g(0) = 1, so it is checked at r2 and at the roots of g′ inside (0, r2).
  bool monotonic_to(S r2) const noexcept {
    const auto g = [this](S u) { return S(1) + u * (S(3) * k1 + u * (S(5) * k2 + u * S(7) * k3)); };
    if (!(g(r2) > S(0))) return false;
    // g′(u) = 3 k1 + 10 k2 u + 21 k3 u²
    const S a = S(21) * k3, b = S(10) * k2, c = S(3) * k1;
    S roots[2];
    int n = 0;
    if (a == S(0)) {
      if (b != S(0)) roots[n++] = -c / b;
    } else {
      const S disc = b * b - S(4) * a * c;
      if (disc >= S(0)) {
        const S sq = std::sqrt(disc);
        roots[n++] = (-b - sq) / (S(2) * a);
        roots[n++] = (-b + sq) / (S(2) * a);
      }
    }
    for (int i = 0; i < n; ++i)
      if (roots[i] > S(0) && roots[i] < r2 && !(g(roots[i]) > S(0))) return false;
    return true;
  }

  /// 1e-12 for double, 1e-6 for float (a few ε of the normalized coordinates).
  static constexpr S default_tolerance() noexcept {
    return sizeof(S) >= sizeof(double) ? S(1e-12) : S(1e-6);
  }
};

}  // namespace parallax
