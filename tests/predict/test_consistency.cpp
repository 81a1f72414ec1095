// Consistency: with the model that generated the data, each filter's average normalized
// estimation error squared (NEES) over 100 Monte-Carlo runs lies in its 95 % χ² band.
#include "parallax/predict/ekf.hpp"
#include "parallax/predict/kalman.hpp"
#include "parallax/predict/ukf.hpp"
#include "predict_util.hpp"

namespace {

using namespace parallax::predict;

constexpr int kRuns = 100;

/// Per-step average NEES over the runs, and the band it should fall in.
struct NeesResult {
  std::vector<double> anees;  // one per step
  double lo, hi;
  double fraction_in_band(int skip) const {
    int in = 0, n = 0;
    for (std::size_t k = skip; k < anees.size(); ++k, ++n) in += anees[k] >= lo && anees[k] <= hi;
    return static_cast<double>(in) / n;
  }
  double time_average(int skip) const {
    double s = 0;
    for (std::size_t k = skip; k < anees.size(); ++k) s += anees[k];
    return s / static_cast<double>(anees.size() - skip);
  }
};

NeesResult band(int n, int steps) {
  NeesResult r;
  r.anees.assign(steps, 0.0);
  r.lo = ptest::chi2_quantile(n * kRuns, -ptest::kZ975) / kRuns;
  r.hi = ptest::chi2_quantile(n * kRuns, ptest::kZ975) / kRuns;
  return r;
}

void expect_consistent(const NeesResult& r, const char* what) {
  // Per step, ~95 % of the averages should fall in the band (85 % allows the band's own
  // sampling noise over 150 correlated steps); the time average must be inside it.
  EXPECT_GE(r.fraction_in_band(10), 0.85) << what;
  EXPECT_GE(r.time_average(10), r.lo) << what;
  EXPECT_LE(r.time_average(10), r.hi) << what;
}

NeesResult constant_velocity_nees(NoiseForm form, double filter_a = 20) {
  const double a = 20, sigma = 2;  // truth [px/s²], [px]
  const int steps = 150;
  FilterConfig<double> cfg;
  cfg.measurement_sigma = sigma;
  cfg.gate = std::numeric_limits<double>::infinity();
  NeesResult r = band(4, steps);
  for (int run = 0; run < kRuns; ++run) {
    KalmanFilter<ConstantVelocity<double>> kf(ConstantVelocity<double>(filter_a, form), cfg);
    Eigen::Vector4d x(512, 512, ptest::uniform(-50, 50), ptest::uniform(-50, 50));
    const Eigen::Vector4d p0(25, 25, 100, 100);
    const Eigen::Matrix4d P0 = p0.asDiagonal();
    kf.reset(Eigen::Vector4d(x + ptest::sample<4>(P0)), P0);
    for (int k = 0; k < steps; ++k) {
      const double dt = ptest::uniform(0.02, 0.05);  // variable frame interval
      // Truth: piecewise-constant white acceleration per axis (the full form's model).
      for (int ax = 0; ax < 2; ++ax) {
        const double w = ptest::gaussian(a);
        x(ax) += x(2 + ax) * dt + 0.5 * dt * dt * w;
        x(2 + ax) += dt * w;
      }
      EXPECT_EQ(kf.predict(dt), parallax::Status::ok);
      const Eigen::Vector2d z =
          x.head<2>() + Eigen::Vector2d(ptest::gaussian(sigma), ptest::gaussian(sigma));
      EXPECT_EQ(kf.update(z), parallax::Status::ok);
      const Eigen::Vector4d e = kf.state() - x;
      r.anees[k] += e.dot(kf.covariance().ldlt().solve(e)) / kRuns;
    }
  }
  return r;
}

TEST(Consistency, KalmanConstantVelocityOnConstantVelocityTruth) {
  expect_consistent(constant_velocity_nees(NoiseForm::full), "KF/CV full Q");
}

// The check has the power to see a wrong model: a filter told a quarter of the truth's
// acceleration is over-confident, and its NEES leaves the band.
TEST(Consistency, AnUnderModelledFilterIsCaught) {
  const NeesResult r = constant_velocity_nees(NoiseForm::full, 5.0);
  EXPECT_GT(r.time_average(10), r.hi);
  EXPECT_LT(r.fraction_in_band(10), 0.5);
}

TEST(Consistency, KalmanConstantAccelerationOnConstantAccelerationTruth) {
  const double j = 200, sigma = 2;
  const int steps = 150;
  FilterConfig<double> cfg;
  cfg.measurement_sigma = sigma;
  cfg.gate = std::numeric_limits<double>::infinity();
  NeesResult r = band(6, steps);
  for (int run = 0; run < kRuns; ++run) {
    KalmanFilter<ConstantAcceleration<double>> kf(ConstantAcceleration<double>(j), cfg);
    Eigen::Matrix<double, 6, 1> x;
    x << 512, 512, 30, -20, 5, 5;
    Eigen::Matrix<double, 6, 1> p0;
    p0 << 25, 25, 100, 100, 100, 100;
    const Eigen::Matrix<double, 6, 6> P0 = p0.asDiagonal();
    kf.reset(Eigen::Matrix<double, 6, 1>(x + ptest::sample<6>(P0)), P0);
    for (int k = 0; k < steps; ++k) {
      const double dt = 1.0 / 30;
      for (int ax = 0; ax < 2; ++ax) {
        const double w = ptest::gaussian(j);
        x(ax) += x(2 + ax) * dt + 0.5 * dt * dt * x(4 + ax) + dt * dt * dt / 6 * w;
        x(2 + ax) += x(4 + ax) * dt + 0.5 * dt * dt * w;
        x(4 + ax) += dt * w;
      }
      ASSERT_EQ(kf.predict(dt), parallax::Status::ok);
      kf.update(Eigen::Vector2d(x.head<2>() +
                                Eigen::Vector2d(ptest::gaussian(sigma), ptest::gaussian(sigma))));
      const Eigen::Matrix<double, 6, 1> e = kf.state() - x;
      r.anees[k] += e.dot(kf.covariance().ldlt().solve(e)) / kRuns;
    }
  }
  expect_consistent(r, "KF/CA");
}

template <class F>
NeesResult coordinated_turn_nees() {
  const double sigma = 2;
  const int steps = 150;
  const CoordinatedTurn<double> model(20.0, 0.5);
  FilterConfig<double> cfg;
  cfg.measurement_sigma = sigma;
  cfg.gate = std::numeric_limits<double>::infinity();
  NeesResult r = band(5, steps);
  for (int run = 0; run < kRuns; ++run) {
    F filter(model, cfg);
    Eigen::Matrix<double, 5, 1> x;
    x << 512, 512, ptest::uniform(-M_PI, M_PI), 80, ptest::uniform(-0.8, 0.8);
    Eigen::Matrix<double, 5, 1> p0;
    p0 << 4, 4, 0.01, 4, 0.01;
    const Eigen::Matrix<double, 5, 5> P0 = p0.asDiagonal();
    filter.reset(Eigen::Matrix<double, 5, 1>(x + ptest::sample<5>(P0)), P0);
    for (int k = 0; k < steps; ++k) {
      const double dt = 1.0 / 30;
      // Truth: x' = f(x) + Γ(x) w with w ~ N(0, diag(σ_a², σ_α²)) (the model's own noise).
      const double phi = x(2) + x(4) * dt / 2;
      const double wa = ptest::gaussian(model.sigma_a), wal = ptest::gaussian(model.sigma_alpha);
      const double x0 = x(0) + x(3) * dt * std::cos(phi), y0 = x(1) + x(3) * dt * std::sin(phi);
      x(0) = x0 + dt * dt / 2 * std::cos(phi) * wa;
      x(1) = y0 + dt * dt / 2 * std::sin(phi) * wa;
      x(2) = x(2) + x(4) * dt + dt * dt / 2 * wal;
      x(3) += dt * wa;
      x(4) += dt * wal;
      EXPECT_EQ(filter.predict(dt), parallax::Status::ok);
      filter.update(Eigen::Vector2d(
          x.head<2>() + Eigen::Vector2d(ptest::gaussian(sigma), ptest::gaussian(sigma))));
      const Eigen::Matrix<double, 5, 1> e = CoordinatedTurn<double>::difference(filter.state(), x);
      r.anees[k] += e.dot(filter.covariance().ldlt().solve(e)) / kRuns;
    }
  }
  return r;
}

TEST(Consistency, ExtendedKalmanCoordinatedTurnOnCoordinatedTurnTruth) {
  expect_consistent(coordinated_turn_nees<ExtendedKalmanFilter<CoordinatedTurn<double>>>(),
                    "EKF/CT");
}

TEST(Consistency, UnscentedKalmanCoordinatedTurnOnCoordinatedTurnTruth) {
  expect_consistent(coordinated_turn_nees<UnscentedKalmanFilter<CoordinatedTurn<double>>>(),
                    "UKF/CT");
}

}  // namespace
