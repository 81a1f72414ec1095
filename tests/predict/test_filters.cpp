#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/AutoDiff>  // after Eigen/Core, which it needs

#include "parallax/predict/ekf.hpp"
#include "parallax/predict/kalman.hpp"
#include "parallax/predict/rls.hpp"
#include "parallax/predict/ukf.hpp"
#include "predict_util.hpp"

namespace {

using namespace parallax::predict;
using parallax::Status;
using parallax::Vec2;
constexpr double kInf = std::numeric_limits<double>::infinity();

using Kf = KalmanFilter<ConstantVelocity<double>>;
using Rls = RecursiveLeastSquares<ConstantVelocity<double>>;
using Ekf = ExtendedKalmanFilter<CoordinatedTurn<double>>;
using Ukf = UnscentedKalmanFilter<CoordinatedTurn<double>>;

TEST(Jacobians, CoordinatedTurnEqualsFiniteDifferencesAndAutoDiff) {
  const CoordinatedTurn<double> m;
  using Ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, 5, 1>>;
  for (int i = 0; i < 1000; ++i) {
    Eigen::Matrix<double, 5, 1> x;
    // Include u = 0 (heading unobservable) and headings across the ±π wrap.
    x << ptest::uniform(0, 1000), ptest::uniform(0, 1000), ptest::uniform(-4, 4),
        i % 10 == 0 ? 0.0 : ptest::uniform(-200, 200), ptest::uniform(-3, 3);
    const double dt = ptest::uniform(0.001, 0.2);
    const Eigen::Matrix<double, 5, 5> j = m.jacobian(x, dt);
    Eigen::Matrix<double, 5, 5> fd;
    for (int k = 0; k < 5; ++k) {
      Eigen::Matrix<double, 5, 1> e = Eigen::Matrix<double, 5, 1>::Zero();
      e(k) = 1e-6;
      fd.col(k) = (m.propagate(x + e, dt) - m.propagate(x - e, dt)) / 2e-6;
    }
    // FD rounding: ε·|x|/h ≈ 2e-16 · 1000 / 1e-6 ≈ 2e-7 for the position rows.
    EXPECT_LT((j - fd).cwiseAbs().maxCoeff(), 1e-6 * (1 + std::abs(x(3)) * dt)) << i;
    Eigen::Matrix<Ad, 5, 1> xa;
    for (int k = 0; k < 5; ++k) xa(k) = Ad(x(k), 5, k);
    const Eigen::Matrix<Ad, 5, 1> ya = parallax::predict::coordinated_turn<Ad>(xa, Ad(dt));
    Eigen::Matrix<double, 5, 5> ja;
    for (int r = 0; r < 5; ++r) ja.row(r) = ya(r).derivatives().transpose();
    EXPECT_LT((j - ja).cwiseAbs().maxCoeff(), 1e-12 * (1 + std::abs(x(3)))) << i;
  }
}

TEST(Jacobians, ThesisEquation334IsNotTheJacobianOfTheModel) {
  // Erratum 12: eq 3.34 evaluates the heading terms at θ, not θ + ωΔT/2.
  const CoordinatedTurn<double> m;
  Eigen::Matrix<double, 5, 1> x;
  x << 0, 0, 0.3, 100, 2.0;
  const double dt = 0.1;
  const Eigen::Matrix<double, 5, 5> j = m.jacobian(x, dt);
  const double eq334_02 = -x(3) * dt * std::sin(x(2));
  EXPECT_GT(std::abs(j(0, 2) - eq334_02), 0.1);
}

TEST(Jacobians, LinearModelsAreTheirOwnJacobian) {
  const ConstantVelocity<double> cv;
  const ConstantAcceleration<double> ca;
  const Eigen::Vector4d x(1, 2, 3, 4);
  EXPECT_LT((cv.propagate(x, 0.1) - cv.jacobian(x, 0.1) * x).norm(), 1e-15);
  EXPECT_NEAR(cv.propagate(x, 0.1)(0), 1.3, 1e-15);
  Eigen::Matrix<double, 6, 1> y;
  y << 0, 0, 1, 2, 10, 20;
  EXPECT_NEAR(ca.propagate(y, 0.5)(0), 0.5 + 0.5 * 10 * 0.25, 1e-15);
  EXPECT_NEAR(ca.propagate(y, 0.5)(3), 2 + 20 * 0.5, 1e-15);
}

TEST(ProcessNoise, DiagonalIsEquation313AndFullHasTheCrossTerms) {
  const double a = 0.1, dt = 1.0;  // eq 4.6: Q = diag(1/4, 1/4, 1, 1) · 1e-2
  const Eigen::Matrix4d qd = ConstantVelocity<double>(a, NoiseForm::diagonal).process_noise({}, dt);
  Eigen::Vector4d expected(0.25e-2, 0.25e-2, 1e-2, 1e-2);
  EXPECT_LT((qd.diagonal() - expected).norm(), 1e-15);
  EXPECT_EQ(qd(0, 2), 0.0);
  const Eigen::Matrix4d qf = ConstantVelocity<double>(a, NoiseForm::full).process_noise({}, 0.5);
  EXPECT_NEAR(qf(0, 2), 0.01 * 0.125 / 2, 1e-16);  // a² ΔT³/2 (erratum 11)
  EXPECT_NEAR(qf(1, 3), qf(0, 2), 1e-18);
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(qf).eigenvalues().minCoeff(), -1e-18);
}

TEST(Filters, EgoMotionInputSeparatesTheTargetsOwnMotion) {
  // A static target, a camera whose motion moves the image point at −40 px/s in x.
  FilterConfig<double> cfg;
  cfg.measurement_sigma = 1;
  Kf with(ConstantVelocity<double>(10), cfg), without(ConstantVelocity<double>(10), cfg);
  Ekf ekf(CoordinatedTurn<double>(5, 0.5), cfg);
  Vec2<double> p(600, 400);
  const Vec2<double> ego(-40, 0);
  with.reset(p);
  without.reset(p);
  ekf.reset(p);
  for (int k = 0; k < 120; ++k) {
    const double dt = 1.0 / 30;
    p += ego * dt;
    const Vec2<double> z = p + Vec2<double>(ptest::gaussian(1), ptest::gaussian(1));
    with.predict(dt, ego);
    without.predict(dt);
    ekf.predict(dt, ego);
    with.update(z);
    without.update(z);
    ekf.update(z);
  }
  EXPECT_LT(with.velocity().norm(), 3.0);  // the target itself is still
  EXPECT_LT(ekf.velocity().norm(), 5.0);
  EXPECT_NEAR(without.velocity().x(), -40.0, 3.0);  // the thesis's filter sees the sum
  // And the forecast includes the expected ego displacement.
  EXPECT_NEAR(with.position_ahead(0.5, ego).x() - with.position().x(), -20.0, 2.0);
}

template <class F>
void check_gate(F filter, const char* name) {
  // At steady state on a constant-velocity target: a 99 % gate rejects every 20σ outlier and
  // at most 2 % of good measurements (1 % expected for a consistent filter).
  const double sigma = 2;
  Vec2<double> p(300, 300);
  const Vec2<double> v(30, -20);
  filter.reset(p);
  int good = 0, good_rejected = 0, bad = 0, bad_rejected = 0;
  for (int k = 1; k < 6000; ++k) {
    const double dt = 1.0 / 30;
    p += v * dt;
    ASSERT_EQ(filter.predict(dt), Status::ok);
    Vec2<double> z = p + Vec2<double>(ptest::gaussian(sigma), ptest::gaussian(sigma));
    const bool outlier = k > 60 && k % 10 == 0;
    if (outlier) {
      const double ang = ptest::uniform(0, 2 * M_PI);
      z = p + 20 * sigma * Vec2<double>(std::cos(ang), std::sin(ang));
    }
    const Status st = filter.update(z);
    if (k <= 60) continue;  // let the filter settle
    if (outlier) {
      ++bad;
      bad_rejected += st == Status::outlier;
    } else {
      ++good;
      good_rejected += st == Status::outlier;
    }
  }
  EXPECT_EQ(bad_rejected, bad) << name;
  EXPECT_LE(good_rejected, 0.02 * good) << name << ": " << good_rejected << " of " << good;
}

TEST(Filters, A99PercentGateRejectsOutliersAndKeepsGoodMeasurements) {
  FilterConfig<double> cfg;
  cfg.measurement_sigma = 2;
  cfg.gate = kChi2Dof2_p99;
  check_gate(Kf(ConstantVelocity<double>(5), cfg), "kf");
  check_gate(Rls(ConstantVelocity<double>(5),
                 [&] {
                   auto c = cfg;
                   c.forgetting = 0.9;
                   return c;
                 }()),
             "rls");
  check_gate(Ekf(CoordinatedTurn<double>(5, 0.2), cfg), "ekf");
  check_gate(Ukf(CoordinatedTurn<double>(5, 0.2), cfg), "ukf");
}

template <class F>
void check_rejections(F filter) {
  filter.reset(Vec2<double>(10, 10));
  filter.predict(0.1);
  filter.update(Vec2<double>(11, 10));
  const auto x = filter.state();
  const auto p = filter.covariance();
  for (const double dt : {0.0, -0.1, std::nan(""), kInf, 100.0}) {
    EXPECT_EQ(filter.predict(dt), Status::invalid_argument) << dt;
  }
  EXPECT_EQ(filter.predict(0.1, Vec2<double>(std::nan(""), 0)), Status::non_finite_input);
  EXPECT_EQ(filter.update(Vec2<double>(std::nan(""), 1)), Status::non_finite_input);
  EXPECT_EQ(filter.update(Vec2<double>(1, kInf)), Status::non_finite_input);
  EXPECT_EQ(filter.reset(Vec2<double>(kInf, 1)), Status::non_finite_input);
  EXPECT_EQ(filter.state(), x);  // untouched by every rejected call
  EXPECT_EQ(filter.covariance(), p);
  // position_ahead leaves the state untouched and is the motion model's extrapolation, written
  // here from the state in closed form rather than through the model's own propagate
  // (comparing the code with itself could not fail).
  const Vec2<double> ahead = filter.position_ahead(0.5);
  EXPECT_EQ(filter.state(), x);
  const double tau = 0.5;
  Vec2<double> expected;
  if constexpr (F::kStateDim == 4) {  // constant velocity
    expected << x(0) + tau * x(2), x(1) + tau * x(3);
  } else if constexpr (F::kStateDim == 6) {  // constant acceleration
    expected << x(0) + tau * x(2) + 0.5 * tau * tau * x(4),
        x(1) + tau * x(3) + 0.5 * tau * tau * x(5);
  } else {  // coordinated turn, eqs 3.21–3.22: u τ along the mean heading θ + ωτ/2
    expected << x(0) + x(3) * tau * std::cos(x(2) + 0.5 * x(4) * tau),
        x(1) + x(3) * tau * std::sin(x(2) + 0.5 * x(4) * tau);
  }
  EXPECT_LT((ahead - expected).norm(), 1e-12);
  EXPECT_EQ(filter.position_ahead(std::nan("")), filter.position());
}

TEST(Filters, BadDtAndNonFiniteInputAreRejectedWithoutSideEffects) {
  check_rejections(Kf());
  check_rejections(Rls());
  check_rejections(Ekf());
  check_rejections(Ukf());
  check_rejections(KalmanFilter<ConstantAcceleration<double>>());
}

template <class F>
void check_psd(F filter, double sigma, int steps, const char* name) {
  using S = typename F::Scalar;
  using Cov = typename F::Covariance;
  Vec2<double> p(100, 100);
  filter.reset(p.cast<S>());
  double worst = 0;
  for (int k = 1; k <= steps; ++k) {
    const double dt = 0.02 + 0.02 * ((k * 7919LL) % 100) / 100.0;  // variable, deterministic
    const double t = k * 0.03;
    p = Vec2<double>(100 + 50 * std::sin(0.3 * t), 100 + 50 * std::cos(0.2 * t));
    (void)filter.predict(static_cast<S>(dt));
    (void)filter.update(
        (p + Vec2<double>(ptest::gaussian(sigma), ptest::gaussian(sigma))).cast<S>());
    if (k % 1000 == 0 || k == steps) {
      const Cov c = filter.covariance();
      ASSERT_TRUE(c.allFinite()) << name << " step " << k;
      ASSERT_EQ(c, c.transpose()) << name << " step " << k;
      const auto ev = Eigen::SelfAdjointEigenSolver<Cov>(c).eigenvalues();
      worst = std::min(worst, static_cast<double>(ev.minCoeff() / ev.maxCoeff()));
    }
  }
  // PSD to rounding: no eigenvalue below −100 ε of the largest.
  const double eps = std::numeric_limits<S>::epsilon();
  EXPECT_GE(worst, -100 * eps) << name;
}

TEST(Filters, CovarianceStaysSymmetricPsdOverAMillionSteps) {
  for (const double sigma : {1.0, 1e-6}) {  // ordinary and near-zero measurement noise
    FilterConfig<double> cfg;
    cfg.measurement_sigma = sigma;
    cfg.gate = kInf;
    check_psd(Kf(ConstantVelocity<double>(50), cfg), sigma, 1000000, "kf");
    check_psd(Ekf(CoordinatedTurn<double>(50, 2), cfg), sigma, 1000000, "ekf");
    check_psd(Ukf(CoordinatedTurn<double>(50, 2), cfg), sigma, 1000000, "ukf");
    cfg.forgetting = 0.95;
    check_psd(Rls(ConstantVelocity<double>(50), cfg), sigma, 1000000, "rls");
  }
  FilterConfig<float> cf;
  cf.measurement_sigma = 1e-3f;  // near zero for float pixels
  cf.gate = std::numeric_limits<float>::infinity();
  check_psd(KalmanFilter<ConstantVelocity<float>>(ConstantVelocity<float>(50), cf), 1e-3, 1000000,
            "kf float");
  check_psd(ExtendedKalmanFilter<CoordinatedTurn<float>>(CoordinatedTurn<float>(50, 2), cf), 1e-3,
            1000000, "ekf float");
  check_psd(UnscentedKalmanFilter<CoordinatedTurn<float>>(CoordinatedTurn<float>(50, 2), cf), 1e-3,
            200000, "ukf float");
}

TEST(Filters, DivergenceFlagRaisesOnAWrongModelAndNotOnARightOne) {
  FilterConfig<double> cfg;
  cfg.measurement_sigma = 1;
  cfg.gate = kInf;
  Kf wrong(ConstantVelocity<double>(0.1), cfg);  // the thesis's a = 0.1 on a fast circle
  Kf right(ConstantVelocity<double>(0.1), cfg);
  Vec2<double> p(500, 400);
  wrong.reset(p);
  right.reset(p);
  bool wrong_flag = false, right_flag = false;
  for (int k = 1; k < 900; ++k) {
    const double t = k / 30.0;
    wrong.predict(1.0 / 30);
    right.predict(1.0 / 30);
    const Vec2<double> circle(500 + 150 * std::cos(2 * t), 400 + 150 * std::sin(2 * t));
    const Vec2<double> line(500 + 20 * t, 400 - 10 * t);
    wrong.update(circle + Vec2<double>(ptest::gaussian(1), ptest::gaussian(1)));
    right.update(line + Vec2<double>(ptest::gaussian(1), ptest::gaussian(1)));
    if (k > 60) {
      wrong_flag |= wrong.diverged();
      right_flag |= right.diverged();
    }
  }
  EXPECT_TRUE(wrong_flag);
  EXPECT_FALSE(right_flag);
}

TEST(Filters, RepeatedOutliersReinitializeTheFilter) {
  FilterConfig<double> cfg;
  cfg.measurement_sigma = 1;
  cfg.max_consecutive_outliers = 3;
  Kf kf(ConstantVelocity<double>(1), cfg);
  kf.reset(Vec2<double>(100, 100));
  for (int k = 0; k < 30; ++k) {
    kf.predict(1.0 / 30);
    kf.update(Vec2<double>(100, 100));
  }
  // The target jumps 300 px (a re-detection elsewhere): three rejections, then a restart.
  int outliers = 0;
  for (int k = 0; k < 10; ++k) {
    kf.predict(1.0 / 30);
    outliers += kf.update(Vec2<double>(400, 100)) == Status::outlier;
  }
  EXPECT_EQ(outliers, 3);
  EXPECT_EQ(kf.reinitializations(), 1);
  EXPECT_NEAR(kf.position().x(), 400, 1.0);
}

// RLS with forgetting follows a manoeuvre; without it (the thesis's eq 3.20) it does not.
TEST(RecursiveLeastSquares, ForgettingRecoversAfterAManoeuvreAndTheThesisFormDoesNot) {
  auto run = [](double forgetting) {
    FilterConfig<double> cfg;
    cfg.measurement_sigma = 2;
    cfg.gate = kInf;  // gating would restart the filter and hide the effect
    cfg.forgetting = forgetting;
    Rls rls(ConstantVelocity<double>(1), cfg);
    Vec2<double> p(200, 200), v(30, 0);
    rls.reset(p);
    for (int k = 1; k <= 30 * 13; ++k) {
      if (k == 30 * 10) v = Vec2<double>(-30, 40);  // the manoeuvre at t = 10 s
      p += v / 30.0;
      rls.predict(1.0 / 30);
      rls.update(p + Vec2<double>(ptest::gaussian(2), ptest::gaussian(2)));
    }
    return (rls.velocity() - v).norm();  // 3 s after the manoeuvre [px/s]
  };
  const double with = run(0.9), without = run(1.0);
  RecordProperty("velocity_error_forgetting_0_9", std::to_string(with));
  RecordProperty("velocity_error_forgetting_1", std::to_string(without));
  EXPECT_LT(with, 5.0);      // memory ~10 frames: recovered within a third of a second
  EXPECT_GT(without, 20.0);  // still averaging 10 s of the old velocity
}

TEST(FilterConfig, BadValuesThrowNamingTheParameter) {
  auto expect_message = [](FilterConfig<double> c, const char* needle) {
    try {
      Kf kf(ConstantVelocity<double>(), c);
      ADD_FAILURE() << "no throw for " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  FilterConfig<double> c;
  c.measurement_sigma = 0;
  expect_message(c, "measurement_sigma");
  c = {};
  c.forgetting = 1.5;
  expect_message(c, "forgetting");
  c = {};
  c.forgetting = 0;
  expect_message(c, "forgetting");
  c = {};
  c.initial_variance = std::nan("");
  expect_message(c, "initial_variance");
  c = {};
  c.gate = -1;
  expect_message(c, "gate");
  c = {};
  c.divergence_low = 10;
  expect_message(c, "divergence");
  EXPECT_THROW(ConstantVelocity<double>(-1), std::invalid_argument);
  EXPECT_THROW(CoordinatedTurn<double>(1, 0), std::invalid_argument);
}

TEST(Filters, AngleWrapsAndZeroSpeedIsWellBehaved) {
  FilterConfig<double> cfg;
  cfg.measurement_sigma = 1;
  Ekf ekf(CoordinatedTurn<double>(5, 1), cfg);
  Ukf ukf(CoordinatedTurn<double>(5, 1), cfg);
  // A target that stands still for 20 s (heading unobservable), then circles for 20 s,
  // crossing the ±π wrap many times.
  ekf.reset(Vec2<double>(300, 300));
  ukf.reset(Vec2<double>(300, 300));
  for (int k = 1; k < 1200; ++k) {
    const double t = k / 30.0;
    const Vec2<double> p =
        t < 20 ? Vec2<double>(300, 300)
               : Vec2<double>(300 + 80 * std::sin(t - 20), 300 + 80 - 80 * std::cos(t - 20));
    ekf.predict(1.0 / 30);
    ukf.predict(1.0 / 30);
    ekf.update(p + Vec2<double>(ptest::gaussian(1), ptest::gaussian(1)));
    ukf.update(p + Vec2<double>(ptest::gaussian(1), ptest::gaussian(1)));
    for (const auto* x : {&ekf.state(), &ukf.state()}) {
      ASSERT_TRUE(x->allFinite());
      ASSERT_GT((*x)(2), -M_PI - 1e-12);
      ASSERT_LE((*x)(2), M_PI + 1e-12);
    }
    if (t < 20) {
      ASSERT_LE(ekf.covariance()(2, 2), M_PI * M_PI * (1 + 1e-9));  // capped, not unbounded
    }
  }
  EXPECT_NEAR(ekf.velocity().norm(), 80.0, 8.0);  // circling at 80 px/s again
  EXPECT_NEAR(ekf.state()(4), 1.0, 0.2);          // at 1 rad/s
  EXPECT_NEAR(ukf.state()(4), 1.0, 0.2);
}

}  // namespace
