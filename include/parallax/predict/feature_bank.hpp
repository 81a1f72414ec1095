/// @file
/// A bank of identical per-point predictors for the N image points of a target (N points for
/// mono, 2N for a stereo pair), updated at the camera rate with variable dt and queried at
/// any time ahead — to compensate the vision latency and to run the controller faster than
/// the camera. Points missing from a frame (occlusion) keep being predicted and are flagged;
/// one that comes back within its filter's gate of that prediction continues its track.
#pragma once

#include <array>
#include <type_traits>

#include "parallax/predict/filter.hpp"

namespace parallax::predict {

/// N filters of type `F` (e.g. `KalmanFilter<ConstantVelocity<double>>`) on a shared clock.
template <class F, int N>
class FeatureBank {
 public:
  using Filter = F;
  using Scalar = typename F::Scalar;
  using S = Scalar;
  static constexpr int kPoints = N;
  using ImagePoints = Eigen::Matrix<S, 2, N>;  ///< one image point per column
  using Points [[deprecated("use ImagePoints")]] = ImagePoints;
  using Mask = std::array<bool, N>;

  /// @param max_missing_frames a point unseen for more than this many frames is `lost`
  ///        (still predicted, but no longer trusted)
  explicit FeatureBank(const typename F::Model& model = typename F::Model(),
                       const FilterConfig<S>& config = FilterConfig<S>(),
                       int max_missing_frames = 15)
      : max_missing_(max_missing_frames) {
    if (max_missing_frames < 0)
      throw std::invalid_argument(
          "parallax::predict::FeatureBank: max_missing_frames must be >= 0");
    for (int i = 0; i < N; ++i) filters_[i] = F(model, config);
    missing_.fill(max_missing_ + 1);
    status_.fill(Status::degenerate);
  }

  /// Starts every point at `z0` captured at time `t` [s]; points with `valid[i] = false`
  /// start lost and begin at their first measurement.
  Status reset(S t, const ImagePoints& z0, const Mask& valid) noexcept {
    if (!is_finite(t)) return Status::invalid_argument;
    time_ = t;
    started_ = true;
    for (int i = 0; i < N; ++i) {
      const Vec2<S> z = z0.col(i);
      if (valid[i] && filters_[i].reset(z) == Status::ok) {
        missing_[i] = 0;
        status_[i] = Status::ok;
        bridged_[i] = true;
      } else {
        missing_[i] = max_missing_ + 1;
        status_[i] = Status::degenerate;
        bridged_[i] = false;
      }
    }
    return Status::ok;
  }

  /// Incorporates the frame captured at `t` [s]: each filter is predicted from the bank's time
  /// to t with its ego-motion image velocity `ego.col(i)` [units/s], then updated where
  /// `valid[i]`. Frames must come in capture order: t earlier than the last frame gives
  /// stale_input and changes nothing. Per-point outcomes are in `point_status(i)`.
  Status observe(S t, const ImagePoints& z, const Mask& valid,
                 const ImagePoints& ego = ImagePoints::Zero()) noexcept {
    if (!is_finite(t)) return Status::invalid_argument;
    if (!all_finite(ego)) return Status::non_finite_input;
    if (!started_) {
      reset(t, z, valid);
      return Status::ok;
    }
    if (t < time_) return Status::stale_input;
    const S dt = t - time_;
    // A frame closer than min_dt to the last counts as simultaneous with it: no
    // prediction over a vanishing interval, and the bank's clock stays where the filters are.
    const bool advance = dt >= filters_[0].config().min_dt && dt > S(0);
    for (int i = 0; i < N; ++i) {
      Status gap = Status::ok;
      if (advance) {
        const Status ps = filters_[i].predict(dt, Vec2<S>(ego.col(i)));
        if (ps != Status::ok) {
          status_[i] = ps;
          bridged_[i] = false;  // not propagated to now: its prediction is of another time
        }
        // Not propagated (a gap beyond max_dt, a step that would overflow): what it holds is
        // of another time, so the point starts again at its next measurement.
        if (ps != Status::ok && ps != Status::stale_input) {
          missing_[i] = max_missing_ + 1;
          gap = ps;
        }
      }
      const Vec2<S> zi = z.col(i);
      if (!valid[i] || !all_finite(zi)) {
        if (missing_[i] <= max_missing_) ++missing_[i];
        status_[i] = valid[i] ? Status::non_finite_input : Status::stale_input;
        continue;
      }
      if (missing_[i] > max_missing_) {  // lost (or never seen)
        // Propagated all along and back within the gate of its prediction: the same point,
        // and its velocity holds what the frames before the gap said. A restart would begin
        // it at rest and give the servo a wrong feed-forward for its first frames.
        const Status resumed = bridged_[i] ? filters_[i].update(zi) : Status::ok;
        if (bridged_[i] && resumed == Status::ok) {
          status_[i] = Status::ok;
          missing_[i] = 0;
          continue;
        }
        filters_[i].reset(zi);
        // Restarted because the gap could not be bridged, or the point came back outside the
        // gate: say so (the point holds the measurement, its velocity is lost).
        status_[i] = gap != Status::ok ? gap : resumed;
        bridged_[i] = true;
        missing_[i] = 0;
        continue;
      } else {
        status_[i] = filters_[i].update(zi);
      }
      missing_[i] = status_[i] == Status::ok ? 0 : missing_[i] + (missing_[i] <= max_missing_);
    }
    if (advance) time_ = t;
    return Status::ok;
  }

  /// Predicted positions at time `t` [s] (≥ the last frame's time; earlier gives the filtered
  /// positions), with the camera expected to keep causing `ego`. The bank is not changed.
  ImagePoints positions_at(S t, const ImagePoints& ego = ImagePoints::Zero()) const noexcept {
    ImagePoints out;
    const S tau = t - time_;
    for (int i = 0; i < N; ++i) out.col(i) = filters_[i].position_ahead(tau, Vec2<S>(ego.col(i)));
    return out;
  }

  /// The targets' own image velocities [units/s].
  ImagePoints velocities() const noexcept {
    ImagePoints out;
    for (int i = 0; i < N; ++i) out.col(i) = filters_[i].velocity();
    return out;
  }

  /// Time of the last incorporated frame [s].
  S time() const noexcept { return time_; }
  /// Frames since point i was last measured (0: measured in the last frame).
  int frames_missing(int i) const noexcept { return missing_[i]; }
  /// True when point i was not measured in the last frame (occluded, invalid or an outlier).
  bool missing(int i) const noexcept { return missing_[i] > 0; }
  /// True when point i has been missing for more than `max_missing_frames` (still predicted;
  /// its next measurement continues the track if it lies within the filter's gate).
  bool lost(int i) const noexcept { return missing_[i] > max_missing_; }
  /// How many points are not lost.
  int tracked_count() const noexcept {
    int n = 0;
    for (int i = 0; i < N; ++i) n += lost(i) ? 0 : 1;
    return n;
  }
  /// The outcome of point i in the last frame: ok, the update's status, stale_input (not
  /// measured), non_finite_input, or, when a lost point had to start again from its
  /// measurement, the prediction's failure (invalid_argument for a gap beyond `max_dt`) or
  /// the refused update (outlier: it came back outside the gate of its prediction).
  Status point_status(int i) const noexcept { return status_[i]; }
  const F& filter(int i) const noexcept { return filters_[i]; }

 private:
  std::array<F, N> filters_;
  std::array<int, N> missing_;
  std::array<Status, N> status_;
  std::array<bool, N> bridged_{};  ///< propagated to the bank's time since its last start
  int max_missing_;
  S time_ = S(0);
  bool started_ = false;
};

/// Servo predictor policy: no prediction — the servo uses the last measured features as they
/// are (the thesis's fixed-target runs).
struct None {
  template <class S, int P>
  class Runtime {
   public:
    using ImagePoints = Eigen::Matrix<S, 2, P>;
    using Points [[deprecated("use ImagePoints")]] = ImagePoints;
    using Mask = std::array<bool, P>;
    /// The servo need not compute the ego-motion input L̂·v for this predictor: it has no use for
    /// it.
    static constexpr bool kUsesEgoMotion = false;
    explicit Runtime(const None& = None()) { valid_.fill(false); }
    Status observe(S t, const ImagePoints& z, const Mask& valid,
                   const ImagePoints& = ImagePoints::Zero()) noexcept {
      if (!is_finite(t)) return Status::invalid_argument;
      if (started_ && t < time_) return Status::stale_input;
      for (int i = 0; i < P; ++i) {
        valid_[i] = valid[i] && all_finite(z.col(i));
        if (valid_[i]) last_.col(i) = z.col(i);
      }
      time_ = t;
      started_ = true;
      return Status::ok;
    }
    ImagePoints positions_at(S, const ImagePoints& = ImagePoints::Zero()) const noexcept {
      return last_;
    }
    ImagePoints velocities() const noexcept { return ImagePoints::Zero(); }
    bool lost(int i) const noexcept { return !valid_[i]; }
    int tracked_count() const noexcept {
      int n = 0;
      for (bool v : valid_) n += v ? 1 : 0;
      return n;
    }
    S time() const noexcept { return time_; }

   private:
    ImagePoints last_ = ImagePoints::Zero();
    Mask valid_;
    S time_ = S(0);
    bool started_ = false;
  };
};

/// Servo predictor policy: a `FeatureBank` of filters `F`, one per image point, fed the
/// ego-motion input L·v of the servo's last command (or of `Servo::set_executed_twist`).
template <class F>
struct Bank {
  typename F::Model model = typename F::Model();
  FilterConfig<typename F::Scalar> config = FilterConfig<typename F::Scalar>();
  int max_missing_frames = 15;
  /// false: the filters get no ego-motion input (zero), as the thesis's filters have none
  /// (§3, eqs 3.1–3.36): they then estimate the features' whole image motion, the camera's
  /// part included (docs/estimation.md).
  bool ego_motion = true;
  template <class S, int P>
  struct Runtime : FeatureBank<F, P> {
    static_assert(std::is_same_v<S, typename F::Scalar>,
                  "parallax::predict::Bank: the filter's Scalar must be the servo's Scalar");
    using Base = FeatureBank<F, P>;
    using ImagePoints = typename Base::ImagePoints;
    using Points [[deprecated("use ImagePoints")]] = ImagePoints;
    using Mask = typename Base::Mask;
    static constexpr bool kUsesEgoMotion = true;
    explicit Runtime(const Bank& b)
        : Base(b.model, b.config, b.max_missing_frames), ego_motion_(b.ego_motion) {}
    Status observe(S t, const ImagePoints& z, const Mask& valid,
                   const ImagePoints& ego = ImagePoints::Zero()) noexcept {
      return Base::observe(t, z, valid, ego_motion_ ? ego : ImagePoints::Zero());
    }
    ImagePoints positions_at(S t, const ImagePoints& ego = ImagePoints::Zero()) const noexcept {
      return Base::positions_at(t, ego_motion_ ? ego : ImagePoints::Zero());
    }

   private:
    bool ego_motion_;
  };
};

}  // namespace parallax::predict
