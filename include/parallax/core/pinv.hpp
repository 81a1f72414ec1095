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
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "parallax/core/types.hpp"
#include "parallax/detail/require.hpp"
#include "parallax/detail/small_matrix.hpp"

namespace parallax::pinv {

/// What a pseudo-inverse computed besides the matrix. Singular values are of the input.
template <class S>
struct Info {
  Status status =
      Status::ok;  ///< ok; degenerate (rank loss, result still bounded); non_finite_input
  int rank = 0;    ///< numerical rank under the policy's threshold
  S condition = std::numeric_limits<S>::infinity();  ///< σ_max / σ_min (inf when σ_min = 0)
  S sigma_min = S(0);                                ///< smallest singular value
  S sigma_max = S(0);                                ///< largest singular value
  S damping = S(0);  ///< damping μ actually applied (DampedLeastSquares), else 0
};

namespace detail {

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

/// Scale invariance (docs/conventions.md "Scale"). Every policy is computed on
/// Â = 2^−e A with max|Â| in [½, 1) whenever max|A| lies outside 2^±(max_exponent/8) — there
/// the Gram matrix AᵀA would overflow (a well-conditioned L scaled by 1e160) or underflow
/// (1e−200, denormals) — with its absolute parameters (damping, activation) scaled alike,
/// then A⁺ = 2^−e Â⁺ and the singular values 2^e σ̂. Scaling by a power of two is exact, so
/// inside the safe range (e = 0) nothing changes. A pseudo-inverse beyond the floating-point
/// range (an undamped A of denormal size) is reported degenerate with a zero matrix.
template <class S, int R, int C>
int scale_exponent(const Eigen::Matrix<S, R, C>& a, bool* finite) noexcept {
  constexpr int kSafe = std::numeric_limits<S>::max_exponent / 8;
  if constexpr (std::is_same_v<S, double> || std::is_same_v<S, float>) {
    // Fast path: one pass of integer work over the biased exponent fields — their
    // maximum is the exponent of max|A| (for normal numbers frexp's e = biased − bias + 1) and
    // an all-ones field is an inf or NaN. Zero or subnormal maxima take the exact loop below.
    using U = std::conditional_t<std::is_same_v<S, double>, std::uint64_t, std::uint32_t>;
    constexpr int kMant = std::numeric_limits<S>::digits - 1;        // 52 or 23 stored bits
    constexpr U kField = (U(1) << (sizeof(U) * 8 - 1 - kMant)) - 1;  // 0x7FF or 0xFF
    constexpr int kBias = std::numeric_limits<S>::max_exponent - 1;  // 1023 or 127
    U top = 0, bad = 0;
    for (int i = 0; i < R * C; ++i) {
      U bits;
      std::memcpy(&bits, a.data() + i, sizeof bits);
      const U field = (bits >> kMant) & kField;
      bad |= U(field == kField);
      top = field > top ? field : top;
    }
    *finite = bad == 0;
    if (bad) return 0;
    if (top > 0) {
      const int e = static_cast<int>(top) - kBias + 1;
      return (e > kSafe || e < -kSafe) ? e : 0;
    }
  }
  S m = S(0);
  bool ok = true;
  for (int j = 0; j < C; ++j)
    for (int i = 0; i < R; ++i) {
      const S v = std::abs(a(i, j));
      ok = ok && is_finite(v);
      m = v > m ? v : m;
    }
  *finite = ok;
  if (!ok || !(m > S(0))) return 0;
  int e = 0;
  (void)std::frexp(m, &e);
  // Safe when max|A| is within 2^±(max_exponent/8): the Gram matrix (~max²) and the squares
  // its eigensolver forms (~max⁴) neither overflow nor underflow.
  return (e > kSafe || e < -kSafe) ? e : 0;
}

/// Whether a tall A whose Gram matrix G = AᵀA is `gram` needs no equilibration (the e = 0 of
/// `scale_exponent`), decided from G's diagonal alone: max|a|² ≤ max G_jj ≤ R·max|a|², so a
/// diagonal within 2^±(2·max_exponent/8), with a factor of two to spare for rounding, proves
/// max|A| inside the safe range. A non-finite entry of A makes its column's G_jj inf or NaN
/// (squares do not cancel), so true also proves A finite. False decides nothing: the caller
/// takes the full scale pass.
template <class S, int R, int K>
bool gram_in_safe_range(const Eigen::Matrix<S, K, K>& gram) noexcept {
  constexpr int kSafe = std::numeric_limits<S>::max_exponent / 8;
  const S lo = std::ldexp(S(R), -2 * kSafe);
  const S hi = std::ldexp(S(1), 2 * kSafe - 1);
  S g = S(0);
  bool ok = true;
  for (int j = 0; j < K; ++j) {
    ok = ok && gram(j, j) < hi;  // false for NaN and inf
    g = gram(j, j) > g ? gram(j, j) : g;
  }
  return ok && g >= lo;
}

/// For a tall A: its Gram matrix into `gram`, and whether it proves A finite and inside the
/// safe range (gram_in_safe_range). False for a wide A (`gram` then unset).
template <class S, int R, int C>
bool safe_tall_gram(const Eigen::Matrix<S, R, C>& a, Eigen::Matrix<S, C, C>& gram) noexcept {
  if constexpr (R >= C) {
    parallax::detail::gram_tn(a, gram);
    return gram_in_safe_range<S, R>(gram);
  } else {
    (void)a;
    (void)gram;
    return false;
  }
}

/// x = A⁺ r by forming A⁺ with the policy's `compute` (its full scale pass, any shape).
template <class Policy, class S, int R, int C>
Info<S> solve_by_forming(const Policy& policy, const Eigen::Matrix<S, R, C>& a,
                         const Eigen::Matrix<S, R, 1>& r, Eigen::Matrix<S, C, 1>& x) noexcept {
  Eigen::Matrix<S, C, R> p;
  const Info<S> info = policy.compute(a, p);
  parallax::detail::mul(p, r, x);
  return info;
}

/// The policy `impl(Â, e, out)` on the equilibrated matrix. `impl` writes A⁺ in the units of
/// A (`unscale`, or its own scaled arithmetic) and reports σ of Â, which are brought back here.
template <class S, int R, int C, class Impl>
Info<S> equilibrated(const Eigen::Matrix<S, R, C>& a, Eigen::Matrix<S, C, R>& out,
                     const Impl& impl) noexcept {
  bool finite = true;
  const int e = scale_exponent(a, &finite);
  if (!finite) return reject_non_finite<S, R, C>(out);
  if (e == 0) return impl(a, 0, out);
  Eigen::Matrix<S, R, C> scaled;
  for (int j = 0; j < C; ++j)
    for (int i = 0; i < R; ++i) scaled(i, j) = std::ldexp(a(i, j), -e);
  Info<S> info = impl(scaled, e, out);
  const S big = std::numeric_limits<S>::max();
  info.sigma_min = std::min(big, std::ldexp(info.sigma_min, e));
  info.sigma_max = std::min(big, std::ldexp(info.sigma_max, e));
  return info;
}

/// Â⁺ → A⁺ = 2^−e Â⁺ in place; a result beyond the range (an undamped A of denormal size)
/// becomes zero and degenerate.
template <class S, int R, int C>
void unscale(Eigen::Matrix<S, C, R>& out, int e, Info<S>& info) noexcept {
  if (e == 0) return;
  bool finite = true;
  for (int j = 0; j < R; ++j)
    for (int i = 0; i < C; ++i) {
      out(i, j) = std::ldexp(out(i, j), -e);
      finite = finite && is_finite(out(i, j));
    }
  if (!finite) {
    out.setZero();
    info.status = Status::degenerate;
  }
}

/// `equilibrated` for a policy with no absolute parameter (its cuts are relative): `impl(Â,
/// out)` computes Â⁺, brought back by `unscale`.
template <class S, int R, int C, class Impl>
Info<S> unscaled(const Eigen::Matrix<S, R, C>& a, Eigen::Matrix<S, C, R>& out,
                 const Impl& impl) noexcept {
  return equilibrated(
      a, out, [&impl](const Eigen::Matrix<S, R, C>& m, int e, Eigen::Matrix<S, C, R>& o) noexcept {
        Info<S> info = impl(m, o);
        unscale<S, R, C>(o, e, info);
        return info;
      });
}

/// Finishes an Info from singular values sorted in any order.
template <class S, class Vec>
void fill_spectrum(const Vec& sigma, S relative_threshold, Info<S>& info) noexcept {
  info.sigma_max = sigma.maxCoeff();
  info.sigma_min = std::max(S(0), sigma.minCoeff());
  info.condition =
      info.sigma_min > S(0) ? info.sigma_max / info.sigma_min : std::numeric_limits<S>::infinity();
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
/// Range: A is scaled by a power of two first, so any well-conditioned A whose A⁺ is
/// representable is ok. The floor is A⁺'s own: when 1/σ_min would overflow (A's entries of
/// denormal size, e.g. a unit-scale L times 1e-310), the result is zero and `degenerate`.
class Svd {
 public:
  /// @param threshold relative singular-value cut-off, in [0, 1) (ViSP default 1e-6). The cut
  ///        actually used is at least `min(R, C) · ε` of the scalar type.
  explicit Svd(double threshold = 1e-6) : threshold_(threshold) {
    parallax::detail::require(
        "parallax::pinv::Svd: ", std::isfinite(threshold) && threshold >= 0.0 && threshold < 1.0,
        "threshold must be finite and in [0, 1), relative to the largest "
        "singular value",
        threshold);
  }
  double threshold() const noexcept { return threshold_; }

  template <class S, int R, int C>
  Info<S> compute(const Eigen::Matrix<S, R, C>& a, Eigen::Matrix<S, C, R>& a_pinv) const noexcept {
    return detail::unscaled(
        a, a_pinv, [this](const Eigen::Matrix<S, R, C>& m, Eigen::Matrix<S, C, R>& out) noexcept {
          return impl(m, out);
        });
  }

 private:
  template <class S, int R, int C>
  Info<S> impl(const Eigen::Matrix<S, R, C>& a, Eigen::Matrix<S, C, R>& a_pinv) const noexcept {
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
    constexpr const char* scope = "parallax::pinv::DampedLeastSquares: ";
    parallax::detail::require(scope, std::isfinite(damping) && damping >= 0.0,
                              "damping must be finite and >= 0", damping);
    parallax::detail::require(scope, !std::isnan(activation) && activation > 0.0,
                              "activation must be > 0 (or +inf for constant damping)", activation);
    parallax::detail::require(scope,
                              std::isfinite(threshold) && threshold >= 0.0 && threshold < 1.0,
                              "threshold must be finite and in [0, 1)", threshold);
  }
  double damping() const noexcept { return damping_; }
  double activation() const noexcept { return activation_; }
  double threshold() const noexcept { return threshold_; }

  template <class S, int R, int C>
  Info<S> compute(const Eigen::Matrix<S, R, C>& a, Eigen::Matrix<S, C, R>& a_pinv) const noexcept {
    return detail::equilibrated(
        a, a_pinv,
        [this](const Eigen::Matrix<S, R, C>& m, int e, Eigen::Matrix<S, C, R>& out) noexcept {
          return impl(m, e, out);
        });
  }

  /// x = A⁺ r for a tall A without forming A⁺: V diag(w) Vᵀ (Aᵀ r). The same A⁺ as `compute`,
  /// applied in another order (so equal to rounding); `Info` is the same.
  template <class S, int R, int C>
  Info<S> solve(const Eigen::Matrix<S, R, C>& a, const Eigen::Matrix<S, R, 1>& r,
                Eigen::Matrix<S, C, 1>& x) const noexcept {
    Eigen::Matrix<S, C, C> gram;
    if (detail::safe_tall_gram(a, gram)) return solve_with_gram(a, gram, r, x);
    return detail::solve_by_forming(*this, a, r, x);
  }

  /// The policy on A = 2^e · `a` (detail::equilibrated): μ and ε act as 2^−e μ, 2^−e ε on `a`.
  template <class S, int R, int C>
  Info<S> impl(const Eigen::Matrix<S, R, C>& a, int e,
               Eigen::Matrix<S, C, R>& a_pinv) const noexcept {
    constexpr bool kTall = R >= C;
    constexpr int K = kTall ? C : R;
    Eigen::Matrix<S, K, K> gram;
    if constexpr (kTall) {
      parallax::detail::gram_tn(a, gram);
    } else {
      parallax::detail::gram_nt(a, gram);
    }
    Eigen::Matrix<S, K, K> v;
    Eigen::Matrix<S, K, 1> w;
    Info<S> info = spectrum(gram, e, v, w);
    Eigen::Matrix<S, K, K> vw, inner;
    for (int j = 0; j < K; ++j)
      for (int i = 0; i < K; ++i) vw(i, j) = v(i, j) * w(j);
    parallax::detail::mul_nt(vw, v, inner);  // V diag(w) Vᵀ
    if constexpr (kTall) {
      parallax::detail::mul_nt(inner, a, a_pinv);
    } else {
      parallax::detail::mul_tn(a, inner, a_pinv);
    }
    if (!all_finite(a_pinv)) {  // an undamped A⁺ beyond the range
      a_pinv.setZero();
      info.status = Status::degenerate;
    }
    return info;
  }

  /// `solve` for a tall A inside the safe range (e = 0), its Gram matrix already formed.
  template <class S, int R, int C>
  Info<S> solve_with_gram(const Eigen::Matrix<S, R, C>& a, const Eigen::Matrix<S, C, C>& gram,
                          const Eigen::Matrix<S, R, 1>& r,
                          Eigen::Matrix<S, C, 1>& x) const noexcept {
    Eigen::Matrix<S, C, C> v;
    Eigen::Matrix<S, C, 1> w, y, t;
    const Info<S> info = spectrum(gram, 0, v, w);
    parallax::detail::mul_tn(a, r, y);  // Aᵀ r
    parallax::detail::mul_tn(v, y, t);  // Vᵀ Aᵀ r
    for (int i = 0; i < C; ++i) t(i) *= w(i);
    parallax::detail::mul(v, t, x);
    return info;
  }

 private:
  /// The eigen-decomposition G = V diag(λ) Vᵀ of the Gram matrix of Â (A = 2^e Â) and the
  /// weights w of A⁺ = V diag(w) Vᵀ Âᵀ, in the units of A; the Info of A.
  template <class S, int K>
  Info<S> spectrum(const Eigen::Matrix<S, K, K>& gram, int e, Eigen::Matrix<S, K, K>& v,
                   Eigen::Matrix<S, K, 1>& w) const noexcept {
    // Cyclic Jacobi (parallax::detail::symmetric_eigen): Eigen's SelfAdjointEigenSolver costs
    // seconds of compile time per unit at 6 × 6 (docs/performance.md, "Build cost").
    Eigen::Matrix<S, K, 1> lambda;
    parallax::detail::symmetric_eigen(gram, lambda, v);
    lambda = lambda.cwiseMax(S(0));  // σ²
    const Eigen::Matrix<S, K, 1> sigma = lambda.cwiseSqrt();
    Info<S> info;
    const S rel = detail::gram_rank_cut<S>(threshold_);
    detail::fill_spectrum(sigma, rel, info);
    // μ² = μ_max² · f with f = 1 (constant), 1 − (σ_min/ε)² on the ramp, 0 above it.
    S f = S(1);
    if (std::isfinite(activation_)) {
      const S eps = std::ldexp(static_cast<S>(activation_), -e);  // ε in the units of Â
      const S ratio = info.sigma_min / eps;
      f = info.sigma_min < eps ? S(1) - ratio * ratio : S(0);
    }
    const S mu_max = static_cast<S>(damping_);
    info.damping = f > S(0) ? mu_max * std::sqrt(f) : S(0);  // in the units of A
    // A⁺ = V diag(w′) Vᵀ Âᵀ with w′ = 2^−e w in the units of A: with λ = 2^2e λ̂,
    // w′ = 1/(2^e λ̂ + 2^−e μ²) damped, 1/(2^e λ̂) undamped — each term representable, so
    // a tiny A under a large damping gives ≈ Aᵀ/μ², not 0.
    const S mu2 = std::ldexp(mu_max * mu_max * f, -e);  // 2^−e μ²; +inf: w′ = 0
    for (int i = 0; i < K; ++i) {
      const S lam = std::ldexp(lambda(i), e);
      w(i) = f > S(0) ? S(1) / (lam + mu2) : (sigma(i) > rel * info.sigma_max ? S(1) / lam : S(0));
    }
    info.status = info.rank < K ? Status::degenerate : Status::ok;
    return info;
  }

  double damping_;
  double activation_;
  double threshold_;
};

/// The fast path: `A⁺ = (AᵀA)⁻¹ Aᵀ` by a pivoted LDLᵀ factorization of the Gram matrix (tall A;
/// `Aᵀ(AAᵀ)⁻¹` for a wide one). Exact for full-rank, well-conditioned A (error grows as the
/// square of the condition number). Pivots below `threshold² · D_max` are dropped, so a
/// rank-deficient A gives a bounded result and `Status::degenerate` — but not the minimum-norm
/// pseudo-inverse; use `Svd` or `DampedLeastSquares` where rank loss is expected. The reported
/// condition number is an estimate, `sqrt(D_max / D_min)` of the pivots. Range: as `Svd`'s
/// (scaled first; zero and `degenerate` only where A⁺ itself would overflow).
class NormalEquations {
 public:
  /// @param threshold relative singular-value cut, in [0, 1); pivots of the Gram matrix below
  ///        `threshold² · D_max` count as zero
  explicit NormalEquations(double threshold = 1e-6) : threshold_(threshold) {
    parallax::detail::require("parallax::pinv::NormalEquations: ",
                              std::isfinite(threshold) && threshold >= 0.0 && threshold < 1.0,
                              "threshold must be finite and in [0, 1)", threshold);
  }
  double threshold() const noexcept { return threshold_; }

  template <class S, int R, int C>
  Info<S> compute(const Eigen::Matrix<S, R, C>& a, Eigen::Matrix<S, C, R>& a_pinv) const noexcept {
    return detail::unscaled(
        a, a_pinv, [this](const Eigen::Matrix<S, R, C>& m, Eigen::Matrix<S, C, R>& out) noexcept {
          return impl(m, out);
        });
  }

 private:
  template <class S, int R, int C>
  Info<S> impl(const Eigen::Matrix<S, R, C>& a, Eigen::Matrix<S, C, R>& a_pinv) const noexcept {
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
    info.condition = d_min > S(0) ? std::sqrt(d_max / d_min) : std::numeric_limits<S>::infinity();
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

  double threshold_;
};

/// The servo's default: `DampedLeastSquares(damping, activation)` computed cheaply.
///
/// The fast path forms the Gram matrix G = AᵀA (AAᵀ for a wide A), factors it as G = L D Lᵀ
/// (a Cholesky factorization without square roots) and inverts it, A⁺ = G⁻¹Aᵀ — the exact
/// Moore–Penrose pseudo-inverse of a full-rank A. It is taken only when a certificate proves σ_min
/// ≥ `activation`: G⁻¹ is symmetric positive definite, so trace(G⁻¹) = Σ 1/σ_i² ≥ 1/σ_min², hence
/// σ_min ≥ 1/√trace(G⁻¹) (and σ_min is at most √K times that bound). Where the certificate fails
/// (near a singularity, a rank loss, a failed factorization) it hands over to
/// `DampedLeastSquares(damping, activation, threshold)`, which finds σ_min exactly by an
/// eigen-decomposition and ramps the damping in. So the output is, to rounding, always that of the
/// adaptive DLS — exact where σ_min ≥ activation, bounded by max(1/ε, 1/(2 μ_max √(1 − μ_max²/ε²)))
/// everywhere — at the cost of an LDLᵀ instead of an eigen-decomposition on well-conditioned tasks.
/// `solve` applies A⁺ to a vector without forming it.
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
    return detail::equilibrated(
        a, a_pinv,
        [this](const Eigen::Matrix<S, R, C>& m, int e, Eigen::Matrix<S, C, R>& out) noexcept {
          return impl(m, e, out);
        });
  }

  /// x = A⁺ r for a tall A without forming A⁺ — what a law needs, since every v = L̂⁺ r: on
  /// the fast path L⁻ᵀ D⁻¹ L⁻¹ (Aᵀ r) with the L⁻¹ the certificate forms anyway (2K² + RK
  /// products instead of the K²R of A⁺ itself). The same A⁺ as `compute` applied in another
  /// order, so equal to rounding, with the same `Info`; the range check reads the Gram
  /// diagonal instead of a pass over A (detail::gram_in_safe_range).
  template <class S, int R, int C>
  Info<S> solve(const Eigen::Matrix<S, R, C>& a, const Eigen::Matrix<S, R, 1>& r,
                Eigen::Matrix<S, C, 1>& x) const noexcept {
    Eigen::Matrix<S, C, C> gram;
    if (!detail::safe_tall_gram(a, gram)) return detail::solve_by_forming(*this, a, r, x);
    Eigen::Matrix<S, C, C> li;
    Eigen::Matrix<S, C, 1> inv_d;
    Info<S> info;
    if (!certify(gram, 0, li, inv_d, info)) return fallback_.solve_with_gram(a, gram, r, x);
    Eigen::Matrix<S, C, 1> y, z;
    parallax::detail::mul_tn(a, r, y);  // Aᵀ r
    for (int i = 0; i < C; ++i) {       // z = D⁻¹ L⁻¹ y (L⁻¹ unit lower triangular)
      S sum = y(i);
      for (int k = 0; k < i; ++k) sum += li(i, k) * y(k);
      z(i) = sum * inv_d(i);
    }
    for (int i = 0; i < C; ++i) {  // x = L⁻ᵀ z
      S sum = z(i);
      for (int k = i + 1; k < C; ++k) sum += li(k, i) * z(k);
      x(i) = sum;
    }
    return info;
  }

 private:
  /// The fast path's test on the Gram matrix of Â (A = 2^e Â): true, with the factors of
  /// G⁻¹ = L⁻ᵀ D⁻¹ L⁻¹ (G = L D Lᵀ; `li` = L⁻¹, `inv_d` = D⁻¹) and the bounds in `info`, when
  /// σ_min ≥ ε is proven.
  template <class S, int K>
  bool certify(const Eigen::Matrix<S, K, K>& gram, int e, Eigen::Matrix<S, K, K>& li,
               Eigen::Matrix<S, K, 1>& inv_d, Info<S>& info) const noexcept {
    // G = L D Lᵀ, L⁻¹ by forward substitution, and trace(G⁻¹) = Σ_i (1/D_i) ‖row i of L⁻¹‖²
    // — by hand (parallax::detail): Eigen's LDLT and its triangular solve take blocked,
    // pivoting paths that are slower at 6 × 6 and cost seconds to compile.
    Eigen::Matrix<S, K, K> l = gram;
    if (!parallax::detail::ldlt_in_place(l, inv_d)) return false;
    parallax::detail::unit_lower_inverse(l, li);
    S tr_inv = S(0), tr = S(0);
    for (int i = 0; i < K; ++i) {
      tr += gram(i, i);
      S row = S(0);
      for (int j = 0; j <= i; ++j) row += li(i, j) * li(i, j);
      tr_inv += inv_d(i) * row;
    }
    if (!(tr_inv > S(0) && std::isfinite(tr_inv) && std::isfinite(tr))) return false;
    const S rel = detail::gram_rank_cut<S>(fallback_.threshold());
    const S sigma_lb = S(1) / std::sqrt(tr_inv);
    const S sigma_ub = std::sqrt(tr);
    if (!(sigma_lb >= std::ldexp(static_cast<S>(fallback_.activation()), -e) &&
          sigma_lb > rel * sigma_ub))
      return false;
    info.status = Status::ok;
    info.rank = K;
    info.sigma_min = sigma_lb;
    info.sigma_max = sigma_ub;
    info.condition = sigma_ub / sigma_lb;
    info.damping = S(0);
    return true;
  }

  template <class S, int R, int C>
  Info<S> impl(const Eigen::Matrix<S, R, C>& a, int e,
               Eigen::Matrix<S, C, R>& a_pinv) const noexcept {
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
    Eigen::Matrix<S, K, K> li;
    Eigen::Matrix<S, K, 1> inv_d;
    Info<S> info;
    if (!certify(gram, e, li, inv_d, info)) return fallback_.impl(a, e, a_pinv);
    Eigen::Matrix<S, K, K> inv;  // G⁻¹ = L⁻ᵀ D⁻¹ L⁻¹, symmetric: each pair once
    for (int j = 0; j < K; ++j)
      for (int i = j; i < K; ++i) {
        S sum = S(0);
        for (int k = i; k < K; ++k) sum += li(k, i) * inv_d(k) * li(k, j);
        inv(i, j) = inv(j, i) = sum;
      }
    if constexpr (kTall) {
      parallax::detail::mul_nt(inv, a, a_pinv);
    } else {
      parallax::detail::mul_tn(a, inv, a_pinv);
    }
    // Finite by construction: |A_ij| ≤ σ_ub and |G⁻¹_ij| ≤ 1/σ_lb², so every entry of
    // G⁻¹Aᵀ is at most K σ_ub/σ_lb² < K/(rel² σ_ub) — with σ_ub ≥ ε, no overflow.
    detail::unscale<S, R, C>(a_pinv, e, info);
    return info;
  }

  static void check(double damping, double activation) {
    constexpr const char* scope = "parallax::pinv::Guarded: ";
    parallax::detail::require(scope, std::isfinite(damping) && damping > 0.0,
                              "damping must be finite and > 0 (it bounds the output at a "
                              "singularity)",
                              damping);
    parallax::detail::require(scope, std::isfinite(activation) && activation > damping,
                              "activation must be finite and > damping", activation);
  }
  DampedLeastSquares fallback_;
};

/// Whether a pseudo-inverse policy applies A⁺ to a vector without forming it (`solve`).
template <class P, class S, int R, int C, class = void>
struct has_solve : std::false_type {};
template <class P, class S, int R, int C>
struct has_solve<
    P, S, R, C,
    std::void_t<decltype(std::declval<const P&>().solve(
        std::declval<const Eigen::Matrix<S, R, C>&>(),
        std::declval<const Eigen::Matrix<S, R, 1>&>(), std::declval<Eigen::Matrix<S, C, 1>&>()))>>
    : std::true_type {};

/// x = A⁺ r by any policy: its `solve` when it has one, else A⁺ from `compute` times r.
template <class Policy, class S, int R, int C>
Info<S> solve(const Policy& policy, const Eigen::Matrix<S, R, C>& a,
              const Eigen::Matrix<S, R, 1>& r, Eigen::Matrix<S, C, 1>& x) noexcept {
  if constexpr (has_solve<Policy, S, R, C>::value) {
    return policy.solve(a, r, x);
  } else {
    return detail::solve_by_forming(policy, a, r, x);
  }
}

}  // namespace parallax::pinv
