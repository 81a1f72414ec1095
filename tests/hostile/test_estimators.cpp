// Hostile inputs against the predictors (cases 5-7) and through the servo, and a
// randomized property test of the four filters (fixed seed, >= 1e5 hostile calls each).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "hostile/hostile_util.hpp"
#include "parallax/predict/ekf.hpp"
#include "parallax/predict/feature_bank.hpp"
#include "parallax/predict/kalman.hpp"
#include "parallax/predict/rls.hpp"
#include "parallax/predict/ukf.hpp"
#include "parallax/servo/servo.hpp"

namespace {

using namespace parallax;
using namespace parallax::predict;
using Kf = KalmanFilter<ConstantVelocity<double>>;
using V2 = Vec2<double>;

// ---- case 16: a capture gap beyond max_dt is not ok ------------------------------------

TEST(HostileCase16, APointRestartedAfterAGapBeyondMaxDtSaysSo) {
  FeatureBank<Kf, 2> bank;
  FeatureBank<Kf, 2>::ImagePoints z;
  z << 0.1, 0.3, 0.2, 0.4;  // point 0 at (0.1, 0.2), point 1 at (0.3, 0.4)
  FeatureBank<Kf, 2>::Mask both{true, true};
  ASSERT_EQ(bank.observe(0.0, z, both), Status::ok);
  ASSERT_EQ(bank.observe(0.033, z, both), Status::ok);
  EXPECT_EQ(bank.point_status(0), Status::ok);
  // 60 s later (max_dt 10 s): the points start again from the measurement, and say why.
  ASSERT_EQ(bank.observe(60.0, z, both), Status::ok);
  EXPECT_EQ(bank.point_status(0), Status::invalid_argument);
  EXPECT_EQ(bank.point_status(1), Status::invalid_argument);
  EXPECT_FALSE(bank.missing(0));
  EXPECT_EQ(bank.positions_at(60.0).col(0), V2(0.1, 0.2));
  // The next frame is an ordinary update again.
  ASSERT_EQ(bank.observe(60.033, z, both), Status::ok);
  EXPECT_EQ(bank.point_status(0), Status::ok);
}

// ---- case 5: a two-point start over a vanishing interval ---------------------------------

TEST(HostileCase05, KalmanTwoPointStartOverOneNanosecondIsRefused) {
  Kf f;
  ASSERT_EQ(f.reset(V2(100, 100)), Status::ok);
  EXPECT_EQ(f.predict(1e-9), Status::invalid_argument);  // below min_dt = 1e-4 s
  EXPECT_EQ(f.update(V2(103, 100)), Status::ok);         // the same instant: averaged
  EXPECT_TRUE(f.initializing());
  EXPECT_EQ(f.velocity(), V2::Zero());
  EXPECT_LT((f.position_ahead(0.033) - V2(101.5, 100)).norm(), 1e-9);
}

TEST(HostileCase05, StereoServoWithAKfBankOnFramesOneNanosecondApartStaysCalm) {
  using Bank = predict::Bank<Kf>;
  using ServoT =
      servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated, interaction::Current, Bank>;
  ServoT::Config c;
  c.features.rig = StereoRig<double>::parallel(0.1);
  Eigen::Matrix<double, 3, 4> p;
  p << -0.05, 0.05, 0.05, -0.05, -0.05, -0.05, 0.05, 0.05, 0.5, 0.5, 0.5, 0.5;
  ASSERT_EQ(c.features.rig.project<4>(p, c.desired), Status::ok);
  c.predictor.config.measurement_sigma = 5.0 / 800;  // normalized units
  c.predictor.config.initial_variance = 1e-2;
  ServoT servo(c);
  ServoT::FeatureVector s = c.desired * 1.1;
  ASSERT_EQ(servo.observe(1.0, s), Status::ok);
  ServoT::FeatureVector s2 = s;
  s2(0) += 3.0 / 800;  // 3 px, 1 ns later
  ASSERT_EQ(servo.observe(1.0 + 1e-9, s2), Status::ok);
  Twist<double> v;
  const Status st = servo.update(1.0 + 0.033, v);
  ASSERT_TRUE(all_finite(v));
  EXPECT_TRUE(st == Status::ok || st == Status::saturated) << to_string(st);
  EXPECT_LT(v.head<3>().norm(), 1.0);  // m/s: was 9 km/s
  EXPECT_LT(v.tail<3>().norm(), 5.0);  // rad/s: was 4900 rad/s
}

// ---- case 6: a P0 that is not a covariance --------------------------------------------------

TEST(HostileCase06, ResetRefusesANonPsdCovariance) {
  Kf f;
  Kf::Covariance p0 = Kf::Covariance::Identity() * 4;
  p0(0, 0) = -5;
  const Kf::State x0 = Kf::State::Zero();
  EXPECT_EQ(f.reset(x0, p0), Status::invalid_argument);
  p0 = Kf::Covariance::Identity();
  p0(0, 1) = 3;  // asymmetric
  EXPECT_EQ(f.reset(x0, p0), Status::invalid_argument);
  p0(1, 0) = 3;  // symmetric, eigenvalues 1 ± 3: indefinite
  EXPECT_EQ(f.reset(x0, p0), Status::invalid_argument);
  p0 = Kf::Covariance::Identity();
  p0(0, 0) = 0;  // semi-definite: a known position
  EXPECT_EQ(f.reset(x0, p0), Status::ok);
  ASSERT_EQ(f.update(V2(1, 1)), Status::ok);
  EXPECT_GE(f.covariance()(0, 0), 0.0);
  EXPECT_GE(f.covariance().diagonal().minCoeff(), 0.0);
}

// ---- case 7: overflowing innovations, a filter coasting forever ----------------------------

TEST(HostileCase07, AJumpOf1e160IsAnOutlierAndCountsTowardReinitialisation) {
  Kf f;
  f.reset(V2(100, 100));
  f.predict(0.033);
  f.update(V2(101, 100));
  for (int k = 0; k < 10; ++k) ASSERT_EQ(f.predict(0.033), Status::ok);
  int outliers = 0;
  for (int k = 0; k < f.config().max_consecutive_outliers; ++k) {
    const Status st = f.update(V2(1e160, 1e160));
    outliers += st == Status::outlier;
  }
  EXPECT_EQ(outliers, f.config().max_consecutive_outliers);
  EXPECT_EQ(f.reinitializations(), 1);
  EXPECT_TRUE(std::isfinite(f.nis()));
  EXPECT_EQ(f.position(), V2(1e160, 1e160));  // re-initialized where the target now is
  // The same with an innovation that itself overflows (z = −1.7e308 against +1e308):
  Kf g;
  g.reset(V2(1e308, 0));
  g.predict(0.033);
  g.update(V2(1e308, 0));
  EXPECT_EQ(g.update(V2(-1.7e308, 0)), Status::outlier);
}

TEST(HostileCase07, RlsCoastingStopsAtMaxVarianceAndRestartsOnTheNextUpdate) {
  FilterConfig<double> cfg;
  cfg.forgetting = 0.9;
  RecursiveLeastSquares<ConstantVelocity<double>> f(ConstantVelocity<double>(), cfg);
  f.reset(V2(10, 10));
  f.predict(0.033);
  ASSERT_EQ(f.update(V2(11, 10)), Status::ok);
  int stale = 0;
  for (int k = 0; k < 10000; ++k) {
    const Status st = f.predict(0.033);
    ASSERT_TRUE(st == Status::ok || st == Status::stale_input) << to_string(st) << " at " << k;
    stale += st == Status::stale_input;
    ASSERT_TRUE(all_finite(f.covariance()));
  }
  EXPECT_GT(stale, 9000);  // 1/0.9 per step reaches 1e12 within a few hundred steps
  EXPECT_TRUE(f.coasted_out());
  EXPECT_LE(f.covariance().diagonal().maxCoeff(), cfg.max_variance);
  EXPECT_EQ(f.update(V2(50, 60)), Status::ok);  // restarts here: the estimate moves
  EXPECT_EQ(f.position(), V2(50, 60));
  EXPECT_EQ(f.reinitializations(), 1);
  EXPECT_EQ(f.predict(0.033), Status::ok);
  EXPECT_EQ(f.update(V2(51, 60)), Status::ok);
  EXPECT_GT(f.velocity()(0), 0.0);
}

// ---- property tests: each filter under 1e5 hostile calls ---------------------------------

template <class F>
void filter_property(std::uint64_t seed, long* tried, long* violations) {
  std::mt19937_64 gen(seed);
  F f;
  for (int k = 0; k < 100000; ++k) {
    const int what = static_cast<int>(gen() % 10);
    Status st = Status::ok;
    if (what == 0) {
      st = f.reset(hostile::vector<2>(gen, 500.0, 0.7));
    } else if (what == 1) {
      typename F::Covariance p = F::Covariance::Identity() * std::abs(hostile::scalar(gen));
      p(0, 1) = p(1, 0) = hostile::scalar(gen);
      st = f.reset(typename F::State(F::State::Constant(hostile::scalar(gen))), p);
    } else if (what < 6) {
      const double dt = gen() % 3 ? 0.033 : hostile::scalar(gen);
      st = f.predict(dt, hostile::vector<2>(gen, 100.0, 0.8));
    } else {
      st = f.update(hostile::vector<2>(gen, 500.0, 0.6));
    }
    ++*tried;
    const bool finite = all_finite(f.state()) && all_finite(f.covariance()) &&
                        all_finite(f.position()) && all_finite(f.velocity()) &&
                        std::isfinite(f.nis()) && all_finite(f.position_ahead(0.033));
    const bool psd =
        f.covariance().diagonal().minCoeff() >= -1e-9 * (1 + f.covariance().cwiseAbs().maxCoeff());
    const bool bounded = f.covariance().diagonal().maxCoeff() <= f.config().max_variance;
    if (!finite || !psd || !bounded) {
      if (++*violations <= 3)
        ADD_FAILURE() << "seed " << seed << " step " << k << " call " << what << " -> "
                      << to_string(st) << " finite " << finite << " psd " << psd << " bounded "
                      << bounded << "\nx " << f.state().transpose() << "\nP\n"
                      << f.covariance();
    }
  }
}

TEST(HostileProperty, FiltersUnderRandomCalls) {
  long tried = 0, violations = 0;
  filter_property<Kf>(15101, &tried, &violations);
  filter_property<RecursiveLeastSquares<ConstantVelocity<double>>>(15102, &tried, &violations);
  filter_property<ExtendedKalmanFilter<CoordinatedTurn<double>>>(15103, &tried, &violations);
  filter_property<UnscentedKalmanFilter<CoordinatedTurn<double>>>(15104, &tried, &violations);
  filter_property<KalmanFilter<ConstantAcceleration<double>>>(15105, &tried, &violations);
  EXPECT_EQ(tried, 500000);
  EXPECT_EQ(violations, 0);
}

// A bank of 4 KF points under 1e5 hostile frames (times, pixels, masks, ego input): positions
// at any time ahead and velocities always finite.
TEST(HostileProperty, FeatureBankUnderRandomFrames) {
  std::mt19937_64 gen(15106);
  FeatureBank<Kf, 4> bank;
  double t = 0;
  long tried = 0, violations = 0;
  for (int k = 0; k < 100000; ++k) {
    t = gen() % 10 ? t + 0.033 : hostile::scalar(gen);
    Eigen::Matrix<double, 2, 4> z, ego;
    for (int i = 0; i < 4; ++i) {
      z.col(i) = hostile::vector<2>(gen, 500.0, 0.8);
      ego.col(i) = gen() % 10 ? V2::Zero() : hostile::vector<2>(gen, 50.0, 0.5);
    }
    std::array<bool, 4> valid{};
    for (auto& b : valid) b = gen() % 4 != 0;
    bank.observe(t, z, valid, ego);
    ++tried;
    const auto p = bank.positions_at(t + 0.033);
    if (!all_finite(p) || !all_finite(bank.velocities())) {
      if (++violations <= 3)
        ADD_FAILURE() << "step " << k << " t " << t << "\n" << p << "\n" << bank.velocities();
    }
  }
  EXPECT_EQ(tried, 100000);
  EXPECT_EQ(violations, 0);
}

}  // namespace
