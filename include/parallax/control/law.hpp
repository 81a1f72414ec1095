/// @file
/// Control laws of image-based visual servoing (thesis §2.1): proportional (eq 2.4), with an
/// integral estimate of the target motion (eqs 2.7 + 2.8), with a feed-forward estimate
/// (eqs 2.7 + 2.9, erratum 3), and with the predictors' estimate of the target's own image
/// velocity (beyond the thesis). All gains are positive (erratum 4): with e = s − s*, the
/// stable law is v = −λ L̂⁺ e.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "parallax/core/types.hpp"
#include "parallax/detail/require.hpp"
#include "parallax/detail/small_matrix.hpp"

namespace parallax::control {

namespace detail {
/// The scope of a law's messages: "parallax::control::<law>: ".
inline std::string scope(const char* law) {
  return std::string("parallax::control::") + law + ": ";
}
/// v = L̂⁺ r for a feature-space vector r. The laws build r and the twist with loops rather
/// than expression templates (build cost, docs/performance.md).
template <class S, int M>
Twist<S> apply_pinv(const Eigen::Matrix<S, 6, M>& pinv, const Eigen::Matrix<S, M, 1>& r) noexcept {
  Twist<S> v;
  parallax::detail::mul(pinv, r, v);
  return v;
}
}  // namespace detail

/// λ(‖e‖) = (λ0 − λ∞) exp(−λ'0 ‖e‖ / (λ0 − λ∞)) + λ∞: λ0 at zero error, λ∞ for a large one,
/// slope λ'0 at zero (the adaptive gain of ViSP's vpAdaptiveGain). λ0 = λ∞ is a constant gain.
struct Gain {
  double at_zero = 0.5;      ///< λ0 > 0 [1/s]
  double at_infinity = 0.5;  ///< λ∞ > 0 [1/s]
  double slope = 0.0;        ///< λ'0 ≥ 0 [1/s per unit of ‖e‖]

  static Gain constant(double lambda) { return Gain{lambda, lambda, 0.0}; }
  static Gain adaptive(double l0, double linf, double slope0) { return Gain{l0, linf, slope0}; }

  void validate(const char* law) const {
    parallax::detail::require(
        detail::scope(law), std::isfinite(at_zero) && at_zero > 0,
        "gain at zero error must be finite and > 0 (erratum 4: positive gains)", at_zero);
    parallax::detail::require(detail::scope(law), std::isfinite(at_infinity) && at_infinity > 0,
                              "gain at infinity must be finite and > 0", at_infinity);
    parallax::detail::require(detail::scope(law), std::isfinite(slope) && slope >= 0,
                              "gain slope must be finite and >= 0", slope);
  }

  /// λ(‖e‖) for the error vector `e`; a constant gain does not compute the norm.
  template <class Derived>
  typename Derived::Scalar at(const Eigen::MatrixBase<Derived>& e) const noexcept {
    using S = typename Derived::Scalar;
    if (at_zero == at_infinity) return static_cast<S>(at_zero);
    return (*this)(e.norm());
  }

  template <class S>
  S operator()(S error_norm) const noexcept {
    const S d = static_cast<S>(at_zero - at_infinity);
    if (d == S(0) || !(error_norm > S(0)))
      return static_cast<S>(error_norm > S(0) ? at_infinity : at_zero);
    return d * std::exp(-static_cast<S>(slope) * error_norm / d) + static_cast<S>(at_infinity);
  }
};

/// What a law sees each cycle. M is the feature dimension.
///
/// A law is `validate()`, `Memory<S, M>` and `compute(in, memory)`, which returns the twist.
/// A law whose twist is v = L̂⁺ r may also declare `feature_velocity(in, memory)`, which
/// returns r, the feature velocity it asks for: the servo then applies L̂⁺ to r by its
/// pseudo-inverse's `solve`, without forming L̂⁺ (cheaper), and calls `feature_velocity`
/// instead of `compute`. That function must not read `pseudo_inverse`, which the servo
/// forms only when asked (`Servo::state()`). Every law of this header does both.
template <class S, int M>
struct LawInput {
  const Eigen::Matrix<S, M, 1>& error;           ///< e = s − s*
  const Eigen::Matrix<S, M, 6>& interaction;     ///< L̂
  const Eigen::Matrix<S, 6, M>& pseudo_inverse;  ///< L̂⁺
  S dt;  ///< time since the last cycle [s]; laws use only dt > 0 (0 before the first cycle)
  const Twist<S>& last_twist;                     ///< the command of the last cycle
  const Eigen::Matrix<S, M, 1>& target_velocity;  ///< ṡ of the target alone (predictors), or 0
};

/// Whether `Law` declares `feature_velocity` (see LawInput).
template <class Law, class S, int M, class = void>
struct has_feature_velocity : std::false_type {};
template <class Law, class S, int M>
struct has_feature_velocity<Law, S, M,
                            std::void_t<decltype(std::declval<const Law&>().feature_velocity(
                                std::declval<const LawInput<S, M>&>(),
                                std::declval<typename Law::template Memory<S, M>&>()))>>
    : std::true_type {};

/// v = −λ L̂⁺ e (eq 2.4).
struct Proportional {
  Gain gain = Gain::constant(0.5);
  void validate() const { gain.validate("Proportional"); }
  template <class S, int M>
  struct Memory {
    void reset() noexcept {}
  };
  /// The feature velocity asked for, r = −λ e (v = L̂⁺ r).
  template <class S, int M>
  Eigen::Matrix<S, M, 1> feature_velocity(const LawInput<S, M>& in, Memory<S, M>&) const noexcept {
    const S g = gain.at(in.error);
    Eigen::Matrix<S, M, 1> r;
    for (int i = 0; i < M; ++i) r(i) = -g * in.error(i);
    return r;
  }
  template <class S, int M>
  Twist<S> compute(const LawInput<S, M>& in, Memory<S, M>& mem) const noexcept {
    return detail::apply_pinv(in.pseudo_inverse, feature_velocity(in, mem));
  }
};

/// v = L̂⁺ (−λ e − μ_I Σ e_i Δt_i) (eqs 2.7 + 2.8). The thesis's sum has no Δt; with it the
/// integral gain μ_I [1/s²] does not depend on the control rate (μ_I,thesis = μ_I Δt). The
/// integral is clamped to `max_integral` in norm (anti-windup) and reset with the memory.
struct ProportionalIntegral {
  Gain gain = Gain::constant(0.5);
  double integral_gain = 0.1;  ///< μ_I ≥ 0 [1/s²]
  double max_integral = 1.0;   ///< bound on ‖Σ e Δt‖ [feature units · s]
  void validate() const {
    gain.validate("ProportionalIntegral");
    parallax::detail::require(detail::scope("ProportionalIntegral"),
                              std::isfinite(integral_gain) && integral_gain >= 0,
                              "integral_gain must be finite and >= 0 (erratum 4)", integral_gain);
    parallax::detail::require(detail::scope("ProportionalIntegral"),
                              std::isfinite(max_integral) && max_integral > 0,
                              "max_integral must be finite and > 0", max_integral);
  }
  template <class S, int M>
  struct Memory {
    Eigen::Matrix<S, M, 1> sum = Eigen::Matrix<S, M, 1>::Zero();
    void reset() noexcept { sum.setZero(); }
  };
  /// The feature velocity asked for, r = −λ e − μ_I Σ e_i Δt_i (v = L̂⁺ r); advances the sum.
  template <class S, int M>
  Eigen::Matrix<S, M, 1> feature_velocity(const LawInput<S, M>& in,
                                          Memory<S, M>& mem) const noexcept {
    // Eq 2.8 sums e_0 … e_{k−1}: the integral used now excludes the current error. A dt that
    // is negative, zero or non-finite adds nothing: time going back never runs it in reverse.
    const S g = gain.at(in.error), mu = static_cast<S>(integral_gain);
    const S dt = (is_finite(in.dt) && in.dt > S(0)) ? in.dt : S(0);
    Eigen::Matrix<S, M, 1> r;
    S n2 = S(0);
    for (int i = 0; i < M; ++i) {
      r(i) = -g * in.error(i) - mu * mem.sum(i);
      mem.sum(i) += in.error(i) * dt;
      n2 += mem.sum(i) * mem.sum(i);
    }
    const S n = std::sqrt(n2);
    if (n > static_cast<S>(max_integral)) {
      const S k = static_cast<S>(max_integral) / n;
      for (int i = 0; i < M; ++i) mem.sum(i) *= k;
    }
    return r;
  }
  template <class S, int M>
  Twist<S> compute(const LawInput<S, M>& in, Memory<S, M>& mem) const noexcept {
    return detail::apply_pinv(in.pseudo_inverse, feature_velocity(in, mem));
  }
};

/// v = L̂⁺ (−λ e − ∂ê/∂t) with ∂ê/∂t = (e_k − e_{k−1})/Δt − L̂ v_{k−1} (eqs 2.7 + 2.9; erratum 3:
/// eq 2.9 prints L̂⁺, which has the wrong shape). The estimate is smoothed by an exponential
/// filter of time constant `smoothing` [s] (0: none), since differencing amplifies noise.
struct FeedForward {
  Gain gain = Gain::constant(0.5);
  double smoothing = 0.1;  ///< time constant of the ∂e/∂t smoothing [s], ≥ 0
  void validate() const {
    gain.validate("FeedForward");
    parallax::detail::require(detail::scope("FeedForward"),
                              std::isfinite(smoothing) && smoothing >= 0,
                              "smoothing must be finite and >= 0 [s]", smoothing);
  }
  template <class S, int M>
  struct Memory {
    Eigen::Matrix<S, M, 1> last_error = Eigen::Matrix<S, M, 1>::Zero();
    Eigen::Matrix<S, M, 1> estimate = Eigen::Matrix<S, M, 1>::Zero();
    bool primed = false;
    void reset() noexcept {
      last_error.setZero();
      estimate.setZero();
      primed = false;
    }
  };
  /// The feature velocity asked for, r = −λ e − ∂ê/∂t (v = L̂⁺ r); advances the estimate.
  template <class S, int M>
  Eigen::Matrix<S, M, 1> feature_velocity(const LawInput<S, M>& in,
                                          Memory<S, M>& mem) const noexcept {
    if (mem.primed && is_finite(in.dt) && in.dt > S(0)) {  // no difference over dt ≤ 0
      Eigen::Matrix<S, M, 1> lv;                           // L̂ v_{k−1}
      parallax::detail::mul(in.interaction, in.last_twist, lv);
      const S tau = static_cast<S>(smoothing);
      const S w = tau > S(0) ? in.dt / (tau + in.dt) : S(1);
      for (int i = 0; i < M; ++i) {
        const S raw = (in.error(i) - mem.last_error(i)) / in.dt - lv(i);
        mem.estimate(i) += w * (raw - mem.estimate(i));
      }
    }
    mem.last_error = in.error;
    mem.primed = true;
    const S g = gain.at(in.error);
    Eigen::Matrix<S, M, 1> r;
    for (int i = 0; i < M; ++i) r(i) = -g * in.error(i) - mem.estimate(i);
    return r;
  }
  template <class S, int M>
  Twist<S> compute(const LawInput<S, M>& in, Memory<S, M>& mem) const noexcept {
    return detail::apply_pinv(in.pseudo_inverse, feature_velocity(in, mem));
  }
};

/// v = L̂⁺ (−λ e − ṡ_target) with ṡ_target the target's own image velocity from the predictor
/// bank (its velocity state, which excludes the camera-induced part L·v when the bank is fed
/// the ego-motion input). Beyond the thesis.
struct PredictorFeedForward {
  Gain gain = Gain::constant(0.5);
  void validate() const { gain.validate("PredictorFeedForward"); }
  template <class S, int M>
  struct Memory {
    void reset() noexcept {}
  };
  /// The feature velocity asked for, r = −λ e − ṡ_target (v = L̂⁺ r).
  template <class S, int M>
  Eigen::Matrix<S, M, 1> feature_velocity(const LawInput<S, M>& in, Memory<S, M>&) const noexcept {
    const S g = gain.at(in.error);
    Eigen::Matrix<S, M, 1> r;
    for (int i = 0; i < M; ++i) r(i) = -g * in.error(i) - in.target_velocity(i);
    return r;
  }
  template <class S, int M>
  Twist<S> compute(const LawInput<S, M>& in, Memory<S, M>& mem) const noexcept {
    return detail::apply_pinv(in.pseudo_inverse, feature_velocity(in, mem));
  }
};

}  // namespace parallax::control
