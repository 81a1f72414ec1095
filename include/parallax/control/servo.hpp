/// @file
/// The servo host (design.md §4): composes a feature/rig policy, a depth policy, the choice
/// of interaction matrix, a predictor, a control law and a pseudo-inverse into one
/// `noexcept`, allocation-free `update`. Mono and stereo are the same host with different
/// feature and depth policies. The output is the twist of the camera (mono) or of the sensor
/// frame {S} (stereo), expressed in that frame [m/s, rad/s].
#pragma once

#include <algorithm>
#include <array>
#include <type_traits>

#include "parallax/camera/stereo_rig.hpp"
#include "parallax/control/law.hpp"
#include "parallax/core/pinv.hpp"
#include "parallax/depth/fixed.hpp"
#include "parallax/depth/triangulation.hpp"
#include "parallax/interaction/choice.hpp"
#include "parallax/interaction/point.hpp"
#include "parallax/interaction/stereo.hpp"
#include "parallax/predict/feature_bank.hpp"

namespace parallax {

/// N points seen by one camera: features `[x_1, y_1, …]`, normalized.
template <class S, int N>
struct MonoPoints {
  using Scalar = S;
  static constexpr int kPoints = N;
  static constexpr int kDim = 2 * N;
  static constexpr int kImagePoints = N;
  static_assert(N >= 1, "parallax::MonoPoints: need at least one point");
};

/// N points seen by a calibrated stereo rig: features `[x_l, y_l, x_r, y_r]` per point.
template <class S, int N>
struct StereoPoints {
  using Scalar = S;
  static constexpr int kPoints = N;
  static constexpr int kDim = 4 * N;
  static constexpr int kImagePoints = 2 * N;
  static_assert(N >= 1, "parallax::StereoPoints: need at least one point");
  StereoRig<S> rig = StereoRig<S>::parallel(S(0.1));
};

namespace detail {

template <class T>
struct is_stereo : std::false_type {};
template <class S, int N>
struct is_stereo<StereoPoints<S, N>> : std::true_type {};

/// L of mono points at a fixed depth (eq 2.21 stacked, eq 2.22).
/// `used[i]` false leaves the rows of point i zero (a lost point; design.md §4).
template <class S, int N>
Status interaction_of(const MonoPoints<S, N>&, const depth::Fixed& d,
                      const Eigen::Matrix<S, 2 * N, 1>& s, const std::array<bool, static_cast<std::size_t>(N)>& used,
                      Eigen::Matrix<S, 2 * N, 6>& l) noexcept {
  // Eq 2.21 row by row, 1/Z once. The servo has checked s finite; a huge (finite) s that
  // overflows here is caught by the pseudo-inverse as non-finite input.
  const S iz = S(1) / static_cast<S>(d.z);
  if (!(is_finite(iz) && iz > S(0))) {
    l.setZero();
    return Status::invalid_depth;
  }
  for (int i = 0; i < N; ++i) {
    if (!used[i]) {
      l.template middleRows<2>(2 * i).setZero();
      continue;
    }
    point_rows(s(2 * i), s(2 * i + 1), iz, l.template middleRows<2>(2 * i));
  }
  return Status::ok;
}

/// L of stereo points with triangulated depth (eqs 2.47–2.50, 2.78–2.82).
template <class S, int N>
Status interaction_of(const StereoPoints<S, N>& f, const depth::Triangulated& d,
                      const Eigen::Matrix<S, 4 * N, 1>& s, const std::array<bool, static_cast<std::size_t>(N)>& used,
                      Eigen::Matrix<S, 4 * N, 6>& l) noexcept {
  Points<S, N> p;
  for (int i = 0; i < N; ++i) {
    if (!used[i]) {
      p.col(i) = Vec3<S>(S(0), S(0), S(1));  // any valid point: its rows are zeroed below
      continue;
    }
    const Triangulation<S> t =
        triangulate(f.rig, Vec2<S>(s.template segment<2>(4 * i)),
                    Vec2<S>(s.template segment<2>(4 * i + 2)), static_cast<S>(d.min_depth),
                    static_cast<S>(d.max_residual));
    if (!t.valid) {
      l.setZero();
      return t.status == Status::non_finite_input || t.status == Status::outlier
                 ? t.status
                 : Status::invalid_depth;
    }
    p.col(i) = t.point;
  }
  const Status st = stereo_point_interaction<S, N>(f.rig, p, l);
  for (int i = 0; i < N; ++i)
    if (!used[i]) l.template middleRows<4>(4 * i).setZero();
  return st;
}

template <class Features>
std::array<bool, Features::kPoints> all_points() noexcept {
  std::array<bool, Features::kPoints> a;
  a.fill(true);
  return a;
}

}  // namespace detail

/// What the host computed in its last `update`, for callers that log, plot or add terms.
template <class S, int M>
struct ServoState {
  Eigen::Matrix<S, M, 1> features = Eigen::Matrix<S, M, 1>::Zero();  ///< s used (predicted)
  Eigen::Matrix<S, M, 1> error = Eigen::Matrix<S, M, 1>::Zero();     ///< e = s − s*
  Eigen::Matrix<S, M, 6> interaction = Eigen::Matrix<S, M, 6>::Zero();  ///< L̂
  Eigen::Matrix<S, 6, M> pseudo_inverse = Eigen::Matrix<S, 6, M>::Zero();  ///< L̂⁺
  Eigen::Matrix<S, M, 1> target_velocity = Eigen::Matrix<S, M, 1>::Zero();  ///< predictors' ṡ
  pinv::Info<S> pinv;  ///< rank, condition number, damping of L̂⁺
  Twist<S> twist = Twist<S>::Zero();  ///< the command
  Status status = Status::stale_input;
};

/// The servo host. Policies:
/// - `Features`: `MonoPoints<S, N>` or `StereoPoints<S, N>` (with its rig);
/// - `Depth`: `depth::Fixed` (mono) or `depth::Triangulated` (stereo);
/// - `Choice`: `interaction::Current`, `Desired` or `Mean`;
/// - `Predictor`: `predict::None` or `predict::Bank<Filter>`;
/// - `Law`: `control::Proportional`, `ProportionalIntegral`, `FeedForward`,
///   `PredictorFeedForward`;
/// - `Pinv`: `pinv::Guarded` (default), `Svd`, `DampedLeastSquares`, `NormalEquations`.
template <class Features, class Depth, class Choice = interaction::Current,
          class Predictor = predict::None, class Law = control::Proportional,
          class Pinv = pinv::Guarded>
class Servo {
 public:
  using Scalar = typename Features::Scalar;
  using S = Scalar;
  using FeaturePolicy = Features;
  static constexpr bool kStereo = detail::is_stereo<Features>::value;
  static constexpr int kDim = Features::kDim;
  static constexpr int kImagePoints = Features::kImagePoints;
  static constexpr int kPoints = Features::kPoints;
  using FeatureVector = Eigen::Matrix<S, kDim, 1>;
  using ImagePoints = Eigen::Matrix<S, 2, kImagePoints>;
  using Mask = std::array<bool, kImagePoints>;
  using PredictorRuntime = typename Predictor::template Runtime<S, kImagePoints>;

  static_assert(std::is_floating_point_v<S>, "parallax::Servo: Scalar must be float or double");
  static_assert(kDim >= 6, "parallax::Servo: need at least 6 feature rows for a 6-DOF twist");
  static_assert(detail::is_stereo<Features>::value == std::is_same_v<Depth, depth::Triangulated>,
                "parallax::Servo: stereo features need depth::Triangulated, mono features a "
                "mono depth policy such as depth::Fixed");

  struct Config {
    Features features{};
    Depth depth{};
    Predictor predictor{};
    Law law{};
    Pinv pinv{};
    FeatureVector desired = FeatureVector::Zero();  ///< s* (normalized)
    double stale_timeout = 0.25;  ///< features older than this [s] give a zero twist
    /// The fewest points (stereo: seen by both cameras) the servo goes on with: the rows of
    /// lost points are left out of e and L̂ (the thesis keeps "at least 3 feature points in
    /// view", §4.2.2). In [min(3, N), N]; the default N stops as soon as any point is lost.
    int min_points = Features::kPoints;
    /// The largest |normalized coordinate| of a feature the servo acts on (100: 89.4° off the
    /// optical axis, beyond any lens). A larger one — e.g. x = 1e100, finite, whose L̂ spans
    /// 200 decades — gives outside_image and a zero twist instead of a meaningless one.
    double max_feature = 100.0;
  };

  /// Validates the configuration (throws `std::invalid_argument`) and precomputes L* when the
  /// choice needs it.
  explicit Servo(const Config& config) : config_(config), predictor_(config.predictor) {
    config_.law.validate();
    config_.depth.validate();
    if constexpr (kStereo) config_.features.rig.validate();  // a stored rig is checked once
    if (!all_finite(config_.desired))
      throw std::invalid_argument("parallax::Servo: desired features must be finite");
    if (!(std::isfinite(config_.stale_timeout) && config_.stale_timeout > 0))
      throw std::invalid_argument("parallax::Servo: stale_timeout must be finite and > 0 [s]");
    if (config_.min_points < std::min(3, kPoints) || config_.min_points > kPoints)
      throw std::invalid_argument("parallax::Servo: min_points must be in [min(3, N), N]");
    if (!(std::isfinite(config_.max_feature) && config_.max_feature > 0))
      throw std::invalid_argument("parallax::Servo: max_feature must be finite and > 0");
    if (!(config_.desired.cwiseAbs().maxCoeff() <= config_.max_feature))
      throw std::invalid_argument("parallax::Servo: desired features must be within max_feature");
    if constexpr (Choice::kNeedsDesired) {
      if (detail::interaction_of(config_.features, config_.depth, config_.desired,
                                 detail::all_points<Features>(), desired_l_) != Status::ok ||
          !all_finite(desired_l_))
        throw std::invalid_argument(
            "parallax::Servo: no valid interaction matrix at the desired features (a point "
            "behind a camera, zero disparity, or no depth)");
    }
  }

  /// Feeds the features measured in the frame captured at `t_capture` [s], at the camera rate;
  /// `valid` flags each image point (for stereo: pair 2i left, 2i+1 right of point i).
  Status observe(S t_capture, const FeatureVector& s, const Mask& valid) noexcept {
    ImagePoints z;
    for (int i = 0; i < kImagePoints; ++i) z.col(i) = s.template segment<2>(2 * i);
    const Status st = predictor_.observe(t_capture, z, valid, ego_);
    if (st == Status::ok) {
      observed_ = true;
      last_capture_ = t_capture;
    }
    return st;
  }

  /// Convenience: all points valid.
  Status observe(S t_capture, const FeatureVector& s) noexcept {
    Mask all;
    all.fill(true);
    return observe(t_capture, s, all);
  }

  /// Computes the command at time `t_now` [s] into `twist`. Never non-finite: on anything but
  /// ok the twist is zero and the status says why (stale_input: no features, or older than
  /// `stale_timeout`; degenerate: fewer than `min_points` points tracked, or a rank-deficient
  /// undamped L̂; invalid_argument: `t_now` before the last update's — time went back;
  /// outside_image: a feature beyond `max_feature`; outlier: a stereo pair whose rays miss
  /// by more than the depth policy's `max_residual`;
  /// invalid_depth / behind_camera / non_finite_input from the geometry).
  Status update(S t_now, Twist<S>& twist) noexcept {
    twist.setZero();
    ServoState<S, kDim>& st = state_;
    if (have_last_ && is_finite(t_now) && t_now < last_update_)
      return fail(Status::invalid_argument, twist);
    if (!observed_ || !is_finite(t_now) || t_now - last_capture_ > S(config_.stale_timeout) ||
        t_now < last_capture_ - S(config_.stale_timeout)) {
      return fail(Status::stale_input, twist);
    }
    constexpr int kPer = kImagePoints / kPoints;  // image points per point: 1 mono, 2 stereo
    int n_used = 0;
    for (int i = 0; i < kPoints; ++i) {
      used_[i] = true;
      for (int j = 0; j < kPer; ++j) used_[i] = used_[i] && !predictor_.lost(kPer * i + j);
      n_used += used_[i] ? 1 : 0;
    }
    if (n_used < config_.min_points) return fail(Status::degenerate, twist);
    const ImagePoints p = predictor_.positions_at(t_now, ego_);
    const ImagePoints v = predictor_.velocities();
    for (int i = 0; i < kImagePoints; ++i) {
      st.features.template segment<2>(2 * i) = p.col(i);
      st.target_velocity.template segment<2>(2 * i) = v.col(i);
    }
    for (int i = 0; i < kPoints; ++i) {
      if (used_[i]) continue;  // a lost point: no error, no velocity, no rows
      st.features.template segment<2 * kPer>(2 * kPer * i) =
          config_.desired.template segment<2 * kPer>(2 * kPer * i);
      st.target_velocity.template segment<2 * kPer>(2 * kPer * i).setZero();
    }
    if (!all_finite(st.features)) return fail(Status::non_finite_input, twist);
    if (!(st.features.cwiseAbs().maxCoeff() <= S(config_.max_feature)))
      return fail(Status::outside_image, twist);
    st.error = st.features - config_.desired;
    Status geo = Status::ok;
    if constexpr (Choice::kNeedsCurrent) {
      geo = detail::interaction_of(config_.features, config_.depth, st.features, used_, current_l_);
      if (geo != Status::ok) return fail(geo, twist);
    }
    Choice::select(current_l_, desired_l_, st.interaction);
    if (n_used < kPoints)
      for (int i = 0; i < kPoints; ++i)
        if (!used_[i]) st.interaction.template middleRows<2 * kPer>(2 * kPer * i).setZero();
    st.pinv = config_.pinv.compute(st.interaction, st.pseudo_inverse);
    if (st.pinv.status == Status::non_finite_input ||
        (st.pinv.status == Status::degenerate && !(st.pinv.damping > S(0)))) {
      return fail(st.pinv.status, twist);
    }
    const S dt = have_last_ ? t_now - last_update_ : S(0);
    const control::LawInput<S, kDim> in{st.error, st.interaction, st.pseudo_inverse, dt,
                                        st.twist, st.target_velocity};
    const Twist<S> cmd = config_.law.compute(in, memory_);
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
  /// in the frame of `update`'s output. The predictors' ego-motion input is then `L̂ · v` of
  /// this twist instead of the command's, so a saturated command does not bias the
  /// predictions (design.md §4). Non-finite input is refused (non_finite_input) and leaves
  /// the ego input as it was.
  Status set_executed_twist(const Twist<S>& executed) noexcept {
    if (!all_finite(executed)) return Status::non_finite_input;
    if (!have_last_) return Status::stale_input;  // no L̂ yet: nothing to map the twist with
    set_ego(executed);
    return Status::ok;
  }

  /// Everything the last `update` computed.
  const ServoState<S, kDim>& state() const noexcept { return state_; }
  const Config& config() const noexcept { return config_; }
  const PredictorRuntime& predictor() const noexcept { return predictor_; }
  /// L* at the desired features (zero unless the choice needs it).
  const Eigen::Matrix<S, kDim, 6>& desired_interaction() const noexcept { return desired_l_; }
  /// Replaces s* (e.g. a new grasp pose); returns invalid_argument if non-finite, or the
  /// geometry status if L* cannot be computed there (s* then unchanged).
  Status set_desired(const FeatureVector& desired) noexcept {
    if (!all_finite(desired)) return Status::non_finite_input;
    if constexpr (Choice::kNeedsDesired) {
      Eigen::Matrix<S, kDim, 6> l;
      const Status st =
          detail::interaction_of(config_.features, config_.depth, desired, detail::all_points<Features>(), l);
      if (st != Status::ok) return st;
      if (!all_finite(l)) return Status::non_finite_input;
      desired_l_ = l;
    }
    config_.desired = desired;
    return Status::ok;
  }

 private:
  Status fail(Status why, Twist<S>& twist) noexcept {
    twist.setZero();
    state_.twist.setZero();
    state_.status = why;
    memory_.reset();  // no integral or feed-forward carried across a stop
    have_last_ = false;
    ego_.setZero();
    return why;
  }

  /// The image velocity the camera's twist `v` causes, L̂·v, per image point: the known input
  /// of the predictors (design.md §4); skipped for a predictor that has no use for it.
  void set_ego(const Twist<S>& v) noexcept {
    if constexpr (!PredictorRuntime::kUsesEgoMotion) return;
    const FeatureVector sdot = (Choice::kNeedsCurrent ? current_l_ : state_.interaction) * v;
    for (int i = 0; i < kImagePoints; ++i) ego_.col(i) = sdot.template segment<2>(2 * i);
  }

  Config config_;
  PredictorRuntime predictor_;
  typename Law::template Memory<S, kDim> memory_;
  ServoState<S, kDim> state_;
  Eigen::Matrix<S, kDim, 6> current_l_ = Eigen::Matrix<S, kDim, 6>::Zero();
  Eigen::Matrix<S, kDim, 6> desired_l_ = Eigen::Matrix<S, kDim, 6>::Zero();
  ImagePoints ego_ = ImagePoints::Zero();
  std::array<bool, Features::kPoints> used_{};
  S last_capture_ = S(0);
  S last_update_ = S(0);
  bool observed_ = false;
  bool have_last_ = false;
};

}  // namespace parallax
