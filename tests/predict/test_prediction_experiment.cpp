// The claims of docs/estimation.md about the predictors, measured on the experiment that
// parallax_predictors runs (30 Hz, 5 px noise, one frame of latency, one frame ahead).
#include <gtest/gtest.h>

#include "thesis/prediction_experiment.hpp"

namespace {

using namespace parallax::thesis;

double rms(const PredictionRun& r, Predictor p) { return r.score_of(p).rms; }

TEST(PredictionExperiment, OnTheSinusoidKfRlsAndEkfBeatTheRawMeasurement) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    PredictionSetup setup;
    setup.seed = seed;
    const PredictionRun r = run_prediction(sinusoid_path(), setup);
    EXPECT_LT(rms(r, Kf::id), rms(r, Raw::id)) << seed;
    EXPECT_LT(rms(r, Rls::id), rms(r, Raw::id)) << seed;
    EXPECT_LT(rms(r, Ekf::id), rms(r, Raw::id)) << seed;
    EXPECT_LT(rms(r, Ukf::id), rms(r, Raw::id)) << seed;
  }
}

TEST(PredictionExperiment, OnTheCircleTheEkfBeatsTheKf) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    PredictionSetup setup;
    setup.seed = seed;
    const PredictionRun r = run_prediction(circle_path(), setup);
    EXPECT_LT(rms(r, Ekf::id), rms(r, Kf::id)) << seed;
    EXPECT_LT(rms(r, Ukf::id), rms(r, Kf::id)) << seed;
  }
}

TEST(PredictionExperiment, RawErrorIsTheNoisePlusTheMotionOverTheLookahead) {
  // A sanity check of the harness itself: the raw forecast's RMS is about √2 · σ (noise of
  // both coordinates) combined with the ~2 frames of motion it ignores.
  PredictionSetup setup;
  const PredictionRun r = run_prediction(sinusoid_path(), setup);
  const double noise = std::sqrt(2.0) * setup.noise_px;
  const double motion = 32.0 * 2 / 30;  // 2 cm/s at 0.5 m and 800 px: 32 px/s, 2 frames
  EXPECT_NEAR(rms(r, Raw::id), std::hypot(noise, motion), 0.6);
}

}  // namespace
