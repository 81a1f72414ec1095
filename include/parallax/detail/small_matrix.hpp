/// @file
/// Small dense kernels for fixed-size symmetric matrices (K ≤ ~12), written as plain runtime
/// loops: an LDLᵀ factorization, the inverse of its triangular factor, and a cyclic Jacobi
/// eigen-decomposition. Not public API. They exist for build cost (docs/performance.md,
/// "Build cost"): Eigen's `LLT` and `SelfAdjointEigenSolver` at 6 × 6 cost 1–6 s of compile
/// time per translation unit through their blocked, expression-template paths, while these
/// loops instantiate in milliseconds and run as fast at these sizes.
#pragma once

#include <cmath>
#include <limits>
#include <utility>

#include "parallax/core/types.hpp"

namespace parallax::detail {

/// In-place LDLᵀ factorization `G = L D Lᵀ` (L unit lower triangular, D diagonal) of a
/// symmetric matrix, only its lower triangle read: on return the strict lower triangle of `g`
/// holds L and `inv_d` the reciprocals 1/D_j. No square roots, so each column waits on one
/// division only (a Cholesky factor waits on a square root and a division). False (`g`
/// unspecified) when a pivot is not positive and finite: G is not numerically positive
/// definite.
template <class S, int K>
bool ldlt_in_place(Eigen::Matrix<S, K, K>& g, Eigen::Matrix<S, K, 1>& inv_d) noexcept {
  S d[K];
  for (int j = 0; j < K; ++j) {
    S w[K];  // L(j, k) D_k
    S dj = g(j, j);
    for (int k = 0; k < j; ++k) {
      w[k] = g(j, k) * d[k];
      dj -= g(j, k) * w[k];
    }
    if (!(dj > S(0)) || !is_finite(dj)) return false;
    d[j] = dj;
    const S inv = S(1) / dj;
    inv_d(j) = inv;
    for (int i = j + 1; i < K; ++i) {
      S sum = g(i, j);
      for (int k = 0; k < j; ++k) sum -= g(i, k) * w[k];
      g(i, j) = sum * inv;
    }
  }
  return true;
}

/// Solves G x = b in place from `ldlt_in_place`'s factors (`l`'s strict lower triangle and
/// `inv_d`): L y = b, then D z = y, then Lᵀ x = z.
template <class S, int K>
void ldlt_solve_in_place(const Eigen::Matrix<S, K, K>& l, const Eigen::Matrix<S, K, 1>& inv_d,
                         Eigen::Matrix<S, K, 1>& x) noexcept {
  for (int a = 0; a < K; ++a)
    for (int k = 0; k < a; ++k) x(a) -= l(a, k) * x(k);
  for (int a = 0; a < K; ++a) x(a) *= inv_d(a);
  for (int a = K - 1; a >= 0; --a)
    for (int k = a + 1; k < K; ++k) x(a) -= l(k, a) * x(k);
}

/// The inverse of the unit lower-triangular factor `l` of `ldlt_in_place` (its strict lower
/// triangle read): `li` unit lower triangular, by forward substitution row by row — no
/// division; the entries of a row depend only on the rows above.
template <class S, int K>
void unit_lower_inverse(const Eigen::Matrix<S, K, K>& l, Eigen::Matrix<S, K, K>& li) noexcept {
  li.setIdentity();
  for (int i = 1; i < K; ++i) {
    for (int j = 0; j < i; ++j) {
      S sum = l(i, j);
      for (int k = j + 1; k < i; ++k) sum += l(i, k) * li(k, j);
      li(i, j) = -sum;
    }
  }
}

/// Eigen-decomposition of a finite symmetric matrix `a` (both triangles read; only the lower
/// one is trusted) by the Jacobi method (Golub & Van Loan §8.5) with the classic threshold
/// test (Rutishauser): `a = V diag(λ) Vᵀ`, V orthogonal. Eigenvalues in no particular order.
/// Accurate to a small multiple of ε‖a‖; converges quadratically (4–7 sweeps at K = 6).
///
/// Pairs are visited in round-robin ("parallel", Brent–Luk) order: each round rotates K/2
/// disjoint index pairs, whose rotations commute and whose angles depend only on entries the
/// other rotations of the round do not touch, so all angles of a round are computed first
/// and their square roots and divisions overlap instead of forming one serial chain (about
/// 2× faster than the cyclic-by-rows order at K = 6). Each sweep visits every pair once.
/// Returns the number of sweeps used, or −1 if `max_sweeps` were not enough (λ and V are then
/// the last iterate, still an orthogonal similarity).
template <class S, int K>
int symmetric_eigen(const Eigen::Matrix<S, K, K>& a, Eigen::Matrix<S, K, 1>& lambda,
                    Eigen::Matrix<S, K, K>& v, int max_sweeps = 32) noexcept {
  constexpr int P = K + (K % 2);  // even: an odd K gets a dummy index that pairs with nothing
  Eigen::Matrix<S, K, K> m;
  for (int j = 0; j < K; ++j)
    for (int i = j; i < K; ++i) m(i, j) = m(j, i) = a(i, j);  // symmetrize from the lower part
  v.setIdentity();
  const S eps = std::numeric_limits<S>::epsilon();
  int order[P];
  for (int i = 0; i < P; ++i) order[i] = i;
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
    for (int round = 0; round < P - 1; ++round) {
      int ps[P / 2] = {}, qs[P / 2] = {};
      S cs[P / 2] = {}, ss[P / 2] = {};
      int n = 0;
      for (int r = 0; r < P / 2; ++r) {  // the round's angles, from one state of m
        int p = order[r], q = order[P - 1 - r];
        if (p >= K || q >= K) continue;  // the dummy of an odd K
        if (p > q) std::swap(p, q);
        const S apq = m(q, p);
        if (apq == S(0)) continue;
        const S app = m(p, p), aqq = m(q, q);
        // Negligible against both diagonal entries: set to zero (the threshold test
        // |a_pq| ≤ ε/2 √|a_pp a_qq|, compared squared: no square root on this path).
        if (apq * apq <= eps * eps * S(0.25) * std::abs(app * aqq)) {
          m(p, q) = m(q, p) = S(0);
          continue;
        }
        // Rotation that zeroes m(p, q): t = tan φ, the smaller root of t² + 2θt − 1 = 0.
        const S theta = (aqq - app) / (S(2) * apq);
        const S t =
            (theta >= S(0) ? S(1) : S(-1)) / (std::abs(theta) + std::sqrt(theta * theta + S(1)));
        const S c = S(1) / std::sqrt(t * t + S(1));
        m(p, p) = app - t * apq;
        m(q, q) = aqq + t * apq;
        m(p, q) = m(q, p) = S(0);
        ps[n] = p;
        qs[n] = q;
        cs[n] = c;
        ss[n] = t * c;
        ++n;
      }
      for (int r = 0; r < n; ++r) {  // apply them; disjoint pairs commute
        const int p = ps[r], q = qs[r];
        const S c = cs[r], s = ss[r];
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
      // Next round (circle method): order[0] stays, the others rotate by one place.
      const int last = order[P - 1];
      for (int i = P - 1; i > 1; --i) order[i] = order[i - 1];
      order[1] = last;
    }
  }
  for (int i = 0; i < K; ++i) lambda(i) = m(i, i);
  return -1;
}

/// Thin SVD of a tall (R ≥ C) finite matrix by one-sided Jacobi (Hestenes; Golub & Van Loan
/// §8.6.3): column pairs of W = A·V are rotated until every pair is orthogonal to
/// |w_pᵀw_q| ≤ ε ‖w_p‖ ‖w_q‖; then σ_j = ‖w_j‖, u_j = w_j / σ_j (zero for σ_j = 0) and
/// A = U diag(σ) Vᵀ, V orthogonal. The same family as Eigen's JacobiSVD, accurate to a small
/// multiple of ε‖A‖, at a fraction of its compile cost. Singular values in no particular
/// order. Returns the sweeps used, or −1 if `max_sweeps` were not enough.
template <class S, int R, int C>
int thin_svd(const Eigen::Matrix<S, R, C>& a, Eigen::Matrix<S, R, C>& u,
             Eigen::Matrix<S, C, 1>& sigma, Eigen::Matrix<S, C, C>& v,
             int max_sweeps = 60) noexcept {
  static_assert(R >= C, "parallax::detail::thin_svd: needs a tall matrix (pass Aᵀ for a wide one)");
  const S eps = std::numeric_limits<S>::epsilon();
  u = a;  // W, rotated in place
  v.setIdentity();
  int sweeps = -1;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    bool rotated = false;
    for (int p = 0; p < C - 1; ++p) {
      for (int q = p + 1; q < C; ++q) {
        S alpha = S(0), beta = S(0), gamma = S(0);
        for (int k = 0; k < R; ++k) {
          alpha += u(k, p) * u(k, p);
          beta += u(k, q) * u(k, q);
          gamma += u(k, p) * u(k, q);
        }
        // Orthogonal to working precision (compared squared: no square root here).
        if (gamma * gamma <= eps * eps * alpha * beta) continue;
        rotated = true;
        // The rotation that makes columns p and q orthogonal: t = tan φ, the smaller root of
        // t² + 2ζt − 1 = 0 with ζ = (β − α)/(2γ).
        const S zeta = (beta - alpha) / (S(2) * gamma);
        const S t =
            (zeta >= S(0) ? S(1) : S(-1)) / (std::abs(zeta) + std::sqrt(zeta * zeta + S(1)));
        const S c = S(1) / std::sqrt(t * t + S(1));
        const S s = t * c;
        for (int k = 0; k < R; ++k) {
          const S wp = u(k, p), wq = u(k, q);
          u(k, p) = c * wp - s * wq;
          u(k, q) = s * wp + c * wq;
        }
        for (int k = 0; k < C; ++k) {
          const S vp = v(k, p), vq = v(k, q);
          v(k, p) = c * vp - s * vq;
          v(k, q) = s * vp + c * vq;
        }
      }
    }
    if (!rotated) {
      sweeps = sweep;
      break;
    }
  }
  for (int j = 0; j < C; ++j) {
    S n2 = S(0);
    for (int k = 0; k < R; ++k) n2 += u(k, j) * u(k, j);
    sigma(j) = std::sqrt(n2);
    const S inv = sigma(j) > S(0) ? S(1) / sigma(j) : S(0);
    for (int k = 0; k < R; ++k) u(k, j) *= inv;
  }
  return sweeps;
}

/// `out = a · b` for plain fixed-size matrices, as a loop (no expression types). `out` must
/// not alias `a` or `b`.
template <class A, class B, class Out>
void mul(const A& a, const B& b, Out& out) noexcept {
  constexpr int R = A::RowsAtCompileTime, K = A::ColsAtCompileTime, C = B::ColsAtCompileTime;
  static_assert(
      B::RowsAtCompileTime == K && Out::RowsAtCompileTime == R && Out::ColsAtCompileTime == C,
      "parallax::detail::mul: sizes do not agree");
  using S = typename Out::Scalar;
  // Column by column, k outer and i inner: each out(i, j) still sums its products in k order
  // from zero (the same rounding as a dot product per entry), but the inner loop runs down a
  // column, contiguous in a and out, and vectorizes.
  // A local column: `out` may not be assumed apart from a and b, so accumulating in it would
  // store and reload every term.
  for (int j = 0; j < C; ++j) {
    S acc[R];
    for (int i = 0; i < R; ++i) acc[i] = S(0);
    for (int k = 0; k < K; ++k) {
      const S bkj = b(k, j);
      for (int i = 0; i < R; ++i) acc[i] += a(i, k) * bkj;
    }
    for (int i = 0; i < R; ++i) out(i, j) = acc[i];
  }
}

/// `out = aᵀ · b` (as `mul`).
template <class A, class B, class Out>
void mul_tn(const A& a, const B& b, Out& out) noexcept {
  constexpr int R = A::ColsAtCompileTime, K = A::RowsAtCompileTime, C = B::ColsAtCompileTime;
  static_assert(
      B::RowsAtCompileTime == K && Out::RowsAtCompileTime == R && Out::ColsAtCompileTime == C,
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
  static_assert(
      B::ColsAtCompileTime == K && Out::RowsAtCompileTime == R && Out::ColsAtCompileTime == C,
      "parallax::detail::mul_nt: sizes do not agree");
  using S = typename Out::Scalar;
  for (int j = 0; j < C; ++j) {  // as `mul`: k outer, i inner, the same sums
    S acc[R];
    for (int i = 0; i < R; ++i) acc[i] = S(0);
    for (int k = 0; k < K; ++k) {
      const S bjk = b(j, k);
      for (int i = 0; i < R; ++i) acc[i] += a(i, k) * bjk;
    }
    for (int i = 0; i < R; ++i) out(i, j) = acc[i];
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
