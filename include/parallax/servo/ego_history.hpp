/// @file
/// The image motion the camera caused over the recent control cycles: the integral of the
/// ego-motion image velocity L̂·v of the executed twist, kept at each of the last K updates in a
/// fixed ring. With it the servo predicts a frame captured a latency ago by what the arm really
/// did since, not by its velocity now (`Servo::Config::integrate_ego_motion`). Allocation-free
/// and `noexcept`.
#pragma once

#include <array>

#include "parallax/core/types.hpp"

namespace parallax::servo {

/// The running integral D(t) = ∫ ego(τ) dτ of P image points' ego-motion velocity, sampled at
/// the last K calls of `advance`.
template <class S, int P, int K = 512>
class EgoHistory {
  static_assert(K >= 2, "parallax::servo::EgoHistory: K must be at least 2");

 public:
  using ImagePoints = Eigen::Matrix<S, 2, P>;

  /// Forgets the history.
  void reset() noexcept {
    count_ = 0;
    newest_ = 0;
    total_.setZero();
  }

  /// Time `t` [s]: the velocity `v` [units/s] has held since the last call. A time before the
  /// last one, or non-finite input, is ignored.
  void advance(S t, const ImagePoints& v) noexcept {
    if (!is_finite(t) || !all_finite(v)) return;
    if (count_ > 0) {
      const S dt = t - times_[newest_];
      if (!(dt >= S(0))) return;
      total_ += v * dt;
      if (dt == S(0)) {  // the same instant: the newest entry is this one
        d_[newest_] = total_;
        return;
      }
    }
    newest_ = count_ == 0 ? 0 : (newest_ + 1) % K;
    times_[newest_] = t;
    d_[newest_] = total_;
    if (count_ < K) ++count_;
  }

  /// The mean ego-motion velocity over [t0, t1] [units/s]: the integral's change over it
  /// divided by its length, where the history covers it; beyond the newest entry `v_now`
  /// holds, before the oldest the oldest entry's value. `v_now` if t1 − t0 is not positive or
  /// there is no history.
  ImagePoints mean_velocity(S t0, S t1, const ImagePoints& v_now) const noexcept {
    if (count_ == 0 || !(t1 - t0 > S(1e-9)) || !is_finite(t0) || !is_finite(t1)) return v_now;
    return (at(t1, v_now) - at(t0, v_now)) / (t1 - t0);
  }

  int size() const noexcept { return count_; }

 private:
  /// D(t) by linear interpolation between the entries around t.
  ImagePoints at(S t, const ImagePoints& v_now) const noexcept {
    const S t_new = times_[newest_];
    if (t >= t_new) return d_[newest_] + v_now * (t - t_new);
    const int oldest = count_ < K ? 0 : (newest_ + 1) % K;
    if (t <= times_[oldest]) return d_[oldest];
    int j = newest_;  // the entry at or after t; walk back to the one before it
    for (int n = 1; n < count_; ++n) {
      const int i = (j + K - 1) % K;
      if (times_[i] <= t) {
        const S w = (t - times_[i]) / (times_[j] - times_[i]);
        return d_[i] + w * (d_[j] - d_[i]);
      }
      j = i;
    }
    return d_[oldest];
  }

  std::array<S, K> times_{};
  std::array<ImagePoints, K> d_{};
  ImagePoints total_ = ImagePoints::Zero();
  int count_ = 0, newest_ = 0;
};

}  // namespace parallax::servo
