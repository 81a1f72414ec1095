/// @file
/// Which interaction matrix the control law inverts (thesis §2.1, after eq 2.22): the current
/// one, the one at the desired pose, or Malis's mean ½(L + L*).
#pragma once

#include "parallax/core/types.hpp"

namespace parallax::interaction {

/// L̂ = L(s, Z): needs the current depths (stereo gives them every frame).
struct Current {
  static constexpr bool kNeedsCurrent = true;
  static constexpr bool kNeedsDesired = false;
  template <class M>
  static void select(const M& current, const M& /*desired*/, M& out) noexcept {
    out = current;
  }
};

/// L̂ = L(s*, Z*): constant, computed once at the desired pose.
struct Desired {
  static constexpr bool kNeedsCurrent = false;
  static constexpr bool kNeedsDesired = true;
  template <class M>
  static void select(const M& /*current*/, const M& desired, M& out) noexcept {
    out = desired;
  }
};

/// L̂ = ½ (L + L*) (Malis), whose pseudo-inverse the law then uses.
struct Mean {
  static constexpr bool kNeedsCurrent = true;
  static constexpr bool kNeedsDesired = true;
  template <class M>
  static void select(const M& current, const M& desired, M& out) noexcept {
    out = (current + desired) * typename M::Scalar(0.5);
  }
};

}  // namespace parallax::interaction
