/// @file
/// The interaction matrix of an image point (thesis eq 2.21, from eqs 2.12–2.19 with
/// erratum 1 applied to eq 2.15) and its fixed-size stacking for N points (eq 2.22,
/// erratum 13: it stacks four points, not three).
#pragma once

#include "parallax/core/types.hpp"

namespace parallax {

/// Stacked normalized features of N mono points, `[x_1, y_1, …, x_N, y_N]`.
template <class S, int N>
using MonoFeatures = Eigen::Matrix<S, 2 * N, 1>;

/// The smallest depth an interaction matrix is formed at [m]: 1 µm, as `PinholeCamera::project`'s
/// default `min_depth`. Below it 1/Z (up to 1e300 for Z = 1e-300) makes L's rows meaningless.
template <class S>
constexpr S min_interaction_depth() noexcept {
  return S(1e-6);
}

namespace detail {
/// Eq 2.21 from 1/Z, without checks: for callers that validated x, y and Z once for many
/// points (the servo's fixed-depth path).
/// Writes into `l`, a 2 × 6 matrix or block (an rvalue block of a stacked L is fine).
template <class S, class Dst>
void point_rows(S x, S y, S inverse_depth, Dst&& l) noexcept {
  l(0, 0) = -inverse_depth;  // coefficient writes: no comma-initializer type per destination
  l(0, 1) = S(0);
  l(0, 2) = x * inverse_depth;
  l(0, 3) = x * y;
  l(0, 4) = -(S(1) + x * x);
  l(0, 5) = y;
  l(1, 0) = S(0);
  l(1, 1) = -inverse_depth;
  l(1, 2) = y * inverse_depth;
  l(1, 3) = S(1) + y * y;
  l(1, 4) = -x * y;
  l(1, 5) = -x;
}

/// `point_interaction` with 1/Z given (`inverse_depth`, the caller's own 1/Z, e.g. one it
/// also divided X and Y by): the same checks, statuses and rows.
template <class S>
Status checked_point_rows(S x, S y, S Z, S inverse_depth, Eigen::Matrix<S, 2, 6>& l) noexcept {
  if (!is_finite(x) || !is_finite(y) || Z != Z) {
    l.setZero();
    return Status::non_finite_input;
  }
  if (!(Z >= min_interaction_depth<S>()) || !is_finite(Z) || !is_finite(inverse_depth)) {
    l.setZero();
    return Status::invalid_depth;
  }
  point_rows(x, y, inverse_depth, l);
  if (!all_finite(l)) {  // 1/Z is finite: x², xy or x/Z overflowed — the feature is too large
    l.setZero();
    return Status::non_finite_input;
  }
  return Status::ok;
}
}  // namespace detail

/// `L` of eq 2.21 written into `l` (see the value-returning overload below), with `l` zero
/// unless ok. The status names the cause: non_finite_input for a NaN or infinite
/// x, y or Z = NaN, and for a finite x, y so large that a row overflows (x² beyond the range);
/// invalid_depth for Z below `min_interaction_depth` (1 µm, the projection's own `min_depth`:
/// also Z ≤ 0 and denormal Z, whose 1/Z would overflow or swamp the rows) and Z = +inf.
template <class S>
Status point_interaction(S x, S y, S Z, Eigen::Matrix<S, 2, 6>& l) noexcept {
  return detail::checked_point_rows(x, y, Z, S(1) / Z, l);
}

/// `L` with `[ẋ, ẏ] = L · (v, ω)`, the twist of the camera in its own frame, for a point at
/// normalized (x, y) and depth Z [m] (eq 2.21):
///   [ −1/Z   0    x/Z   xy      −(1+x²)   y ]
///   [  0   −1/Z   y/Z   1+y²    −xy      −x ]
/// Z must be finite and ≥ 1 µm (`min_interaction_depth`); otherwise the result is zero. Use
/// the overload that returns a `Status` to tell.
template <class S>
Eigen::Matrix<S, 2, 6> point_interaction(S x, S y, S Z) noexcept {
  Eigen::Matrix<S, 2, 6> l;
  point_interaction(x, y, Z, l);
  return l;
}

/// Stacks the N point matrices (eq 2.22) into `l` (2N × 6). On the first bad point the whole
/// matrix is zeroed and that point's status returned.
template <class S, int N>
Status point_interaction(const MonoFeatures<S, N>& s, const Eigen::Matrix<S, N, 1>& depths,
                         Eigen::Matrix<S, 2 * N, 6>& l) noexcept {
  Eigen::Matrix<S, 2, 6> block;
  for (int i = 0; i < N; ++i) {
    const Status st = point_interaction(s(2 * i), s(2 * i + 1), depths(i), block);
    if (st != Status::ok) {
      l.setZero();
      return st;
    }
    l.template middleRows<2>(2 * i) = block;
  }
  return Status::ok;
}

}  // namespace parallax
