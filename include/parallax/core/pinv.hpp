/// @file
/// Pseudo-inverse policies: `Svd`, `DampedLeastSquares`, `NormalEquations`, and `Guarded`
/// (the servo's default: exact and cheap on a well-conditioned task, damped near a
/// singularity). All fixed-size,
/// allocation-free and `noexcept` in `compute`; on non-finite input they return
/// `Status::non_finite_input` and a zero matrix, never a stale or non-finite one.
#pragma once

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "parallax/core/types.hpp"
#include "parallax/detail/small_matrix.hpp"

namespace parallax::pinv {

/// What a pseudo-inverse computed besides the matrix. Singular values are of the input.
template <class S>
struct Info {
  Status status = Status::ok;  ///< ok; degenerate (rank loss, result still bounded); non_finite_input
  int rank = 0;                ///< numerical rank under the policy's threshold
  S condition = std::numeric_limits<S>::infinity();  ///< σ_max / σ_min (inf when σ_min = 0)
  S sigma_min = S(0);                                ///< smallest singular value
  S sigma_max = S(0);                                ///< largest singular value
  S damping = S(0);  ///< damping μ actually applied (DampedLeastSquares), else 0
};

namespace detail {

inline void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

template <class S, int R, int C>
Info<S> reject_non_finite(Eigen::Matrix<S, C, R>& out) noexcept {
  out.setZero();
  Info<S> info;
  info.status = Status::non_finite_input;
  info.condition = std::numeric_limits<S>::infinity();
  return info;
}

/// The relative rank cut of the Gram-matrix policies: σ from σ² is resolved only to about
/// √ε·σ_max, hence the floor under the caller's threshold.
template <class S>
S gram_rank_cut(double threshold) noexcept {
  return std::max(static_cast<S>(threshold), S(4) * std::sqrt(std::numeric_limits<S>::epsilon()));
}

/// Finishes an Info from singular values sorted in any order.
template <class S, class Vec>
void fill_spectrum(const Vec& sigma, S relative_threshold, Info<S>& info) noexcept {
  info.sigma_max = sigma.maxCoeff();
  info.sigma_min = std::max(S(0), sigma.minCoeff());
  info.condition = info.sigma_min > S(0) ? info.sigma_max / info.sigma_min
                                         : std::numeric_limits<S>::infinity();
  const S cut = relative_threshold * info.sigma_max;
  info.rank = 0;
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    if (sigma(i) > cut && sigma(i) > S(0)) ++info.rank;
  }
}

}  // namespace detail

/// Moore–Penrose pseudo-inverse by singular value decomposition (one-sided Jacobi,
/// `parallax::detail::thin_svd`, fixed size; a wide A is decomposed through Aᵀ).
/// Singular values below `threshold · σ_max` are treated as zero (ViSP's default 1e-6).
/// The accurate, slowest policy; reports rank and condition number exactly.
class Svd {
 public:
  /// @param threshold relative singular-value cut-off, in [0, 1) (ViSP default 1e-6). The cut
  ///        actually used is at least `min(R, C) · ε` of the scalar type.
  explicit Svd(double threshold = 1e-6) : threshold_(threshold) {
    detail::require(std::isfinite(threshold) && threshold >= 0.0 && threshold < 1.0,
                    "parallax::pinv::Svd: threshold must be finite and in [0, 1), relative to the "
                    "largest singular value");
  }
  double threshold() const noexcept { return threshold_; }

  template <class S, int R, int C>
  Info<S> compute(const Eigen::Matrix<S, R, C>& a, Eigen::Matrix<S, C, R>& a_pinv) const noexcept {
    if (!all_finite(a)) return detail::reject_non_finite<S, R, C>(a_pinv);
    constexpr bool kTall = R >= C;
    constexpr int K = kTall ? C : R;
    constexpr int L = kTall ? R : C;
    // Tall: A = U Σ Vᵀ, A⁺ = V Σ⁺ Uᵀ. Wide: Aᵀ = U Σ Vᵀ, A⁺ = (Aᵀ⁺)ᵀ = U Σ⁺ Vᵀ.
    Eigen::Matrix<S, L, K> tall, u;
    if constexpr (kTall) {
      tall = a;
    } else {
      tall = a.transpose();
    }
    Eigen::Matrix<S, K, 1> sigma;
    Eigen::Matrix<S, K, K> v;
    parallax::detail::thin_svd(tall, u, sigma, v);
    Info<S> info;
    const S rel = std::max(static_cast<S>(threshold_), S(K) * std::numeric_limits<S>::epsilon());
    detail::fill_spectrum(sigma, rel, info);
    Eigen::Matrix<S, K, K> vs;  // V Σ⁺
    for (int j = 0; j < K; ++j) {
      const S inv = (sigma(j) > rel * info.sigma_max && sigma(j) > S(0)) ? S(1) / sigma(j) : S(0);
      for (int i = 0; i < K; ++i) vs(i, j) = v(i, j) * inv;
    }
    if constexpr (kTall) {
      parallax::detail::mul_nt(vs, u, a_pinv);  // V Σ⁺ Uᵀ
    } else {
      parallax::detail::mul_nt(u, vs, a_pinv);  // U Σ⁺ Vᵀ = U (V Σ⁺)ᵀ
    }
    info.status = info.rank < K ? Status::degenerate : Status::ok;
    if (!all_finite(a_pinv)) {  // cannot happen for finite input; kept as the last guard
      a_pinv.setZero();
      info.status = Status::degenerate;
    }
    return info;
  }

 private:
  double threshold_;
};

/// Damped least squares, `A⁺ = (AᵀA + μ² I)⁻¹ Aᵀ` (Nakamura; Chiaverini's singularity-robust
/// inverse), by a self-adjoint eigen-decomposition of the small Gram matrix.
///
/// With `activation = ∞` (the default) the damping μ is constant: the classic DLS, always
/// biased. With a finite `activation` ε the damping switches on only as the smallest singular
/// value falls below ε: `μ² = μ_max² (1 − (σ_min/ε)²)` for σ_min < ε, else 0 — exact
/// pseudo-inverse on well-conditioned tasks, bounded output at a singularity: every damped
/// direction has gain σ/(σ² + μ²) ≤ 1/(2μ), and over the whole ramp
/// ‖A⁺‖ ≤ max(1/ε, 1/(2 μ_max √(1 − μ_max²/ε²))) (for μ_max < ε).
class DampedLeastSquares {
 public:
  /// @param damping μ_max ≥ 0, in the units of A's singular values
  /// @param activation ε > 0, the σ_min below which damping ramps in; +inf: always on
  /// @param threshold relative singular-value cut used for the reported rank, in [0, 1)
  explicit DampedLeastSquares(double damping = 1e-2,
                              double activation = std::numeric_limits<double>::infinity(),
                              double threshold = 1e-6)
      : damping_(damping), activation_(activation), threshold_(threshold) {
    detail::require(std::isfinite(damping) && damping >= 0.0,
                    "parallax::pinv::DampedLeastSquares: damping must be finite and >= 0");
    detail::require(!std::isnan(activation) && activation > 0.0,
                    "parallax::pinv::DampedLeastSquares: activation must be > 0 (or +inf for "
                    "constant damping)");
    detail::require(std::isfinite(threshold) && threshold >= 0.0 && threshold < 1.0,
                    "parallax::pinv::DampedLeastSquares: threshold must be finite and in [0, 1)");
  }
  double damping() const noexcept { return damping_; }
  double activation() const noexcept { return activation_; }
  double threshold() const noexcept { return threshold_; }

  template <class S, int R, int C>
  Info<S> compute(const Eigen::Matrix<S, R, C>& a, Eigen::Matrix<S, C, R>& a_pinv) const noexcept {
    if (!all_finite(a)) return detail::reject_non_finite<S, R, C>(a_pinv);
    constexpr bool kTall = R >= C;
    constexpr int K = kTall ? C : R;
    Eigen::Matrix<S, K, K> gram;
    if constexpr (kTall) {
      parallax::detail::gram_tn(a, gram);
    } else {
      parallax::detail::gram_nt(a, gram);
    }
    // Cyclic Jacobi (parallax::detail::symmetric_eigen): Eigen's SelfAdjointEigenSolver costs
    // seconds of compile time per unit at 6 × 6 (docs/performance.md, "Build cost").
    Eigen::Matrix<S, K, 1> lambda;
    Eigen::Matrix<S, K, K> v;
    parallax::detail::symmetric_eigen(gram, lambda, v);
    lambda = lambda.cwiseMax(S(0));  // σ²
    const Eigen::Matrix<S, K, 1> sigma = lambda.cwiseSqrt();
    Info<S> info;
    const S rel = detail::gram_rank_cut<S>(threshold_);
    detail::fill_spectrum(sigma, rel, info);
    const S mu_max = static_cast<S>(damping_);
    S mu2 = mu_max * mu_max;
    if (std::isfinite(activation_)) {
      const S eps = static_cast<S>(activation_);
      const S ratio = info.sigma_min / eps;
      mu2 = info.sigma_min < eps ? mu2 * (S(1) - ratio * ratio) : S(0);
    }
    info.damping = std::sqrt(mu2);
    Eigen::Matrix<S, K, 1> w;
    for (int i = 0; i < K; ++i) {
      // Damped: every direction kept, bounded by 1/μ². Undamped: a truncated pseudo-inverse.
      w(i) = mu2 > S(0) ? S(1) / (lambda(i) + mu2)
                        : (sigma(i) > rel * info.sigma_max ? S(1) / lambda(i) : S(0));
    }
    Eigen::Matrix<S, K, K> vw, inner;
    for (int j = 0; j < K; ++j)
      for (int i = 0; i < K; ++i) vw(i, j) = v(i, j) * w(j);
    parallax::detail::mul_nt(vw, v, inner);  // V diag(w) Vᵀ
    if constexpr (kTall) {
      parallax::detail::mul_nt(inner, a, a_pinv);
    } else {
      parallax::detail::mul_tn(a, inner, a_pinv);
    }
    info.status = info.rank < K ? Status::degenerate : Status::ok;
    if (!all_finite(a_pinv)) {
      a_pinv.setZero();
      info.status = Status::degenerate;
    }
    return info;
  }

 private:
  double damping_;
  double activation_;
  double threshold_;
};

/// The fast path: `A⁺ = (AᵀA)⁻¹ Aᵀ` by a pivoted LDLᵀ factorization of the Gram matrix (tall A;
/// `Aᵀ(AAᵀ)⁻¹` for a wide one). Exact for full-rank, well-conditioned A (error grows as the
/// square of the condition number). Pivots below `threshold² · D_max` are dropped, so a
/// rank-deficient A gives a bounded result and `Status::degenerate` — but not the minimum-norm
/// pseudo-inverse; use `Svd` or `DampedLeastSquares` where rank loss is expected. The reported
/// condition number is an estimate, `sqrt(D_max / D_min)` of the pivots.
class NormalEquations {
 public:
  /// @param threshold relative singular-value cut, in [0, 1); pivots of the Gram matrix below
  ///        `threshold² · D_max` count as zero
  explicit NormalEquations(double threshold = 1e-6) : threshold_(threshold) {
    detail::require(std::isfinite(threshold) && threshold >= 0.0 && threshold < 1.0,
                    "parallax::pinv::NormalEquations: threshold must be finite and in [0, 1)");
  }
  double threshold() const noexcept { return threshold_; }

  template <class S, int R, int C>
  Info<S> compute(const Eigen::Matrix<S, R, C>& a, Eigen::Matrix<S, C, R>& a_pinv) const noexcept {
    if (!all_finite(a)) return detail::reject_non_finite<S, R, C>(a_pinv);
    constexpr bool kTall = R >= C;
    constexpr int K = kTall ? C : R;
    Eigen::Matrix<S, K, K> gram;
    Eigen::Matrix<S, K, kTall ? R : C> rhs;  // Aᵀ for tall A, A for wide A
    if constexpr (kTall) {
      gram.noalias() = a.transpose() * a;
      rhs = a.transpose();
    } else {
      gram.noalias() = a * a.transpose();
      rhs = a;
    }
    const Eigen::LDLT<Eigen::Matrix<S, K, K>> ldlt(gram);
    const Eigen::Matrix<S, K, 1> d = ldlt.vectorD();
    const S d_max = d.cwiseAbs().maxCoeff();
    const S rel = detail::gram_rank_cut<S>(threshold_);
    const S cut = rel * rel * d_max;
    Info<S> info;
    S d_min = std::numeric_limits<S>::infinity();
    for (int i = 0; i < K; ++i) {
      if (d(i) > cut && d(i) > S(0)) ++info.rank;
      d_min = std::min(d_min, std::max(d(i), S(0)));
    }
    info.sigma_max = std::sqrt(d_max);
    info.sigma_min = std::sqrt(d_min);
    info.condition =
        d_min > S(0) ? std::sqrt(d_max / d_min) : std::numeric_limits<S>::infinity();
    // x = Pᵀ L⁻ᵀ D⁺ L⁻¹ P rhs, with the dropped pivots' rows zeroed.
    rhs = ldlt.transpositionsP() * rhs;
    ldlt.matrixL().solveInPlace(rhs);
    for (int i = 0; i < K; ++i) {
      rhs.row(i) *= (d(i) > cut && d(i) > S(0)) ? S(1) / d(i) : S(0);
    }
    ldlt.matrixU().solveInPlace(rhs);
    rhs = ldlt.transpositionsP().transpose() * rhs;
    if constexpr (kTall) {
      a_pinv = rhs;  // (AᵀA)⁻¹ Aᵀ
    } else {
      a_pinv = rhs.transpose();  // ((AAᵀ)⁻¹ A)ᵀ = Aᵀ (AAᵀ)⁻¹
    }
    info.status = info.rank < K ? Status::degenerate : Status::ok;
    if (!all_finite(a_pinv)) {
      a_pinv.setZero();
      info.status = Status::degenerate;
    }
    return info;
  }

 private:
  double threshold_;
};

/// The servo's default: `DampedLeastSquares(damping, activation)` computed cheaply.
///
/// The fast path forms the Gram matrix G = AᵀA (AAᵀ for a wide A), factors it by Cholesky and
/// inverts it, A⁺ = G⁻¹Aᵀ — the exact Moore–Penrose pseudo-inverse of a full-rank A. It is
/// taken only when a certificate proves σ_min ≥ `activation`: G⁻¹ is symmetric positive
/// definite, so trace(G⁻¹) = Σ 1/σ_i² ≥ 1/σ_min², hence σ_min ≥ 1/√trace(G⁻¹) (and σ_min is at
/// most √K times that bound). Where the certificate fails (near a singularity, a rank loss, a
/// failed factorization) it hands over to `DampedLeastSquares(damping, activation, threshold)`,
/// which finds σ_min exactly by an eigen-decomposition and ramps the damping in. So the output
/// is, to rounding, always that of the adaptive DLS — exact where σ_min ≥ activation, bounded
/// by max(1/ε, 1/(2 μ_max √(1 − μ_max²/ε²))) everywhere — at the cost of a Cholesky instead of an
/// eigen-decomposition on well-conditioned tasks.
///
/// On the fast path `Info` carries bounds, never optimistic ones: `sigma_min` = 1/√trace(G⁻¹)
/// ≤ σ_min, `sigma_max` = √trace(G) ≥ σ_max, `condition` = their ratio, within [κ, K κ].
/// On the slow path they are exact (those of `DampedLeastSquares`).
class Guarded {
 public:
  /// @param damping μ_max > 0 of the damped fallback, in the units of A's singular values
  /// @param activation ε > μ_max: the fast, exact path needs a certified σ_min ≥ ε
  /// @param threshold relative singular-value cut for the reported rank, in [0, 1)
  explicit Guarded(double damping = 2.5e-3, double activation = 5e-3, double threshold = 1e-6)
      : fallback_((check(damping, activation), damping), activation, threshold) {}
  double damping() const noexcept { return fallback_.damping(); }
  double activation() const noexcept { return fallback_.activation(); }
  double threshold() const noexcept { return fallback_.threshold(); }

  template <class S, int R, int C>
  Info<S> compute(const Eigen::Matrix<S, R, C>& a, Eigen::Matrix<S, C, R>& a_pinv) const noexcept {
    // A NaN or inf in A reaches the diagonal of G, hence trace(G), which must be finite for
    // the fast path; anything else goes to the fallback, which rejects non-finite input.
    constexpr bool kTall = R >= C;
    constexpr int K = kTall ? C : R;
    // Products as plain loops (parallax::detail): at these sizes Eigen's blocked GEMM costs
    // more than the arithmetic, and its expression types cost compile time.
    Eigen::Matrix<S, K, K> gram;
    if constexpr (kTall) {
      parallax::detail::gram_tn(a, gram);
    } else {
      parallax::detail::gram_nt(a, gram);
    }
    // G = C Cᵀ (C lower triangular), C⁻¹ by forward substitution, G⁻¹ = C⁻ᵀ C⁻¹ and
    // trace(G⁻¹) = ‖C⁻¹‖²_F — by hand (parallax::detail): Eigen's LLT and its triangular
    // solve take blocked paths that are slower at 6 × 6 and cost seconds to compile.
    Eigen::Matrix<S, K, K> c = gram;
    if (parallax::detail::cholesky_in_place(c)) {
      Eigen::Matrix<S, K, K> ci;
      parallax::detail::lower_inverse(c, ci);
      S tr_inv = S(0), tr = S(0);
      for (int j = 0; j < K; ++j) {
        tr += gram(j, j);
        for (int i = j; i < K; ++i) tr_inv += ci(i, j) * ci(i, j);
      }
      const S rel = detail::gram_rank_cut<S>(fallback_.threshold());
      if (tr_inv > S(0) && std::isfinite(tr_inv) && std::isfinite(tr)) {
        const S sigma_lb = S(1) / std::sqrt(tr_inv);
        const S sigma_ub = std::sqrt(tr);
        if (sigma_lb >= static_cast<S>(fallback_.activation()) && sigma_lb > rel * sigma_ub) {
          Eigen::Matrix<S, K, K> inv;
          parallax::detail::gram_tn(ci, inv);  // G⁻¹ = C⁻ᵀ C⁻¹
          if constexpr (kTall) {
            parallax::detail::mul_nt(inv, a, a_pinv);
          } else {
            parallax::detail::mul_tn(a, inv, a_pinv);
          }
          // Finite by construction: |A_ij| ≤ σ_ub and |G⁻¹_ij| ≤ 1/σ_lb², so every entry of
          // G⁻¹Aᵀ is at most K σ_ub/σ_lb² < K/(rel² σ_ub) — with σ_ub ≥ ε, no overflow.
          Info<S> info;
          info.rank = K;
          info.sigma_min = sigma_lb;
          info.sigma_max = sigma_ub;
          info.condition = sigma_ub / sigma_lb;
          return info;
        }
      }
    }
    return fallback_.compute(a, a_pinv);
  }

 private:
  static void check(double damping, double activation) {
    detail::require(std::isfinite(damping) && damping > 0.0,
                    "parallax::pinv::Guarded: damping must be finite and > 0 (it bounds the "
                    "output at a singularity)");
    detail::require(std::isfinite(activation) && activation > damping,
                    "parallax::pinv::Guarded: activation must be finite and > damping");
  }
  DampedLeastSquares fallback_;
};

}  // namespace parallax::pinv
