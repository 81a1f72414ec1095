/// @file
/// A priori depth: every point at the same Z, as the thesis's monocular runs assume
/// (Z = 1 m, §4.2.1).
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "parallax/core/types.hpp"

namespace parallax::depth {

/// Servo depth policy: every point at the a priori depth `z` [m] (mono; the thesis's 1 m).
struct Fixed {
  double z = 1.0;

  /// Throws `std::invalid_argument` unless z is finite and > 0.
  void validate() const {
    if (!(std::isfinite(z) && z > 0)) {
      std::ostringstream m;
      m << "parallax::depth::Fixed: z must be finite and > 0 [m], got " << z;
      throw std::invalid_argument(m.str());
    }
  }

  /// The depth [m] of any point.
  template <class S = double>
  S depth() const noexcept {
    return static_cast<S>(z);
  }

  /// Fills the N depths [m].
  template <class S, int N>
  void depths(Eigen::Matrix<S, N, 1>& out) const noexcept {
    out.setConstant(static_cast<S>(z));
  }
};

/// 0.1's second spelling of the same idea, a depth typed by its scalar; `depth::Fixed` is the
/// one servo policy now.
template <class S>
struct [[deprecated("use parallax::depth::Fixed")]] FixedDepth {
  using Scalar = S;
  explicit FixedDepth(S z = S(1)) : fixed_{static_cast<double>(z)} { fixed_.validate(); }
  S depth() const noexcept { return fixed_.depth<S>(); }
  template <int N>
  void depths(Eigen::Matrix<S, N, 1> & z) const noexcept {
    fixed_.depths(z);
  }

 private:
  Fixed fixed_;
};

}  // namespace parallax::depth
