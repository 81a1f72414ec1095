#include "parallax/predict/feature_bank.hpp"
#include "parallax/predict/kalman.hpp"
#include "predict_util.hpp"

namespace {

using namespace parallax::predict;
using parallax::Status;
using Bank = FeatureBank<KalmanFilter<ConstantVelocity<double>>, 8>;  // a 4-point stereo target

Bank::ImagePoints truth(double t) {
  Bank::ImagePoints p;
  for (int i = 0; i < 8; ++i) p.col(i) << 100 + 40 * i + 30 * t, 200 + 10 * i - 20 * t;
  return p;
}

Bank::ImagePoints noisy(const Bank::ImagePoints& p, double sigma) {
  Bank::ImagePoints z = p;
  for (int i = 0; i < 8; ++i)
    z.col(i) += Eigen::Vector2d(ptest::gaussian(sigma), ptest::gaussian(sigma));
  return z;
}

Bank make_bank(int max_missing = 10) {
  FilterConfig<double> cfg;
  cfg.measurement_sigma = 1;
  return Bank(ConstantVelocity<double>(5), cfg, max_missing);
}

TEST(FeatureBank, PredictsAheadToCompensateLatencyAtVariableRate) {
  Bank bank = make_bank();
  Bank::Mask all;
  all.fill(true);
  double t = 0;
  ASSERT_EQ(bank.observe(t, noisy(truth(t), 1), all), Status::ok);
  for (int k = 0; k < 90; ++k) {
    t += ptest::uniform(0.025, 0.045);  // jittery camera
    ASSERT_EQ(bank.observe(t, noisy(truth(t), 1), all), Status::ok);
  }
  // Vision latency 70 ms, controller 4 ms after that: forecast to "now".
  const double now = t + 0.074;
  const Bank::ImagePoints ahead = bank.positions_at(now);
  EXPECT_LT((ahead - truth(now)).colwise().norm().maxCoeff(), 1.5);  // ~filtered noise
  // Doing nothing (the last frame as is) is off by the 74 ms of motion, ≈ 2.7 px.
  EXPECT_GT((bank.positions_at(t) - truth(now)).colwise().norm().minCoeff(), 1.5);
  EXPECT_NEAR(bank.velocities()(0, 3), 30.0, 2.0);
  EXPECT_EQ(bank.time(), t);
}

TEST(FeatureBank, OccludedPointsKeepBeingPredictedAndAreFlagged) {
  Bank bank = make_bank(10);
  Bank::Mask all, some;
  all.fill(true);
  some.fill(true);
  some[2] = some[5] = false;  // two points occluded
  double t = 0;
  auto step = [&](const Bank::Mask& mask) {
    t += 1.0 / 30;
    bank.observe(t, noisy(truth(t), 1), mask);
  };
  bank.observe(t, noisy(truth(t), 1), all);
  for (int k = 0; k < 60; ++k) step(all);
  for (int k = 0; k < 8; ++k) {
    step(some);
    EXPECT_TRUE(bank.missing(2));
    EXPECT_FALSE(bank.missing(1));
    EXPECT_EQ(bank.frames_missing(5), k + 1);
    EXPECT_FALSE(bank.lost(5));
  }
  // Predicted through the occlusion: still on the truth.
  const Bank::ImagePoints p = bank.positions_at(t);
  EXPECT_LT((p.col(2) - truth(t).col(2)).norm(), 2.0);
  EXPECT_EQ(bank.tracked_count(), 8);
  for (int k = 0; k < 5; ++k) step(some);
  EXPECT_TRUE(bank.lost(2));  // 13 frames > 10
  EXPECT_EQ(bank.tracked_count(), 6);
  // It comes back on its prediction: its track goes on, velocity and all.
  step(all);
  EXPECT_FALSE(bank.lost(2));
  EXPECT_EQ(bank.point_status(2), Status::ok);
  EXPECT_NEAR(bank.velocities()(0, 2), 30.0, 3.0);
  for (int k = 0; k < 30; ++k) step(all);
  EXPECT_FALSE(bank.lost(2));
  EXPECT_EQ(bank.frames_missing(2), 0);
  EXPECT_LT((bank.positions_at(t).col(2) - truth(t).col(2)).norm(), 2.0);
}

// A point lost for longer than max_missing_frames that comes back where its coasted filter
// expects it continues its track: its velocity is known at once. One that comes back outside
// the filter's gate (another blob, or the point moved otherwise) starts again there, at rest,
// and says so (outlier). A restart at rest would give the servo's feed-forward one point
// standing still for its first frames.
TEST(FeatureBank, ALostPointBackOnItsPredictionContinuesItsTrack) {
  for (const double jump : {0.0, 200.0}) {
    Bank bank = make_bank(0);  // lost as soon as a frame misses it
    Bank::Mask all, some;
    all.fill(true);
    some = all;
    some[4] = false;
    double t = 0;
    bank.observe(t, truth(t), all);
    for (int k = 0; k < 60; ++k) {
      t += 1.0 / 30;
      bank.observe(t, truth(t), all);
    }
    for (int k = 0; k < 15; ++k) {  // half a second unseen
      t += 1.0 / 30;
      bank.observe(t, truth(t), some);
      EXPECT_TRUE(bank.lost(4));
    }
    t += 1.0 / 30;
    Bank::ImagePoints z = truth(t);
    z(0, 4) += jump;
    ASSERT_EQ(bank.observe(t, z, all), Status::ok);
    EXPECT_FALSE(bank.lost(4));
    if (jump == 0) {
      EXPECT_EQ(bank.point_status(4), Status::ok);
      EXPECT_NEAR(bank.velocities()(0, 4), 30.0, 1.0);
      EXPECT_NEAR(bank.velocities()(1, 4), -20.0, 1.0);
      EXPECT_EQ(bank.filter(4).reinitializations(), 0);
    } else {
      EXPECT_EQ(bank.point_status(4), Status::outlier);
      EXPECT_EQ(bank.velocities().col(4), Eigen::Vector2d::Zero());
      EXPECT_EQ(bank.positions_at(t).col(4), z.col(4));
    }
  }
}

TEST(FeatureBank, RejectsFramesOutOfOrderAndNonFiniteInput) {
  Bank bank = make_bank();
  Bank::Mask all;
  all.fill(true);
  bank.observe(1.0, truth(1.0), all);
  bank.observe(1.1, truth(1.1), all);
  const Bank::ImagePoints before = bank.positions_at(1.1);
  EXPECT_EQ(bank.observe(1.05, truth(1.05), all), Status::stale_input);
  EXPECT_EQ(bank.observe(std::nan(""), truth(1.2), all), Status::invalid_argument);
  Bank::ImagePoints ego = Bank::ImagePoints::Zero();
  ego(0, 0) = std::nan("");
  EXPECT_EQ(bank.observe(1.2, truth(1.2), all, ego), Status::non_finite_input);
  EXPECT_EQ(bank.positions_at(1.1), before);  // nothing changed
  // A NaN pixel is a missing point, reported, never a corrupted filter.
  Bank::ImagePoints z = truth(1.2);
  z(1, 4) = std::nan("");
  EXPECT_EQ(bank.observe(1.2, z, all), Status::ok);
  EXPECT_EQ(bank.point_status(4), Status::non_finite_input);
  EXPECT_TRUE(bank.missing(4));
  EXPECT_TRUE(bank.positions_at(1.3).allFinite());
  EXPECT_THROW(Bank(ConstantVelocity<double>(), FilterConfig<double>(), -1), std::invalid_argument);
}

TEST(FeatureBank, FloatBankWorks) {
  FeatureBank<KalmanFilter<ConstantVelocity<float>>, 4> bank;
  FeatureBank<KalmanFilter<ConstantVelocity<float>>, 4>::Mask all;
  all.fill(true);
  Eigen::Matrix<float, 2, 4> z = Eigen::Matrix<float, 2, 4>::Constant(100.0f);
  for (int k = 0; k < 30; ++k) {
    z.row(0).array() += 1.0f;
    ASSERT_EQ(bank.observe(k / 30.0f, z, all), Status::ok);
  }
  EXPECT_NEAR(bank.velocities()(0, 0), 30.0f, 3.0f);
}

}  // namespace

// predict::Bank::ego_motion: on, the ego input L̂·v is the camera's part of the image
// motion and the filters estimate the target's own (here 0); off (the thesis's filters), the
// input is ignored and the filters estimate the whole image motion (here 30 px/s). Either way
// the prediction at "now" follows the point.
TEST(FeatureBank, BankPolicyEgoMotionSwitch) {
  for (bool ego_on : {true, false}) {
    parallax::predict::Bank<KalmanFilter<ConstantVelocity<double>>> policy;
    policy.model = ConstantVelocity<double>(5);
    policy.config.measurement_sigma = 1;
    policy.ego_motion = ego_on;
    using Runtime = decltype(policy)::Runtime<double, 8>;
    Runtime bank(policy);
    Runtime::Mask all;
    all.fill(true);
    Runtime::ImagePoints ego;  // all of the image motion of truth() is the camera's
    ego.row(0).setConstant(30);
    ego.row(1).setConstant(-20);
    double t = 0;
    for (int k = 0; k <= 90; ++k, t += 1.0 / 30)
      ASSERT_EQ(bank.observe(t, noisy(truth(t), 1), all, ego), Status::ok);
    t -= 1.0 / 30;
    const double own = bank.velocities()(0, 3);
    if (ego_on)
      EXPECT_NEAR(own, 0.0, 3.0);
    else
      EXPECT_NEAR(own, 30.0, 3.0);
    const double now = t + 0.1;
    EXPECT_LT((bank.positions_at(now, ego) - truth(now)).colwise().norm().maxCoeff(), 2.0)
        << ego_on;
  }
}
