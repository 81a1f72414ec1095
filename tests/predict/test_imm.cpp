// The interacting multiple model filter (predict/imm.hpp): one cycle against the textbook
// equations written here with dynamic matrices, the identity with the KF when both models are
// the same, the manoeuvre it exists for against synthetic ground truth, and bad input.
#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <limits>

#include "parallax/predict/feature_bank.hpp"
#include "parallax/predict/imm.hpp"
#include "predict_util.hpp"

namespace {

using namespace parallax::predict;
using parallax::Status;
using parallax::Vec2;
using Cv = ConstantVelocity<double>;
using Imm = ImmFilter<Cv>;
using Kf = KalmanFilter<Cv>;

FilterConfig<double> unit_noise() {
  FilterConfig<double> c;
  c.measurement_sigma = 1;
  return c;
}

// F and the full white-acceleration Q of the CV model, written from their definitions.
Eigen::MatrixXd cv_f(double dt) {
  Eigen::MatrixXd f = Eigen::MatrixXd::Identity(4, 4);
  f(0, 2) = f(1, 3) = dt;
  return f;
}
Eigen::MatrixXd cv_q(double a, double dt) {
  Eigen::MatrixXd g(4, 2);
  g << dt * dt / 2, 0, 0, dt * dt / 2, dt, 0, 0, dt;
  return a * a * g * g.transpose();  // Q = Γ σ² Γᵀ, Γ the acceleration's effect over dt
}

TEST(Imm, OneCycleIsTheTextbookCycle) {
  const double quiet = 20, manoeuvre = 3000;
  ModelPair<Cv> pair = manoeuvring_pair(quiet, manoeuvre);
  pair.first_sojourn = 1.5;
  pair.second_sojourn = 0.25;
  Imm imm(pair, unit_noise());
  // Bring the two models apart: a steady motion, then a turn.
  Vec2<double> z(100, 200);
  imm.reset(z);
  for (int k = 1; k <= 12; ++k) {
    const double dt = 0.03 + 0.002 * (k % 3);
    const Vec2<double> vel = k < 9 ? Vec2<double>(80, -40) : Vec2<double>(-60, 90);
    z += vel * dt + Vec2<double>(ptest::gaussian(1), ptest::gaussian(1));
    ASSERT_EQ(imm.predict(dt, Vec2<double>(5, -3)), Status::ok);
    ASSERT_EQ(imm.update(z), Status::ok);
  }
  ASSERT_GT(imm.probability(1), 0.05);
  ASSERT_GT(imm.probability(0), 0.05);
  ASSERT_GT((imm.model_state(0) - imm.model_state(1)).norm(), 1.0);

  // The next cycle, by Bar-Shalom, Li and Kirubarajan §11.6.6, in dynamic matrices.
  std::array<Eigen::VectorXd, 2> x{imm.model_state(0), imm.model_state(1)};
  std::array<Eigen::MatrixXd, 2> p{imm.model_covariance(0), imm.model_covariance(1)};
  const Eigen::Vector2d mu(imm.probability(0), imm.probability(1));
  const double dt = 0.033;
  const Eigen::Vector2d ego(-7, 4);
  const Vec2<double> zn = z + Vec2<double>(-2.0, 3.0);
  Eigen::Matrix2d pi;
  const double l0 = 1 - std::exp(-dt / 1.5), l1 = 1 - std::exp(-dt / 0.25);
  pi << 1 - l0, l0, l1, 1 - l1;
  const Eigen::Vector2d c = pi.transpose() * mu;
  const double sigma[2] = {quiet, manoeuvre};
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(2, 4);
  h(0, 0) = h(1, 1) = 1;
  const Eigen::Matrix2d r = Eigen::Matrix2d::Identity();
  std::array<Eigen::VectorXd, 2> xu;
  std::array<Eigen::MatrixXd, 2> pu;
  Eigen::Vector2d like;
  for (int j = 0; j < 2; ++j) {
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(4);
    for (int i = 0; i < 2; ++i) x0 += pi(i, j) * mu(i) / c(j) * x[i];
    Eigen::MatrixXd p0 = Eigen::MatrixXd::Zero(4, 4);
    for (int i = 0; i < 2; ++i)
      p0 += pi(i, j) * mu(i) / c(j) * (p[i] + (x[i] - x0) * (x[i] - x0).transpose());
    Eigen::VectorXd xp = cv_f(dt) * x0;
    xp.head(2) += ego * dt;
    const Eigen::MatrixXd pp = cv_f(dt) * p0 * cv_f(dt).transpose() + cv_q(sigma[j], dt);
    const Eigen::Vector2d nu = Eigen::Vector2d(zn) - h * xp;
    const Eigen::Matrix2d s = h * pp * h.transpose() + r;
    const Eigen::MatrixXd k = pp * h.transpose() * s.inverse();
    xu[j] = xp + k * nu;
    pu[j] = (Eigen::MatrixXd::Identity(4, 4) - k * h) * pp;
    like(j) = std::exp(-0.5 * nu.dot(s.inverse() * nu)) / (2 * M_PI * std::sqrt(s.determinant()));
  }
  const Eigen::Vector2d mu_new = c.cwiseProduct(like) / c.dot(like);

  ASSERT_EQ(imm.predict(dt, Vec2<double>(ego)), Status::ok);
  EXPECT_NEAR(imm.probability(1), c(1) / c.sum(), 1e-12);  // the predicted mode probability
  ASSERT_EQ(imm.update(zn), Status::ok);
  for (int j = 0; j < 2; ++j) {
    EXPECT_LT((Eigen::VectorXd(imm.model_state(j)) - xu[j]).cwiseAbs().maxCoeff(), 1e-9) << j;
    EXPECT_LT((Eigen::MatrixXd(imm.model_covariance(j)) - pu[j]).cwiseAbs().maxCoeff(),
              1e-9 * pu[j].cwiseAbs().maxCoeff())
        << j;
  }
  EXPECT_NEAR(imm.probability(0), mu_new(0), 1e-12);
  EXPECT_NEAR(imm.probability(1), mu_new(1), 1e-12);
  const Eigen::Vector2d pos = mu_new(0) * xu[0].head(2) + mu_new(1) * xu[1].head(2);
  const Eigen::Vector2d vel = mu_new(0) * xu[0].segment(2, 2) + mu_new(1) * xu[1].segment(2, 2);
  EXPECT_LT((Eigen::Vector2d(imm.position()) - pos).norm(), 1e-9);
  EXPECT_LT((Eigen::Vector2d(imm.velocity()) - vel).norm(), 1e-9);
  // Ahead: each model's forecast, weighted.
  const double tau = 0.05;
  const Eigen::Vector2d ahead =
      mu_new(0) * (cv_f(tau) * xu[0]).head(2) + mu_new(1) * (cv_f(tau) * xu[1]).head(2) + ego * tau;
  EXPECT_LT((Eigen::Vector2d(imm.position_ahead(tau, Vec2<double>(ego))) - ahead).norm(), 1e-9);
}

TEST(Imm, TwoEqualModelsAreTheKalmanFilter) {
  // Mixing two equal Gaussians gives the same Gaussian: the IMM must then be the KF, to
  // rounding, whatever its chain does; the chain alone moves μ to its stationary point.
  ModelPair<Cv> pair = manoeuvring_pair(300.0, 300.0);
  pair.first_sojourn = 0.8;
  pair.second_sojourn = 0.2;
  Imm imm(pair, unit_noise());
  Kf kf(Cv(300), unit_noise());
  Vec2<double> z(320, 240), v(50, 20);
  imm.reset(z);
  kf.reset(z);
  const double dt = 1.0 / 30;
  for (int k = 0; k < 300; ++k) {
    if (k % 50 == 25 && k < 200)
      v = Vec2<double>(ptest::uniform(-300, 300), ptest::uniform(-300, 300));
    z += v * dt + Vec2<double>(ptest::gaussian(1), ptest::gaussian(1));
    const Vec2<double> ego(ptest::uniform(-20, 20), ptest::uniform(-20, 20));
    ASSERT_EQ(imm.predict(dt, ego), kf.predict(dt, ego));
    ASSERT_EQ(imm.update(z), kf.update(z));
    ASSERT_LT((imm.position() - kf.position()).norm(), 1e-9) << k;
    ASSERT_LT((imm.velocity() - kf.velocity()).norm(), 1e-9) << k;
    ASSERT_LT((imm.covariance() - kf.covariance()).cwiseAbs().maxCoeff(), 1e-9) << k;
    ASSERT_LT((imm.position_ahead(0.07, ego) - kf.position_ahead(0.07, ego)).norm(), 1e-9);
    ASSERT_NEAR(imm.nis(), kf.nis(), 1e-9);
  }
  // Stationary point of the two-state chain with leaving probabilities p, q per step.
  const double p = 1 - std::exp(-dt / 0.8), q = 1 - std::exp(-dt / 0.2);
  EXPECT_NEAR(imm.probability(0), q / (p + q), 1e-9);
}

// A point on a line at 150 px/s that reverses every 1.5 s (a target bouncing between two
// walls), seen at 30 Hz with 1 px noise. Truth written here, not by the filter's model.
struct Bounce {
  double t = 0, x = 300, v = 150;
  void step(double dt) {
    const double next = std::floor((t + dt) / 1.5), now = std::floor(t / 1.5);
    if (next != now) v = -v;
    x += v * dt;
    t += dt;
  }
};

template <class F>
void run_bounce(F& f, unsigned seed, double& velocity_rms, double& ahead_rms) {
  ptest::rng().seed(seed);
  Bounce b;
  const double dt = 1.0 / 30, tau = 2 * dt;  // one frame of latency and one to the next frame
  f.reset(Vec2<double>(b.x, 200));
  double sv = 0, sa = 0;
  int n = 0;
  std::array<double, 2> pending{};  // the forecast made two frames ago, and one frame ago
  for (int k = 1; k <= 300; ++k) {
    b.step(dt);
    const Vec2<double> z(b.x + ptest::gaussian(1), 200 + ptest::gaussian(1));
    (void)f.predict(dt);
    (void)f.update(z);
    if (k > 30) {
      sv += std::pow(f.velocity().x() - b.v, 2);
      if (k > 32) sa += std::pow(pending[0] - b.x, 2);
      ++n;
    }
    pending[0] = pending[1];
    pending[1] = f.position_ahead(tau).x();
  }
  velocity_rms = std::sqrt(sv / n);
  ahead_rms = std::sqrt(sa / (n - 2));
}

TEST(Imm, FollowsAReversalSoonerThanTheQuietKfAndIsSmootherThanTheManoeuvringKf) {
  // Over 20 seeds, paired: the IMM of the two CV models against each model alone. The claim
  // tested is one-sided; 17 or more wins of 20 has sign-test p = 0.0013.
  int beats_quiet_v = 0, beats_quiet_a = 0, beats_manoeuvre_v = 0, beats_manoeuvre_a = 0;
  double imm_v_sum = 0, quiet_v_sum = 0, man_v_sum = 0, between_v_sum = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    Imm imm(manoeuvring_pair(30.0, 10000.0), unit_noise());
    Kf quiet(Cv(30), unit_noise()), manoeuvre(Cv(10000), unit_noise());
    double iv, ia, qv, qa, mv, ma;
    run_bounce(imm, seed, iv, ia);
    run_bounce(quiet, seed, qv, qa);
    run_bounce(manoeuvre, seed, mv, ma);
    Kf between(Cv(3000), unit_noise());  // a single KF tuned between the two: a reference
    double bv, ba;
    run_bounce(between, seed, bv, ba);
    between_v_sum += bv;
    beats_quiet_v += iv < qv;
    beats_quiet_a += ia < qa;
    beats_manoeuvre_v += iv < mv;
    beats_manoeuvre_a += ia < ma;
    imm_v_sum += iv;
    quiet_v_sum += qv;
    man_v_sum += mv;
  }
  EXPECT_GE(beats_quiet_v, 17);
  EXPECT_GE(beats_quiet_a, 17);
  EXPECT_GE(beats_manoeuvre_v, 17);
  EXPECT_GE(beats_manoeuvre_a, 17);
  std::printf(
      "mean velocity rms over 20 seeds [px/s]: IMM %.1f, quiet KF %.1f, manoeuvring KF %.1f; "
      "a KF at 3000 px/s^2 %.1f\n",
      imm_v_sum / 20, quiet_v_sum / 20, man_v_sum / 20, between_v_sum / 20);
}

TEST(Imm, TheManoeuvringModelTakesOverAtAReversalAndHandsBackAfter) {
  Imm imm(manoeuvring_pair(30.0, 10000.0), unit_noise());
  ptest::rng().seed(7);
  Bounce b;
  const double dt = 1.0 / 30;
  imm.reset(Vec2<double>(b.x, 200));
  double before = 0, peak = 0, settled = 1;
  for (int k = 1; k <= 60; ++k) {  // the reversal is at t = 1.5 s, frame 45
    b.step(dt);
    ASSERT_EQ(imm.predict(dt), Status::ok);
    ASSERT_EQ(imm.update(Vec2<double>(b.x + ptest::gaussian(1), 200 + ptest::gaussian(1))),
              Status::ok);
    if (k == 44) before = imm.probability(1);
    if (k >= 45 && k <= 48) peak = std::max(peak, imm.probability(1));
  }
  for (int k = 61; k <= 80; ++k) {
    b.step(dt);
    (void)imm.predict(dt);
    (void)imm.update(Vec2<double>(b.x + ptest::gaussian(1), 200 + ptest::gaussian(1)));
    settled = imm.probability(1);
  }
  EXPECT_LT(before, 0.2);  // steady motion: the quiet model holds
  EXPECT_GT(peak, 0.5);    // within three frames of the reversal
  EXPECT_LT(settled, 0.2);
  EXPECT_NEAR(imm.probability(0) + imm.probability(1), 1.0, 1e-12);
}

TEST(Imm, RefusesBadParametersNamingThem) {
  auto message = [](ModelPair<Cv> m) -> std::string {
    try {
      Imm f(m);
      (void)f;
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  ModelPair<Cv> m;
  m.first_sojourn = 0;
  EXPECT_NE(message(m).find("first_sojourn"), std::string::npos);
  m = ModelPair<Cv>();
  m.second_sojourn = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(m).find("second_sojourn"), std::string::npos);
  for (double prior : {0.0, 1.0, -0.1}) {
    m = ModelPair<Cv>();
    m.second_prior = prior;
    EXPECT_NE(message(m).find("second_prior"), std::string::npos) << prior;
  }
  FilterConfig<double> c;
  c.measurement_sigma = -1;
  EXPECT_THROW(Imm(ModelPair<Cv>(), c), std::invalid_argument);
  EXPECT_THROW(manoeuvring_pair(0.0, 10.0), std::invalid_argument);
}

TEST(Imm, BadInputIsRefusedAndLeavesTheStateAsItWas) {
  Imm f(manoeuvring_pair(30.0, 10000.0), unit_noise());
  f.reset(Vec2<double>(10, 10));
  ASSERT_EQ(f.predict(0.03), Status::ok);
  ASSERT_EQ(f.update(Vec2<double>(11, 10)), Status::ok);
  ASSERT_EQ(f.predict(0.03), Status::ok);
  ASSERT_EQ(f.update(Vec2<double>(12, 10)), Status::ok);
  const auto x0 = f.model_state(0), x1 = f.model_state(1);
  const double mu = f.probability(1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(f.predict(0), Status::invalid_argument);
  EXPECT_EQ(f.predict(-0.1), Status::invalid_argument);
  EXPECT_EQ(f.predict(nan), Status::invalid_argument);
  EXPECT_EQ(f.predict(100), Status::invalid_argument);
  EXPECT_EQ(f.predict(0.03, Vec2<double>(inf, 0)), Status::non_finite_input);
  EXPECT_EQ(f.update(Vec2<double>(nan, 0)), Status::non_finite_input);
  EXPECT_EQ(f.update(Vec2<double>(1e300, -1e300)), Status::outlier);  // NIS overflows
  EXPECT_EQ(f.update(Vec2<double>(5000, 10)), Status::outlier);
  EXPECT_EQ(f.model_state(0), x0);
  EXPECT_EQ(f.model_state(1), x1);
  EXPECT_EQ(f.probability(1), mu);
  EXPECT_EQ(f.reset(Vec2<double>(nan, 1)), Status::non_finite_input);
  // Five outliers in a row re-initialize at the last of them.
  for (int k = 0; k < 3; ++k) EXPECT_EQ(f.update(Vec2<double>(5000, 10)), Status::outlier);
  EXPECT_EQ(f.reinitializations(), 1);
  EXPECT_TRUE(f.initializing());
  EXPECT_EQ(f.position(), Vec2<double>(5000, 10));
}

TEST(Imm, CoastsUntilLostThenRestartsAndNeverGoesNonFinite) {
  FilterConfig<double> c = unit_noise();
  c.max_variance = 1e6;
  Imm f(manoeuvring_pair(30.0, 10000.0), c);
  f.reset(Vec2<double>(0, 0));
  (void)f.predict(0.03);
  (void)f.update(Vec2<double>(1, 1));
  Status s = Status::ok;
  int steps = 0;
  while (s == Status::ok && steps < 100000) {
    s = f.predict(0.1);
    ++steps;
    ASSERT_TRUE(parallax::all_finite(f.position()) && parallax::all_finite(f.velocity()));
  }
  EXPECT_EQ(s, Status::stale_input);
  EXPECT_TRUE(f.coasted_out());
  EXPECT_EQ(f.predict(0.1), Status::stale_input);
  EXPECT_EQ(f.update(Vec2<double>(3, 4)), Status::ok);  // starts again there
  EXPECT_FALSE(f.coasted_out());
  EXPECT_EQ(f.position(), Vec2<double>(3, 4));
  // Hostile but finite input: huge steps and jumps never give a non-finite output.
  ptest::rng().seed(11);
  for (int k = 0; k < 2000; ++k) {
    const double dt = std::pow(10.0, ptest::uniform(-4, 1));
    (void)f.predict(dt, Vec2<double>(ptest::uniform(-1e6, 1e6), 0));
    (void)f.update(Vec2<double>(std::pow(10.0, ptest::uniform(-3, 150)), ptest::uniform(-1, 1)));
    ASSERT_TRUE(parallax::all_finite(f.position())) << k;
    ASSERT_TRUE(parallax::all_finite(f.velocity())) << k;
    ASSERT_TRUE(parallax::all_finite(f.position_ahead(0.1))) << k;
    ASSERT_NEAR(f.probability(0) + f.probability(1), 1.0, 1e-9) << k;
  }
}

TEST(Imm, RunsInFloatAndInTheBank) {
  ImmFilter<ConstantVelocity<float>> f(manoeuvring_pair(30.0f, 3000.0f));
  f.reset(Vec2<float>(1, 2));
  EXPECT_EQ(f.predict(0.03f), Status::ok);
  EXPECT_EQ(f.update(Vec2<float>(2, 2)), Status::ok);
  EXPECT_NEAR(f.velocity().x(), 1 / 0.03f, 1e-2f);
  FeatureBank<Imm, 3> bank(manoeuvring_pair(30.0, 10000.0), unit_noise());
  Eigen::Matrix<double, 2, 3> z;
  z << 0, 10, 20, 0, 0, 0;
  const FeatureBank<Imm, 3>::Mask all{true, true, true};
  for (int k = 0; k <= 10; ++k) {
    EXPECT_EQ(bank.observe(k * 0.1, z, all), Status::ok);
    z.row(0).array() += 5;  // 50 px/s
  }
  EXPECT_NEAR(bank.velocities()(0, 1), 50, 1);
  EXPECT_NEAR(bank.positions_at(1.1)(0, 2), 20 + 55, 1);
}

}  // namespace
