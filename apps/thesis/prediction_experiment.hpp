/// @file
/// Part of the thesis application (apps/thesis/, not installed): the thesis's own scene,
/// 4 points, `double`, the DENSO arm and closed lists of its predictors and laws live here,
/// beside the programs that use them, not in the library.
/// The image-plane prediction experiment of `parallax_predictors` (and its tests): a point on
/// the thesis's sinusoidal path, on a circle, or on a random smooth manoeuvre, seen at a frame
/// rate with pixel noise and latency; each predictor forecasts where it will be a horizon
/// after the measurement arrives. Not on the control path: it allocates freely.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallax/predict/ekf.hpp"
#include "parallax/predict/kalman.hpp"
#include "parallax/predict/rls.hpp"
#include "parallax/predict/ukf.hpp"
#include "thesis/predictors.hpp"

namespace parallax::thesis {

/// A true image trajectory [px] as a function of time [s].
struct ImagePath {
  std::string name;
  std::vector<double> t;        ///< sample times, a fine grid [s]
  std::vector<Vec2<double>> p;  ///< true positions at those times [px]
  double dt = 1e-3;             ///< grid step [s]
  Vec2<double> at(double time) const {
    const double k = time / dt;
    const std::size_t i = static_cast<std::size_t>(std::floor(k));
    if (i + 1 >= p.size()) return p.back();
    const double w = k - static_cast<double>(i);
    return (1 - w) * p[i] + w * p[i + 1];
  }
  double duration() const { return t.back(); }
};

/// The thesis's sinusoidal path (§4.2.2) at constant linear speed, seen by the simulation
/// camera (f = 800 px) at depth `depth` [m]: y = A sin(2π x / λ) in the target plane,
/// A = 4 cm, λ = 20 cm, speed 2 cm/s along the curve.
inline ImagePath sinusoid_path(double duration = 20, double speed = 0.02, double depth = 0.5,
                               double f = 800) {
  ImagePath path;
  path.name = "sinusoid";
  const double amp = 0.04, wavelength = 0.20, scale = f / depth;
  double x = -0.16;  // [m] in the target plane, starting left of the optical axis
  for (double t = 0; t <= duration + 1e-9; t += path.dt) {
    const double y = amp * std::sin(2 * M_PI * x / wavelength);
    path.t.push_back(t);
    path.p.emplace_back(512 + scale * x, 512 + scale * y);
    const double slope = amp * 2 * M_PI / wavelength * std::cos(2 * M_PI * x / wavelength);
    x += speed * path.dt / std::sqrt(1 + slope * slope);  // constant speed along the curve
  }
  return path;
}

/// A coordinated turn: a circle of radius `radius` [px] at `speed` [px/s].
inline ImagePath circle_path(double duration = 20, double radius = 120, double speed = 120) {
  ImagePath path;
  path.name = "circle";
  const double w = speed / radius;
  for (double t = 0; t <= duration + 1e-9; t += path.dt) {
    path.t.push_back(t);
    path.p.emplace_back(512 + radius * std::cos(w * t), 512 + radius * std::sin(w * t));
  }
  return path;
}

/// A random smooth manoeuvre: each velocity component a sum of three sinusoids of random
/// frequency (0.05–0.4 Hz), amplitude and phase, ~60 px/s typical, like the thesis's
/// hand-moved targets (§5.6.2). Seeded.
inline ImagePath manoeuvre_path(unsigned seed, double duration = 20) {
  ImagePath path;
  path.name = "manoeuvre";
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> freq(0.05, 0.4), amp(15, 45), phase(0, 2 * M_PI);
  double fq[2][3], am[2][3], ph[2][3];
  for (int a = 0; a < 2; ++a)
    for (int k = 0; k < 3; ++k) {
      fq[a][k] = freq(gen);
      am[a][k] = amp(gen);
      ph[a][k] = phase(gen);
    }
  Vec2<double> p(512, 512);
  for (double t = 0; t <= duration + 1e-9; t += path.dt) {
    path.t.push_back(t);
    path.p.push_back(p);
    for (int a = 0; a < 2; ++a) {
      double v = 0;
      for (int k = 0; k < 3; ++k) v += am[a][k] * std::sin(2 * M_PI * fq[a][k] * t + ph[a][k]);
      p(a) += v * path.dt;
    }
  }
  return path;
}

/// Settings of one experiment.
struct PredictionSetup {
  double frame_rate = 30;  ///< [Hz]
  double noise_px = 5;     ///< σ of each pixel coordinate
  int latency_frames = 1;  ///< a frame captured at t arrives at t + latency
  int horizon_frames = 1;  ///< forecast this far beyond the arrival time
  double warmup_s = 1.0;   ///< errors are not counted before this [s]
  unsigned seed = 1;
  // Tuning [px, s]:
  double kf_acceleration = 100;           ///< CV white-acceleration σ [px/s²]
  double rls_forgetting = 0.85;           ///< λ_f
  double ct_linear_accel = 50;            ///< CT σ_a [px/s²]
  double ct_angular_accel = 2.0;          ///< CT σ_α [rad/s²]
  double gate = predict::kChi2Dof2_p999;  ///< innovation gate (NIS); +inf disables
};

/// One step of a trace: arrival time, truth at the forecast time, the measurement used, and
/// each predictor's forecast (in the order of the run's list).
struct PredictionSample {
  double t_arrival, t_target;
  Vec2<double> truth, measurement;
  std::vector<Vec2<double>> forecast;
};

/// Errors of one predictor on one path [px].
struct PredictionScore {
  double rms = 0, max = 0;
  int count = 0;
};

struct PredictionRun {
  std::vector<PredictionSample> trace;
  std::vector<Predictor> predictors;   ///< the run's list, in order
  std::vector<PredictionScore> score;  ///< one per entry of `predictors`
  /// The score of `p`; std::invalid_argument if `p` was not in the run.
  const PredictionScore& score_of(Predictor p) const {
    for (std::size_t i = 0; i < predictors.size(); ++i)
      if (predictors[i] == p) return score[i];
    throw std::invalid_argument(std::string("predictor '") + p.name() + "' was not in this run");
  }
};

namespace detail {
/// The filter configuration of the prediction experiment: the thesis's, with the setup's
/// measurement noise and gate.
inline predict::FilterConfig<double> forecast_config(const PredictionSetup& setup) {
  predict::FilterConfig<double> cfg = predict::thesis_config<double>();
  cfg.measurement_sigma = setup.noise_px;
  cfg.gate = setup.gate;
  return cfg;
}

/// Runs `filter` over the measurements: reset on the first, then predict a frame and update
/// on each; after each, the position `in.lookahead` ahead.
template <class Filter>
std::vector<Vec2<double>> forecasts_of(Filter& filter, const ForecastInput& in) {
  std::vector<Vec2<double>> out;
  out.reserve(in.measurements.size());
  for (std::size_t k = 0; k < in.measurements.size(); ++k) {
    if (k == 0) {
      filter.reset(in.measurements[k]);
    } else {
      filter.predict(in.frame_period);
      filter.update(in.measurements[k]);
    }
    out.push_back(filter.position_ahead(in.lookahead));
  }
  return out;
}
}  // namespace detail

/// Runs the predictors of `List` on `path`. The measurement of frame k is the truth at t_k
/// plus Gaussian noise; it arrives at t_k + latency, when each filter (which has seen frames
/// 0…k) forecasts the position at arrival + horizon. Each predictor's forecasts come from
/// its own unit (`P::forecasts`), so this template instantiates no filter.
template <class List = ThesisPredictors>
PredictionRun run_prediction(const ImagePath& path, const PredictionSetup& setup) {
  std::mt19937_64 gen(setup.seed);
  std::normal_distribution<double> noise(0.0, setup.noise_px);
  ForecastInput in;
  in.frame_period = 1.0 / setup.frame_rate;
  in.lookahead = (setup.latency_frames + setup.horizon_frames) * in.frame_period;
  std::vector<double> tk;
  for (int k = 0;; ++k) {
    const double t = k * in.frame_period;
    if (t + in.lookahead > path.duration()) break;
    in.measurements.push_back(path.at(t) + Vec2<double>(noise(gen), noise(gen)));
    tk.push_back(t);
  }
  PredictionRun run;
  run.predictors = List::ids();
  std::vector<std::vector<Vec2<double>>> forecasts;
  List::for_each([&](auto p) { forecasts.push_back(decltype(p)::forecasts(in, setup)); });
  run.score.resize(run.predictors.size());
  std::vector<double> sq(run.predictors.size(), 0.0);
  for (std::size_t k = 0; k < tk.size(); ++k) {
    PredictionSample s;
    s.t_arrival = tk[k] + setup.latency_frames * in.frame_period;
    s.t_target = tk[k] + in.lookahead;
    s.truth = path.at(s.t_target);
    s.measurement = in.measurements[k];
    for (std::size_t i = 0; i < forecasts.size(); ++i) {
      s.forecast.push_back(forecasts[i][k]);
      if (tk[k] >= setup.warmup_s) {
        const double e = (forecasts[i][k] - s.truth).norm();
        sq[i] += e * e;
        run.score[i].max = std::max(run.score[i].max, e);
        ++run.score[i].count;
      }
    }
    run.trace.push_back(std::move(s));
  }
  for (std::size_t i = 0; i < run.score.size(); ++i)
    run.score[i].rms = run.score[i].count ? std::sqrt(sq[i] / run.score[i].count) : 0.0;
  return run;
}

}  // namespace parallax::thesis
