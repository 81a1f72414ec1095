/// @file
/// A priori depth: every point at the same Z, as the thesis's monocular runs assume
/// (Z = 1 m, §4.2.1).
#pragma once

#include <sstream>
#include <stdexcept>

#include "parallax/core/types.hpp"

namespace parallax::depth {

/// A constant depth Z [m] for every point.
template <class S>
struct FixedDepth {
  using Scalar = S;

  /// @param z depth [m], finite and > 0 (throws `std::invalid_argument` otherwise)
  explicit FixedDepth(S z = S(1)) : z_(z) {
    if (!(is_finite(z) && z > S(0))) {
      std::ostringstream m;
      m << "parallax::depth::FixedDepth: z must be finite and > 0 [m], got " << z;
      throw std::invalid_argument(m.str());
    }
  }

  /// The depth [m] of any point.
  S depth() const noexcept { return z_; }

  /// Fills the N depths [m].
  template <int N>
  void depths(Eigen::Matrix<S, N, 1>& z) const noexcept {
    z.setConstant(z_);
  }

 private:
  S z_;
};

/// Servo depth policy: every point at the a priori depth `z` [m] (mono; the thesis's 1 m).
struct Fixed {
  double z = 1.0;
  void validate() const { FixedDepth<double> check(z); (void)check; }
};

}  // namespace parallax::depth
