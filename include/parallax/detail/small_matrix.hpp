/// @file
/// Small dense kernels for fixed-size symmetric matrices (K ≤ ~12), written as plain runtime
/// loops: a Cholesky factorization, the inverse of its triangular factor, and a cyclic Jacobi
/// eigen-decomposition. Not public API. They exist for build cost (docs/performance.md,
/// "Build cost"): Eigen's `LLT` and `SelfAdjointEigenSolver` at 6 × 6 cost 1–6 s of compile
/// time per translation unit through their blocked, expression-template paths, while these
/// loops instantiate in milliseconds and run as fast at these sizes.
#pragma once

#include <cmath>
#include <limits>

#include "parallax/core/types.hpp"

namespace parallax::detail {

/// In-place Cholesky `G = C Cᵀ` of a symmetric matrix (only its lower triangle is read); on
/// return the lower triangle holds C and the strict upper triangle is zero. False (and `g`
/// unspecified) when a pivot is not positive and finite, i.e. G is not numerically positive
/// definite.
template <class S, int K>
bool cholesky_in_place(Eigen::Matrix<S, K, K>& g) noexcept {
  for (int j = 0; j < K; ++j) {
    S d = g(j, j);
    for (int k = 0; k < j; ++k) d -= g(j, k) * g(j, k);
    if (!(d > S(0)) || !is_finite(d)) return false;
    const S c = std::sqrt(d);
    g(j, j) = c;
    const S ic = S(1) / c;
    for (int i = j + 1; i < K; ++i) {
      S s = g(i, j);
      for (int k = 0; k < j; ++k) s -= g(i, k) * g(j, k);
      g(i, j) = s * ic;
    }
    for (int i = 0; i < j; ++i) g(i, j) = S(0);
  }
  return true;
}

/// The inverse of a lower-triangular matrix with a non-zero diagonal, by forward substitution
/// column by column (`ci` lower triangular).
template <class S, int K>
void lower_inverse(const Eigen::Matrix<S, K, K>& c, Eigen::Matrix<S, K, K>& ci) noexcept {
  ci.setZero();
  for (int j = 0; j < K; ++j) {
    ci(j, j) = S(1) / c(j, j);
    for (int i = j + 1; i < K; ++i) {
      S sum = S(0);
      for (int k = j; k < i; ++k) sum += c(i, k) * ci(k, j);
      ci(i, j) = -sum / c(i, i);
    }
  }
}

/// Eigen-decomposition of a finite symmetric matrix `a` (both triangles read; only the lower
/// one is trusted) by the cyclic Jacobi method with the classic threshold test (Golub & Van
/// Loan §8.5; Rutishauser): `a = V diag(λ) Vᵀ`, V orthogonal. Eigenvalues in no particular
/// order. Jacobi is accurate to a small multiple of ε‖a‖ and converges quadratically; at
/// K = 6 it needs 4–7 sweeps. Returns the number of sweeps used, or −1 if `max_sweeps` were
/// not enough (λ and V are then the last iterate, still an orthogonal similarity).
template <class S, int K>
int symmetric_eigen(const Eigen::Matrix<S, K, K>& a, Eigen::Matrix<S, K, 1>& lambda,
                    Eigen::Matrix<S, K, K>& v, int max_sweeps = 32) noexcept {
  Eigen::Matrix<S, K, K> m;
  for (int j = 0; j < K; ++j)
    for (int i = j; i < K; ++i) m(i, j) = m(j, i) = a(i, j);  // symmetrize from the lower part
  v.setIdentity();
  const S eps = std::numeric_limits<S>::epsilon();
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    S off = S(0), diag = S(0);
    for (int j = 0; j < K; ++j) {
      diag += m(j, j) * m(j, j);
      for (int i = j + 1; i < K; ++i) off += m(i, j) * m(i, j);
    }
    if (!(off > eps * eps * diag * S(0.25))) {
      for (int i = 0; i < K; ++i) lambda(i) = m(i, i);
      return sweep;
    }
    for (int p = 0; p < K - 1; ++p) {
      for (int q = p + 1; q < K; ++q) {
        const S apq = m(q, p);
        if (apq == S(0)) continue;
        const S app = m(p, p), aqq = m(q, q);
        // Negligible against both diagonal entries: set to zero (the threshold test).
        if (std::abs(apq) <= eps * S(0.5) * std::sqrt(std::abs(app) * std::abs(aqq))) {
          m(p, q) = m(q, p) = S(0);
          continue;
        }
        // Rotation that zeroes m(p, q): t = tan φ, the smaller root of t² + 2θt − 1 = 0.
        const S theta = (aqq - app) / (S(2) * apq);
        const S t = (theta >= S(0) ? S(1) : S(-1)) /
                    (std::abs(theta) + std::sqrt(theta * theta + S(1)));
        const S c = S(1) / std::sqrt(t * t + S(1));
        const S s = t * c;
        m(p, p) = app - t * apq;
        m(q, q) = aqq + t * apq;
        m(p, q) = m(q, p) = S(0);
        for (int k = 0; k < K; ++k) {
          if (k == p || k == q) continue;
          const S mkp = m(k, p), mkq = m(k, q);
          m(k, p) = m(p, k) = c * mkp - s * mkq;
          m(k, q) = m(q, k) = s * mkp + c * mkq;
        }
        for (int k = 0; k < K; ++k) {
          const S vkp = v(k, p), vkq = v(k, q);
          v(k, p) = c * vkp - s * vkq;
          v(k, q) = s * vkp + c * vkq;
        }
      }
    }
  }
  for (int i = 0; i < K; ++i) lambda(i) = m(i, i);
  return -1;
}

/// `out = a · b` for plain fixed-size matrices, as a loop (no expression types). `out` must
/// not alias `a` or `b`.
template <class A, class B, class Out>
void mul(const A& a, const B& b, Out& out) noexcept {
  constexpr int R = A::RowsAtCompileTime, K = A::ColsAtCompileTime, C = B::ColsAtCompileTime;
  static_assert(B::RowsAtCompileTime == K && Out::RowsAtCompileTime == R &&
                    Out::ColsAtCompileTime == C,
                "parallax::detail::mul: sizes do not agree");
  using S = typename Out::Scalar;
  for (int j = 0; j < C; ++j)
    for (int i = 0; i < R; ++i) {
      S sum = S(0);
      for (int k = 0; k < K; ++k) sum += a(i, k) * b(k, j);
      out(i, j) = sum;
    }
}

/// `out = aᵀ · b` (as `mul`).
template <class A, class B, class Out>
void mul_tn(const A& a, const B& b, Out& out) noexcept {
  constexpr int R = A::ColsAtCompileTime, K = A::RowsAtCompileTime, C = B::ColsAtCompileTime;
  static_assert(B::RowsAtCompileTime == K && Out::RowsAtCompileTime == R &&
                    Out::ColsAtCompileTime == C,
                "parallax::detail::mul_tn: sizes do not agree");
  using S = typename Out::Scalar;
  for (int j = 0; j < C; ++j)
    for (int i = 0; i < R; ++i) {
      S sum = S(0);
      for (int k = 0; k < K; ++k) sum += a(k, i) * b(k, j);
      out(i, j) = sum;
    }
}

/// `out = a · bᵀ` (as `mul`).
template <class A, class B, class Out>
void mul_nt(const A& a, const B& b, Out& out) noexcept {
  constexpr int R = A::RowsAtCompileTime, K = A::ColsAtCompileTime, C = B::RowsAtCompileTime;
  static_assert(B::ColsAtCompileTime == K && Out::RowsAtCompileTime == R &&
                    Out::ColsAtCompileTime == C,
                "parallax::detail::mul_nt: sizes do not agree");
  using S = typename Out::Scalar;
  for (int j = 0; j < C; ++j)
    for (int i = 0; i < R; ++i) {
      S sum = S(0);
      for (int k = 0; k < K; ++k) sum += a(i, k) * b(j, k);
      out(i, j) = sum;
    }
}

/// The Gram matrix `g = aᵀ a` (symmetric: each pair computed once).
template <class A, class G>
void gram_tn(const A& a, G& g) noexcept {
  constexpr int K = A::ColsAtCompileTime, R = A::RowsAtCompileTime;
  using S = typename G::Scalar;
  for (int j = 0; j < K; ++j)
    for (int i = j; i < K; ++i) {
      S sum = S(0);
      for (int k = 0; k < R; ++k) sum += a(k, i) * a(k, j);
      g(i, j) = g(j, i) = sum;
    }
}

/// The Gram matrix `g = a aᵀ` (symmetric).
template <class A, class G>
void gram_nt(const A& a, G& g) noexcept {
  constexpr int K = A::RowsAtCompileTime, C = A::ColsAtCompileTime;
  using S = typename G::Scalar;
  for (int j = 0; j < K; ++j)
    for (int i = j; i < K; ++i) {
      S sum = S(0);
      for (int k = 0; k < C; ++k) sum += a(i, k) * a(j, k);
      g(i, j) = g(j, i) = sum;
    }
}

}  // namespace parallax::detail
