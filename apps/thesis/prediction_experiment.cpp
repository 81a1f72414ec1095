// The prediction experiment's runner, compiled once (libparallax_thesis): it instantiates all
// five filters, which no unit that only needs the types should pay for.
#include "thesis/prediction_experiment.hpp"

#include "parallax/predict/ekf.hpp"
#include "parallax/predict/kalman.hpp"
#include "parallax/predict/rls.hpp"
#include "parallax/predict/ukf.hpp"

namespace parallax::thesis {

PredictionRun run_prediction(const ImagePath& path, const PredictionSetup& setup) {
  using namespace parallax::predict;
  std::mt19937_64 gen(setup.seed);
  std::normal_distribution<double> noise(0.0, setup.noise_px);
  FilterConfig<double> cfg = thesis_config<double>();
  cfg.measurement_sigma = setup.noise_px;
  cfg.gate = setup.gate;
  KalmanFilter<ConstantVelocity<double>> kf(ConstantVelocity<double>(setup.kf_acceleration), cfg);
  FilterConfig<double> rls_cfg = cfg;
  rls_cfg.forgetting = setup.rls_forgetting;
  RecursiveLeastSquares<ConstantVelocity<double>> rls(ConstantVelocity<double>(1.0), rls_cfg);
  const CoordinatedTurn<double> ct(setup.ct_linear_accel, setup.ct_angular_accel);
  ExtendedKalmanFilter<CoordinatedTurn<double>> ekf(ct, cfg);
  UnscentedKalmanFilter<CoordinatedTurn<double>> ukf(ct, cfg);

  const double frame = 1.0 / setup.frame_rate;
  const double lookahead = (setup.latency_frames + setup.horizon_frames) * frame;
  PredictionRun run;
  double sq[5] = {0, 0, 0, 0, 0};
  for (int k = 0;; ++k) {
    const double tk = k * frame;
    if (tk + lookahead > path.duration()) break;
    const Vec2<double> z = path.at(tk) + Vec2<double>(noise(gen), noise(gen));
    if (k == 0) {
      kf.reset(z);
      rls.reset(z);
      ekf.reset(z);
      ukf.reset(z);
    } else {
      kf.predict(frame);
      rls.predict(frame);
      ekf.predict(frame);
      ukf.predict(frame);
      kf.update(z);
      rls.update(z);
      ekf.update(z);
      ukf.update(z);
    }
    PredictionSample s;
    s.t_arrival = tk + setup.latency_frames * frame;
    s.t_target = tk + lookahead;
    s.truth = path.at(s.t_target);
    s.measurement = z;
    s.forecast[0] = z;
    s.forecast[1] = kf.position_ahead(lookahead);
    s.forecast[2] = rls.position_ahead(lookahead);
    s.forecast[3] = ekf.position_ahead(lookahead);
    s.forecast[4] = ukf.position_ahead(lookahead);
    if (tk >= setup.warmup_s) {
      for (int i = 0; i < 5; ++i) {
        const double e = (s.forecast[i] - s.truth).norm();
        sq[i] += e * e;
        run.score[i].max = std::max(run.score[i].max, e);
        ++run.score[i].count;
      }
    }
    run.trace.push_back(s);
  }
  for (int i = 0; i < 5; ++i)
    run.score[i].rms = run.score[i].count ? std::sqrt(sq[i] / run.score[i].count) : 0.0;
  return run;
}

}  // namespace parallax::thesis
