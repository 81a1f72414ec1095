/// @file
/// Lens distortion models on normalized image coordinates: `NoDistortion`, OpenCV's
/// Brown–Conrady model with its rational, thin-prism and tilted-sensor terms (thesis Table 5.1,
/// `kc`, is its five-coefficient plumb_bob form) and the equidistant fisheye model
/// (`cv::fisheye`, ROS `equidistant`).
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

/// Newton's method for x with distort(x) = x_d, shared by the models that have a Jacobian.
/// Converged when ‖distort(x) − x_d‖ ≤ tolerance and x is in the model's physical range;
/// anything else is `not_converged` with a zero point.
template <class S, class Model>
[[gnu::noinline]] Undistorted<S> newton_undistort(const Model& m, const Vec2<S>& xd, Vec2<S> x,
                                                  int max_iterations, S tolerance) noexcept {
  Undistorted<S> out;
  if (!all_finite(xd) || !all_finite(x)) {
    out.status = Status::non_finite_input;
    return out;
  }
  for (int it = 0; it <= max_iterations; ++it) {
    const Vec2<S> residual = m.distort(x) - xd;
    if (!all_finite(residual)) break;
    if (residual.norm() <= tolerance) {
      if (!m.physical(x)) break;  // a preimage beyond the fold: not the lens's point
      out.xy = x;
      out.iterations = it;
      return out;
    }
    if (it == max_iterations) break;
    const Mat2<S> j = m.jacobian(x);
    if (!(std::abs(j.determinant()) > std::numeric_limits<S>::epsilon())) break;
    x -= j.inverse() * residual;
  }
  out.status = Status::not_converged;
  out.iterations = max_iterations;
  return out;
}

/// 1e-12 for double, 1e-6 for float (a few ε of the normalized coordinates; 1e-12 is ~1e-9 px
/// at f = 800 px).
template <class S>
constexpr S undistort_tolerance() noexcept {
  return sizeof(S) >= sizeof(double) ? S(1e-12) : S(1e-6);
}

/// OpenCV's distortion model, coefficients in OpenCV's order
/// `(k1, k2, p1, p2[, k3[, k4, k5, k6[, s1, s2, s3, s4[, τx, τy]]]])` — its 4-, 5-, 8-, 12- and
/// 14-coefficient vectors; the missing ones are 0. With r² = x² + y²:
///   κ = (1 + k1 r² + k2 r⁴ + k3 r⁶) / (1 + k4 r² + k5 r⁴ + k6 r⁶)          (rational)
///   x″ = x κ + 2 p1 x y + p2 (r² + 2x²) + s1 r² + s2 r⁴                  (thin prism s1…s4)
///   y″ = y κ + p1 (r² + 2y²) + 2 p2 x y + s3 r² + s4 r⁴
/// and the tilted sensor (τx, τy [rad]): (x_d, y_d, 1) ∝ M(τx, τy) (x″, y″, 1), with
/// M = [[R₃₃, 0, −R₁₃], [0, R₃₃, −R₂₃], [0, 0, 1]] · R and R = R_y(τy) · R_x(τx) as OpenCV
/// defines them (`cv::calibrateCamera`'s documentation). With only k1 k2 p1 p2 k3 set this is
/// plumb_bob (Brown–Conrady, Bouguet's `kc`), computed by the short path it always had; the
/// extra terms cost a test of nine zeros per call on that path (docs/performance.md). Coordinates
/// are normalized (x = X/Z). Checked against `cv2.projectPoints` / `cv2.undistortPointsIter`
/// (tests/camera).
template <class S>
struct BrownConrady {
  S k1 = S(0), k2 = S(0), p1 = S(0), p2 = S(0), k3 = S(0);
  S k4 = S(0), k5 = S(0), k6 = S(0);             ///< rational denominator
  S s1 = S(0), s2 = S(0), s3 = S(0), s4 = S(0);  ///< thin prism
  S tau_x = S(0), tau_y = S(0);                  ///< sensor tilt [rad]

  /// True when any term beyond plumb_bob (k4…k6, s1…s4, τx, τy) is set.
  bool extended() const noexcept {
    return k4 != S(0) || k5 != S(0) || k6 != S(0) || s1 != S(0) || s2 != S(0) || s3 != S(0) ||
           s4 != S(0) || tau_x != S(0) || tau_y != S(0);
  }

  /// True when every coefficient is finite.
  bool finite() const noexcept {
    const S all[] = {k1, k2, p1, p2, k3, k4, k5, k6, s1, s2, s3, s4, tau_x, tau_y};
    for (S c : all)
      if (!is_finite(c)) return false;
    return true;
  }

  /// The coefficients in OpenCV's order, `n` of them (4, 5, 8, 12 or 14).
  static BrownConrady from_opencv(const S* c, int n) noexcept {
    BrownConrady d;
    S* dst[] = {&d.k1, &d.k2, &d.p1, &d.p2, &d.k3, &d.k4,    &d.k5,
                &d.k6, &d.s1, &d.s2, &d.s3, &d.s4, &d.tau_x, &d.tau_y};
    for (int i = 0; i < n && i < 14; ++i) *dst[i] = c[i];
    return d;
  }

  /// The shortest OpenCV vector that holds every nonzero coefficient (5, 8, 12 or 14).
  int opencv_size() const noexcept {
    if (tau_x != S(0) || tau_y != S(0)) return 14;
    if (s1 != S(0) || s2 != S(0) || s3 != S(0) || s4 != S(0)) return 12;
    if (k4 != S(0) || k5 != S(0) || k6 != S(0)) return 8;
    return 5;
  }

  /// The coefficient `i` (0-based) in OpenCV's order.
  S opencv(int i) const noexcept {
    const S all[] = {k1, k2, p1, p2, k3, k4, k5, k6, s1, s2, s3, s4, tau_x, tau_y};
    return i >= 0 && i < 14 ? all[i] : S(0);
  }

  /// The distorted normalized point of an ideal one.
  Vec2<S> distort(const Vec2<S>& xy) const noexcept {
    return extended() ? distort_full(xy, nullptr) : distort_plumb(xy);
  }

  /// ∂ distort / ∂ (x, y).
  Mat2<S> jacobian(const Vec2<S>& xy) const noexcept {
    if (!extended()) return jacobian_plumb(xy);
    Mat2<S> j;
    distort_full(xy, &j);
    return j;
  }

  /// Inverts `distort` by Newton's method from x = x_d. Converged when the residual
  /// ‖distort(x) − x_d‖ is below `tolerance` (normalized units; 1e-12 is ~1e-9 px at
  /// f = 800 px). Anything else — a singular Jacobian, divergence, the iteration cap — returns
  /// `Status::not_converged` with a zero point, never a silently wrong one. Which model runs
  /// is decided once, not at every iteration.
  Undistorted<S> undistort(const Vec2<S>& xd, int max_iterations = 20,
                           S tolerance = default_tolerance()) const noexcept {
    if (extended()) return newton_undistort<S>(Full{*this}, xd, xd, max_iterations, tolerance);
    return newton_undistort<S>(Plumb{*this}, xd, xd, max_iterations, tolerance);
  }

  /// True inside the model's monotonic range: the radial map r ↦ r·κ(r) is strictly
  /// increasing on [0, r] (r = ‖xy‖), and at the point the radial factor and the Jacobian
  /// determinant are positive — the region a real lens maps one-to-one. Beyond the first fold
  /// (e.g. r > 1/√(3|k1|) for k1 < 0 alone) the polynomial turns back, so `project` refuses
  /// such a point and `undistort` rejects such a preimage. For plumb_bob the monotonicity is
  /// exact (at r² and the roots of the derivative's derivative); with the rational terms it
  /// is checked at 16 evenly spaced r² in (0, r²], the denominator positive at each.
  bool physical(const Vec2<S>& xy) const noexcept {
    if (!extended()) return physical_plumb(xy);
    const S r2 = xy.squaredNorm();
    return is_finite(r2) && physical_extended(xy, r2);
  }

  /// The plumb_bob paths alone, for a caller that has checked `!extended()` once for several
  /// calls (`PinholeCamera::project`, Newton's loop).
  bool physical_plumb(const Vec2<S>& xy) const noexcept {
    const S r2 = xy.squaredNorm();
    if (!is_finite(r2)) return false;
    const S radial = S(1) + r2 * (k1 + r2 * (k2 + r2 * k3));
    return radial > S(0) && monotonic_to(r2) && jacobian_plumb(xy).determinant() > S(0);
  }
  Vec2<S> distort_plumb(const Vec2<S>& xy) const noexcept {
    const S x = xy.x(), y = xy.y();
    const S r2 = x * x + y * y;
    const S radial = S(1) + r2 * (k1 + r2 * (k2 + r2 * k3));
    return Vec2<S>(x * radial + S(2) * p1 * x * y + p2 * (r2 + S(2) * x * x),
                   y * radial + p1 * (r2 + S(2) * y * y) + S(2) * p2 * x * y);
  }

  /// True when d(r κ(r))/dr = g(u) = 1 + 3 k1 u + 5 k2 u² + 7 k3 u³ (u = r²) is positive on
  /// [0, r2]: g(0) = 1, so it is checked at r2 and at the roots of g′ inside (0, r2).
  /// (The polynomial κ of plumb_bob; `physical` covers the rational one.)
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
  static constexpr S default_tolerance() noexcept { return undistort_tolerance<S>(); }

 private:
  /// `physical` for the extended model (r2 = ‖xy‖², finite).
  [[gnu::noinline]] bool physical_extended(const Vec2<S>& xy, S r2) const noexcept {
    if (k4 != S(0) || k5 != S(0) || k6 != S(0)) {
      for (int i = 1; i <= 16; ++i) {
        const S u = r2 * S(i) / S(16);
        const S a = S(1) + u * (k1 + u * (k2 + u * k3));
        const S b = S(1) + u * (k4 + u * (k5 + u * k6));
        const S da = k1 + u * (S(2) * k2 + u * S(3) * k3);
        const S db = k4 + u * (S(2) * k5 + u * S(3) * k6);
        // d(r κ)/dr = κ + 2u κ′(u), κ′ = (a′b − ab′)/b²; times b² > 0:
        if (!(b > S(0)) || !(a > S(0)) || !(a * b + S(2) * u * (da * b - a * db) > S(0)))
          return false;
      }
    } else {
      const S radial = S(1) + r2 * (k1 + r2 * (k2 + r2 * k3));
      if (!(radial > S(0)) || !monotonic_to(r2)) return false;
    }
    Mat2<S> j;
    distort_full(xy, &j);
    return j.determinant() > S(0);
  }

  /// plumb_bob's Jacobian alone.
  Mat2<S> jacobian_plumb(const Vec2<S>& xy) const noexcept {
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
  /// The two models as Newton sees them.
  struct Plumb {
    const BrownConrady& d;
    Vec2<S> distort(const Vec2<S>& x) const noexcept { return d.distort_plumb(x); }
    Mat2<S> jacobian(const Vec2<S>& x) const noexcept { return d.jacobian_plumb(x); }
    bool physical(const Vec2<S>& x) const noexcept { return d.physical_plumb(x); }
  };
  struct Full {
    const BrownConrady& d;
    Vec2<S> distort(const Vec2<S>& x) const noexcept { return d.distort_full(x, nullptr); }
    Mat2<S> jacobian(const Vec2<S>& x) const noexcept {
      Mat2<S> j;
      d.distort_full(x, &j);
      return j;
    }
    bool physical(const Vec2<S>& x) const noexcept { return d.physical(x); }
  };

  /// The whole model, and its Jacobian into `j` when given.
  [[gnu::noinline]] Vec2<S> distort_full(const Vec2<S>& xy, Mat2<S>* j) const noexcept {
    const S x = xy.x(), y = xy.y();
    const S r2 = x * x + y * y;
    const S a = S(1) + r2 * (k1 + r2 * (k2 + r2 * k3));
    const S b = S(1) + r2 * (k4 + r2 * (k5 + r2 * k6));
    const S kappa = a / b;
    const S px = s1 + r2 * s2, py = s3 + r2 * s4;  // prism terms over r²
    const Vec2<S> d2(x * kappa + S(2) * p1 * x * y + p2 * (r2 + S(2) * x * x) + r2 * px,
                     y * kappa + p1 * (r2 + S(2) * y * y) + S(2) * p2 * x * y + r2 * py);
    Mat2<S> jd;
    if (j) {
      const S da = k1 + r2 * (S(2) * k2 + S(3) * r2 * k3);
      const S db = k4 + r2 * (S(2) * k5 + S(3) * r2 * k6);
      const S dkappa = (da * b - a * db) / (b * b);    // dκ/dr²
      const S dpx = px + r2 * s2, dpy = py + r2 * s4;  // d(r² p)/dr²
      jd(0, 0) = kappa + S(2) * x * x * dkappa + S(2) * p1 * y + S(6) * p2 * x + S(2) * x * dpx;
      jd(0, 1) = S(2) * x * y * dkappa + S(2) * p1 * x + S(2) * p2 * y + S(2) * y * dpx;
      jd(1, 0) = S(2) * x * y * dkappa + S(2) * p1 * x + S(2) * p2 * y + S(2) * x * dpy;
      jd(1, 1) = kappa + S(2) * y * y * dkappa + S(6) * p1 * y + S(2) * p2 * x + S(2) * y * dpy;
    }
    if (tau_x == S(0) && tau_y == S(0)) {
      if (j) *j = jd;
      return d2;
    }
    const Mat3<S> m = tilt();
    const Vec3<S> v = m * Vec3<S>(d2.x(), d2.y(), S(1));
    const S w = v.z() != S(0) ? S(1) / v.z() : S(1);  // OpenCV's rule for a zero third row
    if (j) {
      Mat2<S> jt;  // ∂(v₀/v₂, v₁/v₂)/∂(x″, y″)
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) jt(r, c) = (m(r, c) - v(r) * w * m(2, c)) * w;
      *j = jt * jd;
    }
    return Vec2<S>(v.x() * w, v.y() * w);
  }

  /// M(τx, τy) of the tilted-sensor model (see the class comment).
  Mat3<S> tilt() const noexcept {
    const S cx = std::cos(tau_x), sx = std::sin(tau_x), cy = std::cos(tau_y), sy = std::sin(tau_y);
    Mat3<S> rx, ry;
    rx << S(1), S(0), S(0), S(0), cx, sx, S(0), -sx, cx;
    ry << cy, S(0), -sy, S(0), S(1), S(0), sy, S(0), cy;
    const Mat3<S> r = ry * rx;
    Mat3<S> proj;
    proj << r(2, 2), S(0), -r(0, 2), S(0), r(2, 2), -r(1, 2), S(0), S(0), S(1);
    return proj * r;
  }
};

/// The equidistant fisheye model of `cv::fisheye` and of ROS's `equidistant` camera_info,
/// coefficients k1…k4: with r = ‖(x, y)‖ and θ = atan r,
///   θ_d = θ (1 + k1 θ² + k2 θ⁴ + k3 θ⁶ + k4 θ⁸),   (x_d, y_d) = (θ_d / r) (x, y).
/// (OpenCV's fisheye skew α is not modelled: the camera has no skew.) Checked against
/// `cv2.fisheye.projectPoints` / `cv2.fisheye.undistortPoints` (tests/camera).
template <class S>
struct Equidistant {
  S k1 = S(0), k2 = S(0), k3 = S(0), k4 = S(0);

  /// True when every coefficient is finite.
  bool finite() const noexcept {
    return is_finite(k1) && is_finite(k2) && is_finite(k3) && is_finite(k4);
  }

  /// θ_d(θ) and its derivative.
  S theta_d(S t, S* derivative = nullptr) const noexcept {
    const S t2 = t * t;
    if (derivative)
      *derivative = S(1) + t2 * (S(3) * k1 + t2 * (S(5) * k2 + t2 * (S(7) * k3 + t2 * S(9) * k4)));
    return t * (S(1) + t2 * (k1 + t2 * (k2 + t2 * (k3 + t2 * k4))));
  }

  /// The distorted normalized point of an ideal one.
  Vec2<S> distort(const Vec2<S>& xy) const noexcept { return xy * scale(xy.norm()); }

  /// ∂ distort / ∂ (x, y) = s I + (ds/dr / r) x xᵀ, s = θ_d / r.
  Mat2<S> jacobian(const Vec2<S>& xy) const noexcept {
    const S r = xy.norm();
    S ds_over_r;
    if (r < S(1e-4)) {
      // s(r) = 1 + (k1 − 1/3) r² + O(r⁴), so (ds/dr)/r → 2 (k1 − 1/3).
      ds_over_r = S(2) * (k1 - S(1) / S(3));
    } else {
      S dtd = S(0);
      const S t = std::atan(r);
      const S td = theta_d(t, &dtd);
      const S ds = (dtd / (S(1) + r * r) * r - td) / (r * r);
      ds_over_r = ds / r;
    }
    return scale(r) * Mat2<S>::Identity() + ds_over_r * xy * xy.transpose();
  }

  /// Inverts `distort`: θ from θ_d = ‖x_d‖ by Newton's method in one variable, then
  /// x = (tan θ / θ_d) x_d. `not_converged` with a zero point when θ_d has no preimage in the
  /// model's monotonic range, θ < π/2.
  [[gnu::noinline]] Undistorted<S> undistort(
      const Vec2<S>& xd, int max_iterations = 20,
      S tolerance = undistort_tolerance<S>()) const noexcept {
    Undistorted<S> out;
    if (!all_finite(xd)) {
      out.status = Status::non_finite_input;
      return out;
    }
    const S rd = xd.norm();
    if (rd == S(0)) return out;  // the axis maps to itself
    S t = rd < S(1.5) ? rd : S(1.5);
    for (int it = 0; it <= max_iterations; ++it) {
      S dtd = S(0);
      const S res = theta_d(t, &dtd) - rd;
      if (!is_finite(res)) break;
      if (std::abs(res) <= tolerance) {
        const Vec2<S> x = xd * (std::tan(t) / rd);
        if (!all_finite(x) || !physical(x)) break;
        out.xy = x;
        out.iterations = it;
        return out;
      }
      if (it == max_iterations || !(dtd > std::numeric_limits<S>::epsilon())) break;
      t -= res / dtd;
      if (!(t > S(0))) t = rd * S(0.5);
    }
    out.status = Status::not_converged;
    out.iterations = max_iterations;
    return out;
  }

  /// True when θ_d(θ) increases on [0, θ] (checked at 16 evenly spaced θ) for θ = atan ‖xy‖.
  [[gnu::noinline]] bool physical(const Vec2<S>& xy) const noexcept {
    const S r = xy.norm();
    if (!is_finite(r)) return false;
    const S t = std::atan(r);
    for (int i = 1; i <= 16; ++i) {
      S dtd = S(0);
      theta_d(t * S(i) / S(16), &dtd);
      if (!(dtd > S(0))) return false;
    }
    return true;
  }

 private:
  S scale(S r) const noexcept {
    if (r < S(1e-8)) return S(1);
    return theta_d(std::atan(r)) / r;
  }
};

}  // namespace parallax
