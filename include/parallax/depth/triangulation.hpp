/// @file
/// Depth from stereo: triangulation for any calibrated rig (midpoint of the common
/// perpendicular), its first-order covariance from pixel noise, the parallel rig's disparity
/// shortcut (thesis eqs 2.42–2.44, 2.51), and the thesis's verged closed form (eqs 2.68–2.77
/// with errata 6, 7 and 8). Every estimator returns `valid = false` and a zero point — never
/// inf or NaN — for zero or negative disparity, points behind a camera, (near-)parallel rays
/// and non-finite input.
#pragma once

#include <cmath>
#include <limits>
#include <stdexcept>

#include "parallax/camera/pinhole.hpp"
#include "parallax/camera/stereo_rig.hpp"
#include "parallax/core/types.hpp"

namespace parallax {

/// A triangulated point in {S} [m]. `valid` is false (and `point` zero) unless `status` is ok.
template <class S>
struct Triangulation {
  Vec3<S> point = Vec3<S>::Zero();
  bool valid = false;
  Status status = Status::degenerate;  ///< ok, behind_camera, degenerate, non_finite_input,
                                       ///< outlier, invalid_argument (no baseline)
  /// How far the two rays miss each other: the length of their common perpendicular divided
  /// by the mean depth of its ends — unitless, about the disagreement of the two images in
  /// normalized coordinates (a pixel offset δ off the epipolar line gives ≈ δ/f). Set
  /// whenever the rays could be intersected (also when refused as an outlier); 0 otherwise.
  S residual = S(0);
};

/// First-order covariance of a triangulated point [m²] and the estimator's Jacobian with
/// respect to the normalized measurements `[x_l, y_l, x_r, y_r]`.
template <class S>
struct TriangulationCovariance {
  Mat3<S> covariance = Mat3<S>::Zero();
  Eigen::Matrix<S, 3, 4> jacobian = Eigen::Matrix<S, 3, 4>::Zero();
  Status status = Status::degenerate;
};

namespace detail {

template <class S>
constexpr S parallel_ray_tolerance() noexcept {
  // Rays count as parallel when sin²(angle between them) is below this: about 1.5e-7 rad for
  // double (a point ~500 km away on an 8 cm baseline), 3e-3 rad for float.
  return S(100) * std::numeric_limits<S>::epsilon();
}

/// The midpoint triangulation and the quantities its Jacobian needs.
template <class S>
struct Midpoint {
  Vec3<S> cl, cr, dl, dr, w0;
  S a, b, c, d, e, denom, s, t;
  Status status = Status::degenerate;
  /// A failed midpoint: everything zero but the status.
  static Midpoint failed(Status why) noexcept {
    Midpoint m;
    m.cl.setZero();
    m.cr.setZero();
    m.dl.setZero();
    m.dr.setZero();
    m.w0.setZero();
    m.a = m.b = m.c = m.d = m.e = m.denom = m.s = m.t = S(0);
    m.status = why;
    return m;
  }
};

/// What the midpoint needs of the rig alone, formed once for all the points of one rig: the
/// optical centres in {S} (c_c = −Rᵀ t for c_T_s = [R t]) and their difference. `status` is
/// non_finite_input for a non-finite rig, invalid_argument for coincident centres (closer than
/// `StereoRig::min_baseline`, e.g. a default-constructed rig), else ok.
template <class S>
struct RayOrigins {
  Vec3<S> cl, cr, w0;
  Status status = Status::invalid_argument;
};

template <class S>
RayOrigins<S> ray_origins(const StereoRig<S>& rig) noexcept {
  RayOrigins<S> o;
  if (!all_finite(rig.left_T_sensor.matrix()) || !all_finite(rig.right_T_sensor.matrix())) {
    o.status = Status::non_finite_input;
    return o;
  }
  const Eigen::Matrix<S, 4, 4>& ml = rig.left_T_sensor.matrix();
  const Eigen::Matrix<S, 4, 4>& mr = rig.right_T_sensor.matrix();
  for (int i = 0; i < 3; ++i) {
    o.cl(i) = -(ml(0, i) * ml(0, 3) + ml(1, i) * ml(1, 3) + ml(2, i) * ml(2, 3));
    o.cr(i) = -(mr(0, i) * mr(0, 3) + mr(1, i) * mr(1, 3) + mr(2, i) * mr(2, 3));
    o.w0(i) = o.cl(i) - o.cr(i);
  }
  const S bmin = StereoRig<S>::min_baseline();
  const S w2 = o.w0(0) * o.w0(0) + o.w0(1) * o.w0(1) + o.w0(2) * o.w0(2);
  o.status = w2 >= bmin * bmin ? Status::ok : Status::invalid_argument;
  return o;
}

/// The midpoint of one pair on a rig whose `origins` are ok (the rig is then finite).
template <class S>
Midpoint<S> midpoint(const StereoRig<S>& rig, const RayOrigins<S>& origins, const Vec2<S>& xy_l,
                     const Vec2<S>& xy_r, S min_depth) noexcept {
  if (!all_finite(xy_l) || !all_finite(xy_r)) return Midpoint<S>::failed(Status::non_finite_input);
  Midpoint<S> m;
  // Ray of camera c in {S}: c_c + λ d_c with d_c = s_R_c (x, y, 1); λ is the depth in camera c.
  // With c_T_s = [R t]: s_R_c = Rᵀ. Scalar loops (build cost).
  const Eigen::Matrix<S, 4, 4>& ml = rig.left_T_sensor.matrix();
  const Eigen::Matrix<S, 4, 4>& mr = rig.right_T_sensor.matrix();
  m.cl = origins.cl;
  m.cr = origins.cr;
  m.w0 = origins.w0;
  for (int i = 0; i < 3; ++i) {
    m.dl(i) = ml(0, i) * xy_l(0) + ml(1, i) * xy_l(1) + ml(2, i);
    m.dr(i) = mr(0, i) * xy_r(0) + mr(1, i) * xy_r(1) + mr(2, i);
  }
  const auto dot = [](const Vec3<S>& u, const Vec3<S>& w) {
    return u(0) * w(0) + u(1) * w(1) + u(2) * w(2);
  };
  m.a = dot(m.dl, m.dl);
  m.b = dot(m.dl, m.dr);
  m.c = dot(m.dr, m.dr);
  m.d = dot(m.dl, m.w0);
  m.e = dot(m.dr, m.w0);
  m.denom = m.a * m.c - m.b * m.b;  // |d_l|² |d_r|² sin²(angle)
  if (!(m.denom > parallel_ray_tolerance<S>() * m.a * m.c))
    return Midpoint<S>::failed(Status::degenerate);
  m.s = (m.b * m.e - m.c * m.d) / m.denom;
  m.t = (m.a * m.e - m.b * m.d) / m.denom;
  if (!(m.s > min_depth) || !(m.t > min_depth)) return Midpoint<S>::failed(Status::behind_camera);
  m.status = Status::ok;
  return m;
}

template <class S>
Midpoint<S> midpoint(const StereoRig<S>& rig, const Vec2<S>& xy_l, const Vec2<S>& xy_r,
                     S min_depth) noexcept {
  if (!all_finite(xy_l) || !all_finite(xy_r)) return Midpoint<S>::failed(Status::non_finite_input);
  const RayOrigins<S> o = ray_origins(rig);
  if (o.status != Status::ok) return Midpoint<S>::failed(o.status);
  return midpoint(rig, o, xy_l, xy_r, min_depth);
}

template <class S>
Triangulation<S> invalid(Status st) noexcept {
  Triangulation<S> t;
  t.status = st;
  return t;
}

/// `triangulate` from its midpoint.
template <class S>
Triangulation<S> triangulate_from(const Midpoint<S>& m, S max_residual) noexcept {
  if (m.status != Status::ok) return invalid<S>(m.status);
  Triangulation<S> out;
  S gap2 = S(0);
  for (int i = 0; i < 3; ++i) {
    const S pl = m.cl(i) + m.s * m.dl(i), pr = m.cr(i) + m.t * m.dr(i);
    out.point(i) = S(0.5) * (pl + pr);
    gap2 += (pl - pr) * (pl - pr);
  }
  if (!all_finite(out.point) || !is_finite(gap2)) return invalid<S>(Status::degenerate);
  const S residual = std::sqrt(gap2) / (S(0.5) * (m.s + m.t));
  if (!(residual <= max_residual)) {  // also refuses a NaN max_residual
    Triangulation<S> bad = invalid<S>(Status::outlier);
    bad.residual = is_finite(residual) ? residual : std::numeric_limits<S>::max();
    return bad;
  }
  out.residual = residual;
  out.valid = true;
  out.status = Status::ok;
  return out;
}
}  // namespace detail

/// Triangulates one point seen at ideal normalized coordinates `xy_left`, `xy_right` by a
/// calibrated rig; the result is in {S} [m].
///
/// Method: the midpoint of the common perpendicular of the two rays. It is exact on noise-free
/// data for any rig, closed-form and branch-light (≈ 60 flops, no iteration), smooth in the
/// measurements — so its first-order covariance below is exact to first order — and for the
/// rigs of this library, where both cameras see the point at similar depth, its noise is
/// within a few per cent of the optimal (Hartley–Sturm) estimate. Invalid (see `status`) when
/// the rays are parallel to `parallel_ray_tolerance` (zero disparity), when the closest points
/// are not at depth > `min_depth` [m] in both cameras (negative disparity, behind a camera), or
/// on non-finite input; `outlier` (with `residual` set) when the rays miss each other by more
/// than `max_residual` (see `Triangulation::residual`: the pair is not one point — off the
/// epipolar line, a mismatched marker). The servo's `depth::Triangulated` passes 0.05.
/// Which calls check the epipolar agreement: called directly with the default `max_residual`
/// (∞), none — a pair 240 px off the epipolar line is `ok`, with its `residual` telling; the
/// servo's triangulated depth (0.05) and the marker path (`depth::stereo_marker_features`,
/// 0.05) do. A rig whose optical centres coincide (closer than
/// `StereoRig::min_baseline`, e.g. default-constructed) is `invalid_argument`.
template <class S>
Triangulation<S> triangulate(const StereoRig<S>& rig, const Vec2<S>& xy_left,
                             const Vec2<S>& xy_right, S min_depth = S(1e-6),
                             S max_residual = std::numeric_limits<S>::infinity()) noexcept {
  return detail::triangulate_from(detail::midpoint(rig, xy_left, xy_right, min_depth),
                                  max_residual);
}

/// First-order covariance of `triangulate`'s point: `Σ = J diag(σ²) Jᵀ`, with J its exact
/// Jacobian with respect to `[x_l, y_l, x_r, y_r]` and `sigma_normalized` their standard
/// deviations (normalized units: a pixel σ divided by fx or fy).
template <class S>
TriangulationCovariance<S> triangulation_covariance(const StereoRig<S>& rig, const Vec2<S>& xy_left,
                                                    const Vec2<S>& xy_right,
                                                    const Vec4<S>& sigma_normalized,
                                                    S min_depth = S(1e-6)) noexcept {
  TriangulationCovariance<S> out;
  const detail::Midpoint<S> m = detail::midpoint(rig, xy_left, xy_right, min_depth);
  if (m.status != Status::ok || !all_finite(sigma_normalized)) {
    out.status = m.status != Status::ok ? m.status : Status::non_finite_input;
    return out;
  }
  const Mat3<S> s_R_l = rig.left_T_sensor.linear().transpose();
  const Mat3<S> s_R_r = rig.right_T_sensor.linear().transpose();
  for (int k = 0; k < 4; ++k) {
    // A measurement moves one ray direction: δd_c = s_R_c e_x or s_R_c e_y.
    const bool left = k < 2;
    const Vec3<S> dd = (left ? s_R_l : s_R_r).col(k % 2);
    const Vec3<S> ddl = left ? dd : Vec3<S>::Zero();
    const Vec3<S> ddr = left ? Vec3<S>::Zero() : dd;
    const S da = S(2) * m.dl.dot(ddl);
    const S db = ddl.dot(m.dr) + m.dl.dot(ddr);
    const S dc = S(2) * m.dr.dot(ddr);
    const S dd_ = ddl.dot(m.w0);
    const S de = ddr.dot(m.w0);
    const S ddenom = da * m.c + m.a * dc - S(2) * m.b * db;
    const S ds = ((db * m.e + m.b * de - dc * m.d - m.c * dd_) - m.s * ddenom) / m.denom;
    const S dt = ((da * m.e + m.a * de - db * m.d - m.b * dd_) - m.t * ddenom) / m.denom;
    out.jacobian.col(k) = S(0.5) * (ds * m.dl + m.s * ddl + dt * m.dr + m.t * ddr);
  }
  out.covariance.noalias() =
      out.jacobian * sigma_normalized.cwiseAbs2().asDiagonal() * out.jacobian.transpose();
  if (!all_finite(out.covariance)) {
    out = TriangulationCovariance<S>{};
    return out;
  }
  out.status = Status::ok;
  return out;
}

/// Convenience: the covariance for isotropic pixel noise `sigma_px` [px] in both cameras.
template <class S>
TriangulationCovariance<S> triangulation_covariance(const StereoRig<S>& rig,
                                                    const PinholeCamera<S>& left,
                                                    const PinholeCamera<S>& right,
                                                    const Vec2<S>& xy_left, const Vec2<S>& xy_right,
                                                    S sigma_px) noexcept {
  const Vec4<S> sigma(sigma_px / left.fx, sigma_px / left.fy, sigma_px / right.fx,
                      sigma_px / right.fy);
  return triangulation_covariance(rig, xy_left, xy_right, sigma);
}

/// The parallel rig's disparity shortcut (eqs 2.42–2.44): with a = x_l − x_r,
/// `X = b/2 · (x_l + x_r)/a`, `Y = b · ȳ / a` (ȳ the mean of y_l and y_r, which eq 2.43 says
/// are equal), `Z = b/a`. Only for a parallel rig of baseline b [m] (`StereoRig::parallel`).
/// Invalid for a ≤ `min_disparity` (zero or negative disparity: invalid_depth), non-finite
/// input or a disparity that overflows (non_finite_input), and a baseline below
/// `StereoRig::min_baseline()` or a negative or NaN `min_disparity` (invalid_argument: it
/// would accept points behind the rig).
template <class S>
Triangulation<S> triangulate_disparity(const Vec2<S>& xy_left, const Vec2<S>& xy_right, S baseline,
                                       S min_disparity = S(1e-9)) noexcept {
  if (!all_finite(xy_left) || !all_finite(xy_right) || !is_finite(baseline))
    return detail::invalid<S>(Status::non_finite_input);
  if (!(baseline >= StereoRig<S>::min_baseline()) || !(min_disparity >= S(0)))
    return detail::invalid<S>(Status::invalid_argument);
  const S a = xy_left.x() - xy_right.x();
  if (!is_finite(a)) return detail::invalid<S>(Status::non_finite_input);
  if (!(a > min_disparity)) return detail::invalid<S>(Status::invalid_depth);
  Triangulation<S> out;
  const S z = baseline / a;
  out.point = Vec3<S>(S(0.5) * (xy_left.x() + xy_right.x()) * z,
                      S(0.5) * (xy_left.y() + xy_right.y()) * z, z);
  if (!all_finite(out.point)) return detail::invalid<S>(Status::invalid_depth);
  out.valid = true;
  out.status = Status::ok;
  return out;
}

/// Depth from a pixel disparity (eq 2.51): `Z = b · f / (u_l − u_r)` [m] for a parallel rig,
/// f = fx [px]. Returns 0 and a status otherwise: invalid_depth for a disparity ≤
/// `min_disparity_px` or a depth that over- or underflows; non_finite_input for non-finite
/// input or a disparity that overflows (u_l − u_r beyond the double range); invalid_argument
/// for b or fx not > 0, or a negative or NaN `min_disparity_px`.
template <class S>
S disparity_depth(S u_left, S u_right, S baseline, S fx, Status* status = nullptr,
                  S min_disparity_px = S(1e-6)) noexcept {
  Status st = Status::ok;
  S z = S(0);
  const S disparity = u_left - u_right;
  if (!is_finite(u_left) || !is_finite(u_right) || !is_finite(baseline) || !is_finite(fx)) {
    st = Status::non_finite_input;
  } else if (!(baseline > S(0)) || !(fx > S(0)) || !(min_disparity_px >= S(0))) {
    st = Status::invalid_argument;
  } else if (!is_finite(disparity)) {
    st = Status::non_finite_input;
  } else if (!(disparity > min_disparity_px)) {
    st = Status::invalid_depth;
  } else {
    z = baseline * fx / disparity;
    if (!is_finite(z) || !(z > S(0))) {  // overflow of b·f over a tiny disparity, or underflow
      z = S(0);
      st = Status::invalid_depth;
    }
  }
  if (status) *status = st;
  return z;
}

/// The thesis's verged closed form, which also recovers the vergence angle.
template <class S>
struct VergedClosedForm {
  Triangulation<S> result;
  S theta = S(0);  ///< θ estimated from the images (eq 2.68) [rad]
};

/// The thesis's "θ unknown" estimator for a verged rig of baseline b [m] (eqs 2.68–2.77):
/// θ = atan((y_r − y_l)/(x_r y_l + x_l y_r)) (2.68); with
/// A = (y_r² − y_l²) − ((x_r y_l)² − (x_l y_r)²) (2.75),
/// X_l = b/sin θ · x_l y_r (y_r − y_l)/A (2.69), Z_l = b/sin θ · y_r (y_r − y_l)/A (2.70),
/// Y = b/sin θ · y_r y_l (y_r − y_l)/A (2.73), Z = b y_r y_l (x_r + x_l)/A (2.77), and
/// X = X_l cos θ + Z_l sin θ − b/2 (eq 2.62; erratum 7: eq 2.74's X is wrong).
/// Singular at y_l = y_r = 0 (erratum 8): any point with |y_l| or |y_r| below `min_abs_y`, or
/// with y_l and y_r of opposite sign, is reported invalid (degenerate), as is |θ| too small to
/// divide by (a parallel rig: use `triangulate_disparity`). When the rig is calibrated, prefer
/// `triangulate` with the known extrinsics.
template <class S>
VergedClosedForm<S> triangulate_verged_closed_form(const Vec2<S>& xy_left, const Vec2<S>& xy_right,
                                                   S baseline, S min_abs_y = S(1e-3)) noexcept {
  VergedClosedForm<S> out;
  if (!all_finite(xy_left) || !all_finite(xy_right) || !is_finite(baseline)) {
    out.result = detail::invalid<S>(Status::non_finite_input);
    return out;
  }
  if (!(baseline > S(0))) {
    out.result = detail::invalid<S>(Status::invalid_argument);
    return out;
  }
  const S xl = xy_left.x(), yl = xy_left.y(), xr = xy_right.x(), yr = xy_right.y();
  if (!(std::abs(yl) >= min_abs_y) || !(std::abs(yr) >= min_abs_y) || yl * yr <= S(0)) {
    out.result = detail::invalid<S>(Status::degenerate);
    return out;
  }
  const S theta = std::atan((yr - yl) / (xr * yl + xl * yr));
  const S sin_t = std::sin(theta);
  const S a = (yr * yr - yl * yl) - ((xr * yl) * (xr * yl) - (xl * yr) * (xl * yr));
  const S tiny = S(1e3) * std::numeric_limits<S>::epsilon();
  if (!is_finite(theta) || !(std::abs(sin_t) > tiny) || !(std::abs(a) > tiny * tiny)) {
    out.result = detail::invalid<S>(Status::degenerate);
    return out;
  }
  const S k = baseline / sin_t * (yr - yl) / a;
  const S x_l = k * xl * yr;
  const S z_l = k * yr;
  const S z_r = k * yl;  // eq 2.72
  if (!(z_l > S(0)) || !(z_r > S(0))) {
    out.result = detail::invalid<S>(Status::behind_camera);
    return out;
  }
  Vec3<S> p(x_l * std::cos(theta) + z_l * sin_t - baseline / S(2), k * yr * yl,
            baseline * yr * yl * (xr + xl) / a);
  if (!all_finite(p) || !(p.z() > S(0))) {
    out.result = detail::invalid<S>(Status::degenerate);
    return out;
  }
  out.theta = theta;
  out.result.point = p;
  out.result.valid = true;
  out.result.status = Status::ok;
  return out;
}

namespace depth {
/// Servo depth policy: each point's depth from stereo triangulation with the rig's known
/// extrinsics (`parallax::triangulate`), every cycle; points nearer than `min_depth` [m] in
/// either camera are invalid.
struct Triangulated {
  double min_depth = 0.01;
  /// The largest `Triangulation::residual` accepted (≈ 40 px off the epipolar line at
  /// f = 800 px); a point whose rays miss by more is refused (status outlier). The servo
  /// triangulates *predicted* features, and independent per-image-point filters disagree by up
  /// to ≈ 0.03 in the thesis's verged grasp with the EKF / UKF (test_thesis fails at 0.02), so
  /// the bound sits above that; measured pairs can be held to a tighter one.
  double max_residual = 0.05;
  void validate() const {
    if (!(std::isfinite(min_depth) && min_depth > 0))
      throw std::invalid_argument(
          "parallax::depth::Triangulated: min_depth must be finite and > 0 [m]");
    if (!(max_residual > 0))
      throw std::invalid_argument(
          "parallax::depth::Triangulated: max_residual must be > 0 (+inf: no check)");
  }
  /// The point in {S} [m] of one stereo pair of normalized image points, with this policy's
  /// bounds. Returns ok, or why not: non_finite_input, outlier (rays miss by more than
  /// `max_residual`), or invalid_depth (behind, too near, parallel rays); `p` then unchanged.
  template <class S>
  Status point(const StereoRig<S>& rig, const Vec2<S>& xy_left, const Vec2<S>& xy_right,
               Vec3<S>& p) const noexcept {
    return result(triangulate(rig, xy_left, xy_right, static_cast<S>(min_depth),
                              static_cast<S>(max_residual)),
                  p);
  }
  /// `point` for one of several pairs on the same rig, its `origins` formed once
  /// (`parallax::detail::ray_origins(rig)`, status ok). The same arithmetic, the same result.
  template <class S>
  Status point(const StereoRig<S>& rig, const parallax::detail::RayOrigins<S>& origins,
               const Vec2<S>& xy_left, const Vec2<S>& xy_right, Vec3<S>& p) const noexcept {
    return result(
        parallax::detail::triangulate_from(
            parallax::detail::midpoint(rig, origins, xy_left, xy_right, static_cast<S>(min_depth)),
            static_cast<S>(max_residual)),
        p);
  }

 private:
  template <class S>
  static Status result(const Triangulation<S>& t, Vec3<S>& p) noexcept {
    if (!t.valid)
      return t.status == Status::non_finite_input || t.status == Status::outlier
                 ? t.status
                 : Status::invalid_depth;
    p = t.point;
    return Status::ok;
  }
};
}  // namespace depth

}  // namespace parallax
