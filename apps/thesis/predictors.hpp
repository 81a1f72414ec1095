/// @file
/// Part of the thesis application (apps/thesis/, not installed): its predictors as types.
///
/// A predictor here is a policy type: an `id` (its name in the command lines, CSVs and
/// tables) and two static functions, each defined in the predictor's own unit
/// (experiments_<name>.cpp) so that no other unit instantiates its servo:
/// - `moving(args)`: the thesis §4.2.2 moving-target run with this predictor's bank;
/// - `forecasts(input, setup)`: its forecasts of the prediction experiment.
/// The runs, the demo and the experiments take predictors as a `PredictorList`; the list a
/// program runs is the only place that names them. To add a predictor: write its policy and
/// its two functions in a new unit, and name the type in the lists that should run it.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "parallax/core/types.hpp"

namespace parallax::thesis {

/// A predictor's identity at run time: its name ("kf", "ekf", …), from its type's `id`.
/// Default-constructed: "raw", no predictor.
class Predictor {
 public:
  constexpr Predictor() noexcept = default;
  constexpr explicit Predictor(const char* name) noexcept : name_(name) {}
  constexpr const char* name() const noexcept { return name_; }
  friend constexpr bool operator==(Predictor a, Predictor b) noexcept {
    return std::string_view(a.name_) == std::string_view(b.name_);
  }
  friend constexpr bool operator!=(Predictor a, Predictor b) noexcept { return !(a == b); }
  friend constexpr bool operator<(Predictor a, Predictor b) noexcept {
    return std::string_view(a.name_) < std::string_view(b.name_);
  }

 private:
  const char* name_ = "raw";
};

inline const char* to_string(Predictor p) noexcept { return p.name(); }

struct ThesisRun;
struct PredictionSetup;
namespace detail {
struct MovingArgs;
}  // namespace detail

/// The measurements of the prediction experiment, one per frame [px], and how far ahead of
/// each frame's capture its forecast is wanted [s].
struct ForecastInput {
  std::vector<Vec2<double>> measurements;
  double frame_period = 1.0 / 30;  ///< [s]
  double lookahead = 2.0 / 30;     ///< latency + horizon [s]
};

/// No predictor: the servo uses each measurement as it arrives; the forecast is the latest
/// measurement.
struct Raw {
  static constexpr Predictor id{"raw"};
  static ThesisRun moving(const detail::MovingArgs& a);
  static std::vector<Vec2<double>> forecasts(const ForecastInput& in, const PredictionSetup& s);
};

/// Constant-velocity Kalman filter (thesis eqs 3.10–3.15, 4.6–4.8).
struct Kf {
  static constexpr Predictor id{"kf"};
  static ThesisRun moving(const detail::MovingArgs& a);
  static std::vector<Vec2<double>> forecasts(const ForecastInput& in, const PredictionSetup& s);
};

/// Constant-velocity recursive least squares with forgetting (thesis eqs 3.16–3.20).
struct Rls {
  static constexpr Predictor id{"rls"};
  static ThesisRun moving(const detail::MovingArgs& a);
  static std::vector<Vec2<double>> forecasts(const ForecastInput& in, const PredictionSetup& s);
};

/// Coordinated-turn extended Kalman filter (thesis eqs 3.21–3.29).
struct Ekf {
  static constexpr Predictor id{"ekf"};
  static ThesisRun moving(const detail::MovingArgs& a);
  static std::vector<Vec2<double>> forecasts(const ForecastInput& in, const PredictionSetup& s);
};

/// Coordinated-turn unscented Kalman filter (beyond the thesis).
struct Ukf {
  static constexpr Predictor id{"ukf"};
  static ThesisRun moving(const detail::MovingArgs& a);
  static std::vector<Vec2<double>> forecasts(const ForecastInput& in, const PredictionSetup& s);
};

/// A compile-time list of predictor types.
template <class... P>
struct PredictorList {
  static constexpr std::size_t size = sizeof...(P);
  /// The listed predictors' ids, in order.
  static std::vector<Predictor> ids() { return {P::id...}; }
  /// The listed predictor called `name`, if any.
  static std::optional<Predictor> find(std::string_view name) {
    std::optional<Predictor> found;
    ((std::string_view(P::id.name()) == name ? (found = P::id, true) : false) || ...);
    return found;
  }
  /// Calls `f(P{})` for every listed type, in order.
  template <class F>
  static void for_each(F&& f) {
    (f(P{}), ...);
  }
  /// `f(P{})` for the listed type whose id is `p`; std::invalid_argument naming the listed
  /// ids if none is.
  template <class F>
  static auto visit(Predictor p, F&& f) {
    using R = decltype(f(std::declval<first_t>()));
    std::optional<R> r;
    ((P::id == p ? (r.emplace(f(P{})), true) : false) || ...);
    if (!r) throw std::invalid_argument(unknown(p));
    return std::move(*r);
  }
  /// "unknown predictor 'x' (one of: raw, kf, …)"
  static std::string unknown(Predictor p) {
    std::string names;
    ((names += (names.empty() ? "" : ", ") + std::string(P::id.name())), ...);
    return std::string("unknown predictor '") + p.name() + "' (one of: " + names + ")";
  }

 private:
  template <class First, class...>
  struct First_ {
    using type = First;
  };
  using first_t = typename First_<P...>::type;
};

/// Every predictor of the thesis application, in the order of its tables.
using ThesisPredictors = PredictorList<Raw, Kf, Rls, Ekf, Ukf>;

}  // namespace parallax::thesis
