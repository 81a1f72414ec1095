/// @file
/// The servo host (design.md §4), the top floor of the library: composes a feature type
/// (servo/feature.hpp), a depth policy, the choice of interaction matrix, a predictor, a
/// control law and a pseudo-inverse into one `noexcept`, allocation-free `update`. The host
/// knows no feature type: mono and stereo image points (servo/image_points.hpp), the
/// triangulated 3-D point (servo/stereo_point_3d.hpp) and a caller's own feature are the same
/// host. The output is the twist of the camera (mono) or of the sensor frame {S} (stereo),
/// expressed in that frame [m/s, rad/s].
#pragma once

#include <algorithm>
#include <array>
#include <type_traits>

#include "parallax/control/law.hpp"
#include "parallax/core/pinv.hpp"
#include "parallax/interaction/choice.hpp"
#include "parallax/predict/feature_bank.hpp"
#include "parallax/servo/ego_history.hpp"
#include "parallax/servo/feature.hpp"
#include "parallax/servo/image_points.hpp"

namespace parallax::servo {

namespace detail {
/// Whether a predictor runtime says which points it did not measure in the last frame
/// (`missing(i)`, as `predict::FeatureBank`); one that does not has every point not lost
/// measured.
template <class P, class = void>
struct HasMissing : std::false_type {};
template <class P>
struct HasMissing<P, std::void_t<decltype(std::declval<const P&>().missing(0))>> : std::true_type {
};
}  // namespace detail

/// What the host computed in its last `update`, for callers that log, plot or add terms.
/// M rows of s; K rows of the measurement (K = M for image points).
template <class S, int M, int K = M>
struct ServoState {
  Eigen::Matrix<S, M, 1> features = Eigen::Matrix<S, M, 1>::Zero();         ///< s used (predicted)
  Eigen::Matrix<S, M, 1> error = Eigen::Matrix<S, M, 1>::Zero();            ///< e = s − s*
  Eigen::Matrix<S, M, 6> interaction = Eigen::Matrix<S, M, 6>::Zero();      ///< L̂
  Eigen::Matrix<S, 6, M> pseudo_inverse = Eigen::Matrix<S, 6, M>::Zero();   ///< L̂⁺
  Eigen::Matrix<S, M, 1> target_velocity = Eigen::Matrix<S, M, 1>::Zero();  ///< predictors' ṡ
  /// The predicted measurement s was formed from: normalized image points (a lost point's
  /// replaced by its desired view).
  Eigen::Matrix<S, K, 1> measurement = Eigen::Matrix<S, K, 1>::Zero();
  pinv::Info<S> pinv;                 ///< rank, condition number, damping of L̂⁺
  Twist<S> twist = Twist<S>::Zero();  ///< the command
  Status status = Status::stale_input;
};

/// The servo host. Policies:
/// - `Features`: any feature type (servo/feature.hpp): `MonoPoints<S, N>`,
///   `StereoPoints<S, N>` (with its rig), `StereoPoints3D<S, N>`, or one of the caller's;
/// - `Depth`: what the feature type accepts (`depth::Fixed` for mono points,
///   `depth::Triangulated` for stereo);
/// - `Choice`: `interaction::Current`, `Desired` or `Mean`;
/// - `Predictor`: `predict::None` or `predict::Bank<Filter>`, over the measured image points;
/// - `Law`: `control::Proportional`, `ProportionalIntegral`, `FeedForward`,
///   `PredictorFeedForward`;
/// - `Pinv`: `pinv::Guarded` (default), `Svd`, `DampedLeastSquares`, `NormalEquations`.
template <class Features, class Depth, class Choice = interaction::Current,
          class Predictor = predict::None, class Law = control::Proportional,
          class Pinv = pinv::Guarded>
class Servo {
  static_assert(is_feature_v<Features>,
                "parallax::servo::Servo: Features must model the feature concept (derive from "
                "servo::Feature<F> and declare Scalar, kGroups, kRowsPerGroup, kCameras)");

 public:
  using Scalar = typename Features::Scalar;
  using S = Scalar;
  using FeaturePolicy = Features;
  using Types = FeatureTypes<Features>;
  static constexpr int kCameras = Features::kCameras;
  static constexpr bool kStereo = kCameras == 2;
  static constexpr int kDim = Types::kDim;
  static constexpr int kMeasurementDim = Types::kMeasurementDim;
  static constexpr int kImagePoints = Types::kChannels;
  static constexpr int kPoints = Features::kGroups;
  using FeatureVector = typename Types::Vector;
  using Measurement = typename Types::Measurement;
  using ImagePoints = Eigen::Matrix<S, 2, kImagePoints>;
  using Mask = std::array<bool, kImagePoints>;
  using GroupMask = typename Types::GroupMask;
  using PredictorRuntime = typename Predictor::template Runtime<S, kImagePoints>;

  static_assert(std::is_floating_point_v<S>,
                "parallax::servo::Servo: Scalar must be float or double");
  static_assert(kDim >= 6,
                "parallax::servo::Servo: need at least 6 feature rows for a 6-DOF twist");
  static_assert(Features::template accepts_depth<Depth>,
                "parallax::servo::Servo: the feature type does not take this depth policy "
                "(stereo features need depth::Triangulated, mono features a mono depth policy "
                "such as depth::Fixed)");

  struct Config {
    Features features{};
    Depth depth{};
    Predictor predictor{};
    Law law{};
    Pinv pinv{};
    FeatureVector desired = FeatureVector::Zero();  ///< s* (normalized for image points)
    double stale_timeout = 0.25;  ///< features older than this [s] give a zero twist
    /// Latency compensation by what the arm did: true, a frame captured a latency ago is
    /// predicted to now (and the filters from frame to frame) by the image motion the executed
    /// twists caused over that time, integrated over the last 512 updates
    /// (servo/ego_history.hpp); false, by the last executed twist's image velocity held over
    /// the whole interval (0.1's behaviour, the default in 0.2). Only for a predictor with an
    /// ego-motion input.
    bool integrate_ego_motion = false;
    /// The fewest points (stereo: seen by both cameras) the servo goes on with: the rows of
    /// lost points are left out of e and L̂ (the thesis keeps "at least 3 feature points in
    /// view", §4.2.2). In [min(3, N), N]; the default N stops as soon as any point is lost.
    int min_points = Features::kGroups;
    /// true: while at least `min_points` points were measured in the last frame, a point
    /// the predictor is only predicting (missing, not yet lost) is left out of e and L̂ too;
    /// predictions stand in only to keep `min_points` points. A hidden point's prediction
    /// drifts when the target changes its motion, and the servo would follow the drift.
    /// false: every point not lost is used, predicted or measured.
    bool prefer_measured_points = false;
    /// The largest |normalized coordinate| of a measured image point the servo acts on (100:
    /// 89.4° off the optical axis, beyond any lens). A larger one — e.g. x = 1e100, finite,
    /// whose L̂ spans 200 decades — gives outside_image and a zero twist instead of a
    /// meaningless one.
    double max_feature = 100.0;
  };

  /// Validates the configuration (throws `std::invalid_argument`) and precomputes L* when the
  /// choice needs it.
  explicit Servo(const Config& config) : config_(config), predictor_(config.predictor) {
    config_.law.validate();
    config_.depth.validate();
    config_.features.validate();  // e.g. a stored rig, checked once
    if (!all_finite(config_.desired))
      throw std::invalid_argument("parallax::Servo: desired features must be finite");
    if (!(std::isfinite(config_.stale_timeout) && config_.stale_timeout > 0))
      throw std::invalid_argument("parallax::Servo: stale_timeout must be finite and > 0 [s]");
    if (config_.min_points < std::min(3, kPoints) || config_.min_points > kPoints)
      throw std::invalid_argument("parallax::Servo: min_points must be in [min(3, N), N]");
    if (!(std::isfinite(config_.max_feature) && config_.max_feature > 0))
      throw std::invalid_argument("parallax::Servo: max_feature must be finite and > 0");
    if (config_.features.measurement(config_.desired, desired_m_) != Status::ok)
      throw std::invalid_argument(
          "parallax::Servo: the desired features have no view (a point behind a camera)");
    if (!(desired_m_.cwiseAbs().maxCoeff() <= S(config_.max_feature)))
      throw std::invalid_argument("parallax::Servo: desired features must be within max_feature");
    if constexpr (Choice::kNeedsDesired) {
      if (config_.features.interaction(config_.depth, config_.desired, all_groups(), desired_l_) !=
              Status::ok ||
          !all_finite(desired_l_))
        throw std::invalid_argument(
            "parallax::Servo: no valid interaction matrix at the desired features (a point "
            "behind a camera, zero disparity, or no depth)");
    }
  }

  /// Feeds the image points measured in the frame captured at `t_capture` [s], normalized and
  /// stacked as the feature type measures them, at the camera rate; `valid` flags each image
  /// point (for stereo: 2i left, 2i+1 right of point i).
  Status observe(S t_capture, const Measurement& m, const Mask& valid) noexcept {
    ImagePoints z;
    for (int i = 0; i < kImagePoints; ++i) z.col(i) = m.template segment<2>(2 * i);
    const Status st = predictor_.observe(t_capture, z, valid, ego_over(t_capture));
    if (st == Status::ok) {
      observed_ = true;
      last_capture_ = t_capture;
    }
    return st;
  }

  /// Convenience: all points valid.
  Status observe(S t_capture, const Measurement& m) noexcept {
    Mask all;
    all.fill(true);
    return observe(t_capture, m, all);
  }

  /// Computes the command at time `t_now` [s] into `twist`. Never non-finite: on anything but
  /// ok the twist is zero and the status says why (stale_input: no features, or older than
  /// `stale_timeout`; degenerate: fewer than `min_points` points tracked, or a rank-deficient
  /// undamped L̂; invalid_argument: `t_now` before the last update's — time went back;
  /// outside_image: a measured point beyond `max_feature`; outlier: a stereo pair whose rays
  /// miss by more than the depth policy's `max_residual`;
  /// invalid_depth / behind_camera / non_finite_input from the geometry).
  Status update(S t_now, Twist<S>& twist) noexcept {
    twist.setZero();
    ServoState<S, kDim, kMeasurementDim>& st = state_;
    if (have_last_ && is_finite(t_now) && t_now < last_update_)
      return fail(Status::invalid_argument, twist);
    if constexpr (PredictorRuntime::kUsesEgoMotion) {
      // The executed ego motion since the last update, before anything can return.
      if (config_.integrate_ego_motion) ego_history_.advance(t_now, ego_);
    }
    if (!observed_ || !is_finite(t_now) || t_now - last_capture_ > S(config_.stale_timeout) ||
        t_now < last_capture_ - S(config_.stale_timeout)) {
      return fail(Status::stale_input, twist);
    }
    int n_used = 0, n_measured = 0;
    GroupMask measured{};
    for (int i = 0; i < kPoints; ++i) {
      used_[i] = true;
      measured[i] = true;
      for (int j = 0; j < kCameras; ++j) {
        used_[i] = used_[i] && !predictor_.lost(kCameras * i + j);
        if constexpr (detail::HasMissing<PredictorRuntime>::value)
          measured[i] = measured[i] && !predictor_.missing(kCameras * i + j);
      }
      measured[i] = measured[i] && used_[i];
      n_used += used_[i] ? 1 : 0;
      n_measured += measured[i] ? 1 : 0;
    }
    if (config_.prefer_measured_points && n_measured < n_used && n_measured >= config_.min_points) {
      used_ = measured;
      n_used = n_measured;
    }
    if (n_used < config_.min_points) return fail(Status::degenerate, twist);
    const ImagePoints p = predictor_.positions_at(t_now, ego_over(t_now));
    const ImagePoints v = predictor_.velocities();
    for (int i = 0; i < kImagePoints; ++i) {
      st.measurement.template segment<2>(2 * i) = p.col(i);
      m_rate_.template segment<2>(2 * i) = v.col(i);
    }
    constexpr int kMRows = 2 * kCameras;  // measurement rows per point
    for (int i = 0; i < kPoints; ++i) {
      if (used_[i]) continue;  // a lost point: no error, no velocity, no rows
      st.measurement.template segment<kMRows>(kMRows * i) =
          desired_m_.template segment<kMRows>(kMRows * i);
      m_rate_.template segment<kMRows>(kMRows * i).setZero();
    }
    if (!all_finite(st.measurement)) return fail(Status::non_finite_input, twist);
    if (!(st.measurement.cwiseAbs().maxCoeff() <= S(config_.max_feature)))
      return fail(Status::outside_image, twist);
    const Status fs = config_.features.features(config_.depth, st.measurement, used_, st.features);
    if (fs != Status::ok) return fail(fs, twist);
    config_.features.feature_rate(config_.depth, st.features, used_, m_rate_, st.target_velocity);
    for (int i = 0; i < kPoints; ++i) {
      if (used_[i]) continue;
      group_rows(st.features, i) = group_rows(config_.desired, i);
      group_rows(st.target_velocity, i).setZero();
    }
    if (!all_finite(st.features) || !all_finite(st.target_velocity))
      return fail(Status::non_finite_input, twist);
    st.error = st.features - config_.desired;
    if constexpr (Choice::kNeedsCurrent) {
      const Status geo =
          config_.features.interaction(config_.depth, st.features, used_, current_l_);
      if (geo != Status::ok) return fail(geo, twist);
    }
    Choice::select(current_l_, desired_l_, st.interaction);
    if (n_used < kPoints)
      for (int i = 0; i < kPoints; ++i)
        if (!used_[i]) group_rows(st.interaction, i).setZero();
    const S dt = have_last_ ? t_now - last_update_ : S(0);
    const control::LawInput<S, kDim> in{st.error, st.interaction, st.pseudo_inverse,
                                        dt,       st.twist,       st.target_velocity};
    Twist<S> cmd;
    if constexpr (kLawSolves) {
      // v = L̂⁺ r without forming L̂⁺; state() forms it when asked. A failure below resets
      // the law's memory, so advancing it first changes nothing.
      const Eigen::Matrix<S, kDim, 1> r = config_.law.feature_velocity(in, memory_);
      st.pinv = pinv::solve(config_.pinv, st.interaction, r, cmd);
      pinv_pending_ = true;
    } else {
      st.pinv = config_.pinv.compute(st.interaction, st.pseudo_inverse);
      pinv_pending_ = false;
    }
    if (st.pinv.status == Status::non_finite_input ||
        (st.pinv.status == Status::degenerate && !(st.pinv.damping > S(0)))) {
      return fail(st.pinv.status, twist);
    }
    if constexpr (!kLawSolves) cmd = config_.law.compute(in, memory_);
    if (!all_finite(cmd)) return fail(Status::non_finite_input, twist);
    twist = cmd;
    st.twist = cmd;
    st.status = Status::ok;
    last_update_ = t_now;
    have_last_ = true;
    set_ego(st.twist);
    return Status::ok;
  }

  /// The twist the sensor actually executed since the last `update` (after twist and joint
  /// limits, e.g. `V(sensor ← flange) · J_flange(q) · q̇` measured on the arm) [m/s, rad/s],
  /// in the frame of `update`'s output. The predictors' ego-motion input is then the image
  /// motion of this twist instead of the command's, so a saturated command does not bias the
  /// predictions (design.md §4). Non-finite input is refused (non_finite_input) and leaves
  /// the ego input as it was.
  Status set_executed_twist(const Twist<S>& executed) noexcept {
    if (!all_finite(executed)) return Status::non_finite_input;
    if (!have_last_) return Status::stale_input;  // no L̂ yet: nothing to map the twist with
    set_ego(executed);
    return Status::ok;
  }

  /// Everything the last `update` computed. L̂⁺ (`pseudo_inverse`) is formed here, on the
  /// first call after an `update` whose law applies L̂⁺ by a solve (control::LawInput): a
  /// servo that never asks for it never pays for it. Not safe to call from two threads at once.
  const ServoState<S, kDim, kMeasurementDim>& state() const noexcept {
    if (pinv_pending_) {
      (void)config_.pinv.compute(state_.interaction, state_.pseudo_inverse);
      pinv_pending_ = false;
    }
    return state_;
  }
  const Config& config() const noexcept { return config_; }
  const PredictorRuntime& predictor() const noexcept { return predictor_; }
  /// L* at the desired features (zero unless the choice needs it).
  const Eigen::Matrix<S, kDim, 6>& desired_interaction() const noexcept { return desired_l_; }
  /// The ideal measurement of s* (normalized image points; s* itself for image points).
  const Measurement& desired_measurement() const noexcept { return desired_m_; }
  /// Replaces s* (e.g. a new grasp pose); returns non_finite_input if non-finite,
  /// outside_image if beyond `max_feature`, or the geometry status if s* has no view or L*
  /// cannot be computed there (s* then unchanged).
  Status set_desired(const FeatureVector& desired) noexcept {
    if (!all_finite(desired)) return Status::non_finite_input;
    Measurement m;
    const Status ms = config_.features.measurement(desired, m);
    if (ms != Status::ok) return ms;
    if (!(m.cwiseAbs().maxCoeff() <= S(config_.max_feature))) return Status::outside_image;
    if constexpr (Choice::kNeedsDesired) {
      Eigen::Matrix<S, kDim, 6> l;
      const Status st = config_.features.interaction(config_.depth, desired, all_groups(), l);
      if (st != Status::ok) return st;
      if (!all_finite(l)) return Status::non_finite_input;
      desired_l_ = l;
    }
    desired_m_ = m;
    config_.desired = desired;
    return Status::ok;
  }

 private:
  /// The rows of s (or of L) that group `i` fills: a fixed-size block when every group has the
  /// same rows, a sized one otherwise (a stack of feature types). `M` may be const.
  template <class M>
  static auto group_rows(M& m, int i) noexcept {
    if constexpr (Types::kUniformRows) {
      constexpr int kRows = Features::kRowsPerGroup;
      return m.template middleRows<kRows>(kRows * i);
    } else {
      return m.middleRows(Types::row_offset(i), Types::rows_of(i));
    }
  }

  static GroupMask all_groups() noexcept {
    GroupMask a;
    a.fill(true);
    return a;
  }

  /// The ego-motion velocity to predict the predictor from its last frame to `t` with: the
  /// mean over that interval of the executed motion (`integrate_ego_motion`), or the last one.
  ImagePoints ego_over(S t) const noexcept {
    if constexpr (PredictorRuntime::kUsesEgoMotion) {
      if (config_.integrate_ego_motion)
        return ego_history_.mean_velocity(predictor_.time(), t, ego_);
    }
    (void)t;
    return ego_;
  }

  Status fail(Status why, Twist<S>& twist) noexcept {
    twist.setZero();
    state_.twist.setZero();
    state_.status = why;
    memory_.reset();  // no integral or feed-forward carried across a stop
    have_last_ = false;
    ego_.setZero();
    return why;
  }

  /// The image velocity the camera's twist `v` causes, per image point (the feature type's
  /// `measurement_rate`; L̂·v for image points): the known input of the predictors
  /// (design.md §4); skipped for a predictor that has no use for it.
  void set_ego(const Twist<S>& v) noexcept {
    if constexpr (!PredictorRuntime::kUsesEgoMotion) return;
    Measurement m_dot;
    config_.features.measurement_rate(config_.depth, state_.features, used_,
                                      Choice::kNeedsCurrent ? current_l_ : state_.interaction, v,
                                      m_dot);
    for (int i = 0; i < kImagePoints; ++i) ego_.col(i) = m_dot.template segment<2>(2 * i);
  }

  Config config_;
  PredictorRuntime predictor_;
  typename Law::template Memory<S, kDim> memory_;
  /// The law gives a feature velocity, which the host applies L̂⁺ to by a solve (LawInput).
  static constexpr bool kLawSolves = control::has_feature_velocity<Law, S, kDim>::value;
  mutable ServoState<S, kDim, kMeasurementDim> state_;
  /// state_.pseudo_inverse is not yet formed for state_.interaction (state() forms it).
  mutable bool pinv_pending_ = false;
  Eigen::Matrix<S, kDim, 6> current_l_ = Eigen::Matrix<S, kDim, 6>::Zero();
  Eigen::Matrix<S, kDim, 6> desired_l_ = Eigen::Matrix<S, kDim, 6>::Zero();
  Measurement desired_m_ = Measurement::Zero();
  Measurement m_rate_ = Measurement::Zero();
  ImagePoints ego_ = ImagePoints::Zero();
  EgoHistory<S, kImagePoints, PredictorRuntime::kUsesEgoMotion ? 512 : 2> ego_history_;
  GroupMask used_{};
  S last_capture_ = S(0);
  S last_update_ = S(0);
  bool observed_ = false;
  bool have_last_ = false;
};

}  // namespace parallax::servo

namespace parallax {

// 0.1 spellings, kept for this minor version (CHANGELOG.md): the host and its feature types
// live in parallax::servo, as the folder says.
template <class Features, class Depth, class Choice = interaction::Current,
          class Predictor = predict::None, class Law = control::Proportional,
          class Pinv = pinv::Guarded>
using Servo [[deprecated("parallax::Servo is now parallax::servo::Servo")]] =
    servo::Servo<Features, Depth, Choice, Predictor, Law, Pinv>;
template <class S, int N>
using MonoPoints [[deprecated("parallax::MonoPoints is now parallax::servo::MonoPoints")]] =
    servo::MonoPoints<S, N>;
template <class S, int N>
using StereoPoints [[deprecated("parallax::StereoPoints is now parallax::servo::StereoPoints")]] =
    servo::StereoPoints<S, N>;
template <class S, int M>
using ServoState [[deprecated("parallax::ServoState is now parallax::servo::ServoState")]] =
    servo::ServoState<S, M>;

}  // namespace parallax
