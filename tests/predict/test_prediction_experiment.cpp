// The claims of docs/estimation.md about the predictors, measured on the experiment that
// parallax_predictors runs (30 Hz, 5 px noise, one frame of latency, one frame ahead).
#include <gtest/gtest.h>

#include "thesis/prediction_experiment.hpp"

namespace {

using namespace parallax::thesis;

double rms(const PredictionRun& r, Predictor p) { return r.score[static_cast<int>(p)].rms; }

TEST(PredictionExperiment, OnTheSinusoidKfRlsAndEkfBeatTheRawMeasurement) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    PredictionSetup setup;
    setup.seed = seed;
    const PredictionRun r = run_prediction(sinusoid_path(), setup);
    EXPECT_LT(rms(r, Predictor::kf), rms(r, Predictor::raw)) << seed;
    EXPECT_LT(rms(r, Predictor::rls), rms(r, Predictor::raw)) << seed;
    EXPECT_LT(rms(r, Predictor::ekf), rms(r, Predictor::raw)) << seed;
    EXPECT_LT(rms(r, Predictor::ukf), rms(r, Predictor::raw)) << seed;
  }
}

TEST(PredictionExperiment, OnTheCircleTheEkfBeatsTheKf) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    PredictionSetup setup;
    setup.seed = seed;
    const PredictionRun r = run_prediction(circle_path(), setup);
    EXPECT_LT(rms(r, Predictor::ekf), rms(r, Predictor::kf)) << seed;
    EXPECT_LT(rms(r, Predictor::ukf), rms(r, Predictor::kf)) << seed;
  }
}

TEST(PredictionExperiment, RawErrorIsTheNoisePlusTheMotionOverTheLookahead) {
  // A sanity check of the harness itself: the raw forecast's RMS is about √2 · σ (noise of
  // both coordinates) combined with the ~2 frames of motion it ignores.
  PredictionSetup setup;
  const PredictionRun r = run_prediction(sinusoid_path(), setup);
  const double noise = std::sqrt(2.0) * setup.noise_px;
  const double motion = 32.0 * 2 / 30;  // 2 cm/s at 0.5 m and 800 px: 32 px/s, 2 frames
  EXPECT_NEAR(rms(r, Predictor::raw), std::hypot(noise, motion), 0.6);
}

}  // namespace
