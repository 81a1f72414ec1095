/// @file
/// The law of the Python tracking servos, chosen by name when the servo is made: one of the
/// four laws of parallax/control/law.hpp. A servo with `LawChoice` runs, each cycle, the
/// chosen law's own `feature_velocity` on the same inputs, so its twists are those of the C++
/// servo with that law as its policy, to the bit. One compiled servo per feature and point
/// count serves all four laws (build cost).
#pragma once

#include <Eigen/Core>
#include <string>

#include "parallax/control/law.hpp"

namespace parallax::python {

struct LawChoice {
  enum class Kind { proportional, integral, feed_forward, predictor_feed_forward };
  Kind kind = Kind::predictor_feed_forward;
  control::Gain gain = control::Gain::constant(0.5);                     ///< λ of every kind
  double integral_gain = control::ProportionalIntegral().integral_gain;  ///< integral only
  double max_integral = control::ProportionalIntegral().max_integral;    ///< integral only
  double smoothing = control::FeedForward().smoothing;                   ///< feed_forward only

  /// "proportional" (eq 2.4), "integral" (eqs 2.7 + 2.8), "feed_forward" (eqs 2.7 + 2.9,
  /// erratum 3), "predictor_feed_forward"; false for another name.
  static bool kind_of(const std::string& name, Kind& out) {
    if (name == "proportional")
      out = Kind::proportional;
    else if (name == "integral")
      out = Kind::integral;
    else if (name == "feed_forward")
      out = Kind::feed_forward;
    else if (name == "predictor_feed_forward")
      out = Kind::predictor_feed_forward;
    else
      return false;
    return true;
  }

  control::Proportional proportional_law() const { return {gain}; }
  control::ProportionalIntegral integral_law() const { return {gain, integral_gain, max_integral}; }
  control::FeedForward feed_forward_law() const { return {gain, smoothing}; }
  control::PredictorFeedForward predictor_law() const { return {gain}; }

  /// The chosen law's validate() (its message names the law and the field).
  void validate() const {
    switch (kind) {
      case Kind::proportional:
        return proportional_law().validate();
      case Kind::integral:
        return integral_law().validate();
      case Kind::feed_forward:
        return feed_forward_law().validate();
      case Kind::predictor_feed_forward:
        return predictor_law().validate();
    }
  }

  template <class S, int M>
  struct Memory {
    typename control::Proportional::template Memory<S, M> proportional;
    typename control::ProportionalIntegral::template Memory<S, M> integral;
    typename control::FeedForward::template Memory<S, M> feed_forward;
    typename control::PredictorFeedForward::template Memory<S, M> predictor;
    void reset() noexcept {
      proportional.reset();
      integral.reset();
      feed_forward.reset();
      predictor.reset();
    }
  };

  template <class S, int M>
  Eigen::Matrix<S, M, 1> feature_velocity(const control::LawInput<S, M>& in,
                                          Memory<S, M>& mem) const noexcept {
    switch (kind) {
      case Kind::proportional:
        return proportional_law().feature_velocity(in, mem.proportional);
      case Kind::integral:
        return integral_law().feature_velocity(in, mem.integral);
      case Kind::feed_forward:
        return feed_forward_law().feature_velocity(in, mem.feed_forward);
      case Kind::predictor_feed_forward:
        break;
    }
    return predictor_law().feature_velocity(in, mem.predictor);
  }
  template <class S, int M>
  Twist<S> compute(const control::LawInput<S, M>& in, Memory<S, M>& mem) const noexcept {
    return control::detail::apply_pinv(in.pseudo_inverse, feature_velocity(in, mem));
  }
};

}  // namespace parallax::python
