/// @file
/// Scalar-templated aliases of fixed-size Eigen types and the `Status` of the control path.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace parallax {

template <class S>
using Vec2 = Eigen::Matrix<S, 2, 1>;
template <class S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S>
using Vec4 = Eigen::Matrix<S, 4, 1>;
template <class S>
using Vec6 = Eigen::Matrix<S, 6, 1>;
template <class S>
using Mat2 = Eigen::Matrix<S, 2, 2>;
template <class S>
using Mat3 = Eigen::Matrix<S, 3, 3>;
template <class S>
using Mat6 = Eigen::Matrix<S, 6, 6>;

/// Twist (v, ω) = (vx, vy, vz, ωx, ωy, ωz) [m/s, rad/s]; the frame it is expressed in is named
/// by the variable holding it (design.md §1).
template <class S>
using Twist = Vec6<S>;

/// Rigid transform `a_T_b`: maps coordinates in frame b to frame a, `p_a = a_T_b * p_b`.
template <class S>
using Pose = Eigen::Transform<S, 3, Eigen::Isometry>;

/// Outcome of a call on the control path. Every `noexcept` function that can meet bad input
/// returns one of these and, unless it is `ok`, leaves a safe (finite, usually zero) output.
enum class Status : std::uint8_t {
  ok = 0,
  invalid_depth,     ///< depth ≤ 0, too small, or non-finite
  degenerate,        ///< geometry without a unique answer (parallel rays, rank loss, ...)
  non_finite_input,  ///< a NaN or an infinity in an input
  saturated,         ///< the output was clipped to a limit (the output is still usable)
  stale_input,       ///< the input is older than its timeout
  outlier,           ///< a measurement failed the innovation gate
  not_converged,     ///< an iteration did not reach its tolerance
  behind_camera,     ///< a point is not in front of a camera
  outside_image,     ///< a point projects outside the image
  invalid_argument,  ///< a parameter out of its documented range
};

/// A short stable name of a status, for logs and error messages.
constexpr const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::ok:
      return "ok";
    case Status::invalid_depth:
      return "invalid_depth";
    case Status::degenerate:
      return "degenerate";
    case Status::non_finite_input:
      return "non_finite_input";
    case Status::saturated:
      return "saturated";
    case Status::stale_input:
      return "stale_input";
    case Status::outlier:
      return "outlier";
    case Status::not_converged:
      return "not_converged";
    case Status::behind_camera:
      return "behind_camera";
    case Status::outside_image:
      return "outside_image";
    case Status::invalid_argument:
      return "invalid_argument";
  }
  return "unknown";
}

/// True for the statuses after which the output may be used as is.
constexpr bool usable(Status s) noexcept { return s == Status::ok || s == Status::saturated; }

/// True for a finite scalar.
template <class S>
constexpr bool is_finite(S v) noexcept {
  return v - v == S(0);  // NaN and ±inf give NaN here; constexpr unlike std::isfinite
}

namespace detail {
/// True when the `n` values at `p` are all finite. Floats and doubles are read as integers: a
/// value is finite exactly when its exponent bits are not all ones (IEEE 754), so the loop is
/// an AND/compare/OR per value with no floating-point dependency chain — it vectorizes, keeps
/// working under -ffast-math, and is one function per scalar type (build cost). Other scalars
/// use v − v == 0.
template <class S>
bool finite_values(const S* p, Eigen::Index n) noexcept {
  if constexpr (std::is_same_v<S, double> || std::is_same_v<S, float>) {
    using U = std::conditional_t<std::is_same_v<S, double>, std::uint64_t, std::uint32_t>;
    constexpr U kExponent = std::is_same_v<S, double> ? U(0x7FF0000000000000ull) : U(0x7F800000u);
    U bad = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      U bits;
      std::memcpy(&bits, p + i, sizeof bits);
      bad |= U((bits & kExponent) == kExponent);
    }
    return bad == 0;
  } else {
    bool ok = true;
    for (Eigen::Index i = 0; i < n; ++i) ok &= (p[i] - p[i] == S(0));
    return ok;
  }
}
}  // namespace detail

/// True when every coefficient of `m` is finite. Build cost (docs/performance.md): Eigen's
/// `allFinite()` builds several expression types (difference, array wrapper, comparison,
/// unrolled reduction) for every matrix type it is called on, and the library calls it on
/// dozens of types. A plain matrix is therefore checked by one loop over its storage per
/// scalar type (`detail::finite_values`, exponent bits; the dynamic `allFinite()` it replaces
/// was 13 % of the stereo servo step), and any other expression by a coefficient loop.
template <class Derived>
bool all_finite(const Eigen::DenseBase<Derived>& m) noexcept {
  using S = typename Derived::Scalar;
  if constexpr (std::is_base_of_v<Eigen::PlainObjectBase<Derived>, Derived>) {
    return detail::finite_values<S>(m.derived().data(), m.size());
  } else {
    bool ok = true;
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) {
        const S v = m.derived().coeff(i, j);
        ok &= (v - v == S(0));
      }
    return ok;
  }
}

}  // namespace parallax
