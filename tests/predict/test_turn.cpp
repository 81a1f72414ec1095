// The Cartesian coordinated turn (predict/turn.hpp): its motion against a circle written from
// its centre and radius, its Jacobian against central differences on both sides of the series
// switch, and the IMM of a straight and a turning model against synthetic ground truth (a
// straight run, then a circle) beside the IMM of two constant-velocity models, and the UKF
// over it against the UKF over the thesis's heading and speed on a still point.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "parallax/predict/feature_bank.hpp"
#include "parallax/predict/filters.hpp"
#include "parallax/predict/turn.hpp"
#include "predict_util.hpp"

namespace {

using namespace parallax::predict;
using parallax::Status;
using parallax::Vec2;
using Ct = CartesianTurn<double>;
using State = Ct::State;

FilterConfig<double> unit_noise() {
  FilterConfig<double> c;
  c.measurement_sigma = 1;
  return c;
}

TEST(CartesianTurn, PropagatesAlongTheCircleOfItsRateAndSpeed) {
  // A point at angle φ on a circle of centre (cx, cy) and radius r, moving counter-clockwise
  // at ω: its position and velocity after k steps are those of angle φ + kωΔT.
  const double cx = 40, cy = -25, r = 80, w = 1.7, phi0 = 0.4, dt = 1.0 / 30;
  auto on_circle = [&](double phi) {
    State s;
    s << cx + r * std::cos(phi), cy + r * std::sin(phi), -r * w * std::sin(phi),
        r * w * std::cos(phi), w;
    return s;
  };
  const Ct ct(1, 1);
  State s = on_circle(phi0);
  for (int k = 1; k <= 90; ++k) s = ct.propagate(s, dt);
  EXPECT_LT((s - on_circle(phi0 + 90 * w * dt)).norm(), 1e-9);
  // ω = 0 and the straight member: the straight line, and the straight member drops ω.
  State line;
  line << 3, 4, 50, -20, 0;
  const State moved = ct.propagate(line, 0.5);
  EXPECT_NEAR(moved(0), 28, 1e-12);
  EXPECT_NEAR(moved(1), -6, 1e-12);
  const Ct straight(1, 1, false);
  State turning = on_circle(phi0);
  const State st = straight.propagate(turning, dt);
  EXPECT_NEAR(st(0), turning(0) + turning(2) * dt, 1e-12);
  EXPECT_NEAR(st(3), turning(3), 1e-12);
  EXPECT_EQ(st(4), 0.0);
}

TEST(CartesianTurn, JacobianMatchesCentralDifferencesOnBothSidesOfTheSeries) {
  const double dt = 1.0 / 30;
  // ωΔT = 0, 2e-4, 9.9e-4 (series), 1.01e-3 and 0.1 (closed form), both signs.
  for (const double w : {0.0, 0.006, -0.0297, 0.0303, -3.0, 3.0}) {
    for (const bool turns : {true, false}) {
      const Ct ct(1, 1, turns);
      State x;
      x << 12, -7, 60, 35, w;
      const Ct::Covariance f = ct.jacobian(x, dt);
      for (int j = 0; j < 5; ++j) {
        const double h = 1e-6;
        State xp = x, xm = x;
        xp(j) += h;
        xm(j) -= h;
        const State d = (ct.propagate(xp, dt) - ct.propagate(xm, dt)) / (2 * h);
        for (int i = 0; i < 5; ++i)
          EXPECT_NEAR(f(i, j), d(i), 1e-6 * (1 + std::abs(d(i))))
              << "w " << w << " turns " << turns << " d" << i << "/d" << j;
      }
    }
  }
  // The series and the closed form meet at the switch: across it the motion changes by its
  // ω-derivative times the step in ω, to second order.
  State lo, hi;
  lo << 0, 0, 60, 35, 0.999e-3 / dt;
  hi << 0, 0, 60, 35, 1.001e-3 / dt;
  const Ct ct(1, 1);
  const State step = ct.propagate(hi, dt) - ct.propagate(lo, dt);
  const State first_order = ct.jacobian(lo, dt).col(4) * (hi(4) - lo(4));
  EXPECT_LT((step - first_order).norm(), 1e-12 + 1e-6 * first_order.norm());
}

/// A target that runs straight for `straight_s`, then circles at `rate` [rad/s] at the same
/// speed; measured at 30 Hz with σ = 1. Returns the rms error of the one-frame-ahead
/// position forecast over the circle part (after its first 0.5 s) and over the straight part
/// (after 1 s). A measurement may fail the gate (`outlier`): 1 in 1000 of the noise alone
/// does, and more where the circle begins.
template <class F>
void run_turn(F& filter, unsigned seed, double rate, double& circle_rms, double& straight_rms) {
  ptest::rng().seed(seed);
  const double dt = 1.0 / 30, speed = 150, straight_s = 3;
  Vec2<double> p(100, 200), v(speed, 0);
  (void)filter.reset(p);
  double sc = 0, ss = 0;
  int nc = 0, ns = 0;
  for (int k = 1; k <= 180; ++k) {
    const double t = k * dt;
    if (t > straight_s) {  // along the arc: the chord is (v + v₁) ΔT tan(a/2) / a
      const double a = rate * dt, c = std::cos(a), s = std::sin(a);
      const Vec2<double> v1(c * v.x() - s * v.y(), s * v.x() + c * v.y());
      p += (v + v1) * (dt * std::tan(a / 2) / a);
      v = v1;
    } else {
      p += v * dt;
    }
    const Vec2<double> forecast = filter.position_ahead(dt);
    if (k > 1) {
      const double e2 = (forecast - p).squaredNorm();
      if (t > straight_s + 0.5) {
        sc += e2;
        ++nc;
      } else if (t > 1 && t <= straight_s) {
        ss += e2;
        ++ns;
      }
    }
    ASSERT_EQ(filter.predict(dt), Status::ok);
    const Status st = filter.update(p + Vec2<double>(ptest::gaussian(1), ptest::gaussian(1)));
    ASSERT_TRUE(st == Status::ok || st == Status::outlier) << k;
  }
  circle_rms = std::sqrt(sc / nc);
  straight_rms = std::sqrt(ss / ns);
}

TEST(CartesianTurn, TheTurningImmFollowsACircleCloserThanTheConstantVelocityImm) {
  // Paired over 20 seeds; 17 or more wins of 20 has one-sided sign-test p = 0.0013.
  int circle_wins = 0, straight_near = 0;
  double turn_c = 0, cv_c = 0, turn_s = 0, cv_s = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    ImmFilter<Ct> turning(turning_pair(30.0, 10.0), unit_noise());
    ImmFilter<ConstantVelocity<double>> cv(manoeuvring_pair(30.0, 3000.0), unit_noise());
    double tc = 0, ts = 0, cc = 0, cs = 0;
    run_turn(turning, seed, 2.0, tc, ts);
    run_turn(cv, seed, 2.0, cc, cs);
    circle_wins += tc < cc;
    straight_near += ts < 1.25 * cs;
    turn_c += tc;
    cv_c += cc;
    turn_s += ts;
    cv_s += cs;
  }
  EXPECT_GE(circle_wins, 17);
  EXPECT_EQ(straight_near, 20);  // on the straight part within 25 % of the CV IMM, every seed
  std::printf(
      "one-frame forecast rms over 20 seeds [px]: circle: turning IMM %.2f, CV IMM %.2f; "
      "straight: %.2f, %.2f\n",
      turn_c / 20, cv_c / 20, turn_s / 20, cv_s / 20);
}

TEST(CartesianTurn, TheTurnModelHoldsTheCircleAndItsRate) {
  // At the end of the circle, over seeds 1–20: the medians of the turning model's μ and ω (a
  // single seed's last frame depends on which measurements were gated).
  std::vector<double> mu, rate, speed;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    ImmFilter<Ct> imm(turning_pair(30.0, 10.0), unit_noise());
    double c = 0, s = 0;
    run_turn(imm, seed, 2.0, c, s);
    EXPECT_NEAR(imm.probability(0) + imm.probability(1), 1.0, 1e-12);
    mu.push_back(imm.probability(1));
    rate.push_back(imm.model_state(1)(4));
    speed.push_back(imm.velocity().norm());
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return (v[9] + v[10]) / 2;
  };
  EXPECT_GT(median(mu), 0.7);           // on the circle: the turning model
  EXPECT_NEAR(median(rate), 2.0, 0.3);  // its rate, 2 rad/s
  EXPECT_NEAR(median(speed), 150, 10);  // the speed, px/s
}

TEST(CartesianTurn, RefusesBadParametersNamingThem) {
  for (const double bad : {0.0, -1.0, std::nan("")}) {
    try {
      Ct ct(bad, 1);
      ADD_FAILURE() << "accepted acceleration " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("CartesianTurn: acceleration"), std::string::npos);
    }
    try {
      Ct ct(1, bad);
      ADD_FAILURE() << "accepted turn_acceleration " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("CartesianTurn: turn_acceleration"), std::string::npos);
    }
  }
}

TEST(CartesianTurn, RunsInTheBankAndNeverGoesNonFinite) {
  using Imm = ImmFilter<Ct>;
  FeatureBank<Imm, 2> bank(turning_pair(30.0, 10.0), unit_noise());
  Eigen::Matrix<double, 2, 2> z;
  z << 0, 10, 0, 0;
  const FeatureBank<Imm, 2>::Mask all{true, true};
  for (int k = 0; k <= 10; ++k) {
    EXPECT_EQ(bank.observe(k * 0.1, z, all), Status::ok);
    z.row(0).array() += 5;  // 50 px/s
  }
  EXPECT_NEAR(bank.velocities()(0, 1), 50, 1);
  // A still point (u = 0), then coasting until lost: finite throughout.
  Imm f(turning_pair(30.0, 10.0), unit_noise());
  (void)f.reset(Vec2<double>(5, 5));
  for (int k = 0; k < 20; ++k) {
    (void)f.predict(1.0 / 30);
    (void)f.update(Vec2<double>(5, 5));
  }
  for (int k = 0; k < 2000; ++k) {
    (void)f.predict(1.0 / 30);
    ASSERT_TRUE(f.position().allFinite());
    ASSERT_TRUE(f.velocity().allFinite());
  }
  EXPECT_EQ(f.update(Vec2<double>(6, 5)), Status::ok);  // coasted out: starts again here
  EXPECT_TRUE(f.position().allFinite());
}

}  // namespace

namespace {

/// The one-frame forecast of `f` on a still point at the origin, measured at 30 Hz with
/// N(0, 0.5²) px noise per coordinate (R σ 5 px, P0 100, the parallax setting's): the rms of
/// the forecast [px] and its largest mean per coordinate (the bias) over frames 151–450.
template <class F>
void still_point(F f, unsigned seed, double& rms, double& bias) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> noise(0, 0.5);
  double sx = 0, sy = 0, sq = 0;
  int m = 0;
  for (int k = 0; k < 450; ++k) {
    if (k > 0) {
      ASSERT_EQ(f.predict(1.0 / 30), Status::ok);
    }
    ASSERT_EQ(f.update(Vec2<double>(noise(gen), noise(gen))), Status::ok);
    if (k <= 150) continue;
    const Vec2<double> p = f.position_ahead(1.0 / 30);
    sx += p.x();
    sy += p.y();
    sq += p.squaredNorm();
    ++m;
  }
  rms = std::sqrt(sq / m);
  bias = std::max(std::abs(sx / m), std::abs(sy / m));
}

}  // namespace

// A still target, the commonest case a servo meets, against its ground truth (the origin).
// Over the Cartesian velocity of CartesianTurn the UKF forecasts it as closely as the CV KF
// (rms ≤ 0.45 px, bias ≤ 0.2 px on average over 20 seeds; the noise is 0.5 px). Over the
// thesis's heading and speed (CoordinatedTurn) it does not: at rest the heading is
// unobservable, the speed's variance grows and its sigma points move the position, and the
// UKF over CartesianTurn is the closer in ≥ 17 of 20 paired seeds (one-sided sign test p =
// 0.0013). The EKF over CoordinatedTurn holds it too (≤ 0.45 px): it linearizes at the
// mean, where the speed's term vanishes. Measured: 0.34 against 1.35 px rms, the EKF 0.19 px,
// the CV KF 0.29 px (docs/estimation.md, "A still target and the heading state").
TEST(CartesianTurn, TheUnscentedFilterHoldsAStillPointWhereTheHeadingModelWanders) {
  FilterConfig<double> c;
  c.measurement_sigma = 5;
  c.initial_variance = 100;
  double cart_rms = 0, cart_bias = 0, polar_rms = 0, kf_rms = 0, ekf_rms = 0;
  int closer = 0;
  for (unsigned seed = 0; seed < 20; ++seed) {
    double r1 = 0, b1 = 0, r2 = 0, b2 = 0, r3 = 0, b3 = 0, r4 = 0, b4 = 0;
    still_point(UnscentedKalmanFilter<Ct>(Ct(50, 2.0), c), seed, r1, b1);
    still_point(UnscentedKalmanFilter<CoordinatedTurn<double>>(CoordinatedTurn<double>(50, 2.0), c),
                seed, r2, b2);
    still_point(KalmanFilter<ConstantVelocity<double>>(ConstantVelocity<double>(100), c), seed, r3,
                b3);
    still_point(ExtendedKalmanFilter<CoordinatedTurn<double>>(CoordinatedTurn<double>(50, 2.0), c),
                seed, r4, b4);
    cart_rms += r1 / 20;
    cart_bias += b1 / 20;
    polar_rms += r2 / 20;
    kf_rms += r3 / 20;
    ekf_rms += r4 / 20;
    closer += r1 < r2;
  }
  EXPECT_LE(cart_rms, 0.45);
  EXPECT_LE(cart_bias, 0.2);
  EXPECT_LE(cart_rms, 1.6 * kf_rms);
  EXPECT_GE(closer, 17);
  EXPECT_LE(ekf_rms, 0.45);
  std::printf(
      "still point, one-frame forecast rms over 20 seeds [px]: UKF CartesianTurn %.2f, "
      "UKF CoordinatedTurn %.2f, EKF CoordinatedTurn %.2f, CV KF %.2f; CartesianTurn "
      "closer in %d of 20\n",
      cart_rms, polar_rms, ekf_rms, kf_rms, closer);
}

namespace {

// The four corners of a 54 px square, one filter each, as a servo's bank holds them: still
// for 2 s, then moving together at 10 px/s along x for 1 s (a target that starts to move,
// or a slow one that turns). Noise σ `noise` px, 30 Hz. Returns the largest point-to-point
// disagreement of their forecasts two frames ahead (a frame of latency and one of horizon)
// after the start: max over frames and points of |e_i − mean_j e_j|, e the forecast error.
template <class Filter>
double start_spread(const Filter& prototype, unsigned seed, double noise) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> n(0, noise);
  const double dt = 1.0 / 30;
  const Vec2<double> corners[4] = {{-27, -27}, {27, -27}, {-27, 27}, {27, 27}};
  std::vector<Filter> f(4, prototype);
  double spread = 0;
  for (int k = 0; k < 90; ++k) {
    const double moved = k < 60 ? 0.0 : 10.0 * (k - 60) * dt;
    Vec2<double> e[4], mean = Vec2<double>::Zero();
    for (int i = 0; i < 4; ++i) {
      const Vec2<double> z = corners[i] + Vec2<double>(moved + n(gen), n(gen));
      if (k > 0) {
        EXPECT_EQ(f[i].predict(dt), Status::ok);
      }
      EXPECT_EQ(f[i].update(z), Status::ok);
      e[i] = f[i].position_ahead(2 * dt) - corners[i] -
             Vec2<double>(k < 58 ? 0.0 : 10.0 * (k + 2 - 60) * dt, 0);
      mean += e[i] / 4;
    }
    if (k < 60) continue;
    for (const auto& ei : e) spread = std::max(spread, (ei - mean).norm());
  }
  return spread;
}

}  // namespace

// Why the thesis's coordinated-turn EKF swings the arm (docs/catching.md, failure class 10):
// one target's points, moving together, get forecasts that disagree. While the target is
// still, each point's heading is unobservable and the noise sets it, differently in each
// filter. When the target starts to move (or turns), a point whose heading lies along the new
// motion follows by its speed alone, and one whose heading lies across must turn it first,
// which the model does slowly. Over the Cartesian velocity of CartesianTurn every filter
// follows alike. Same σ_a and σ_α, the parallax setting's (50 px/s², 2 rad/s²) and the
// default's (1000 px/s², 10 rad/s²); noise 0.05 px, R σ 5 px; 20 seeds.
TEST(CartesianTurn, ThePointsOfOneTargetAgreeWhereTheHeadingModelSplitsThem) {
  FilterConfig<double> c;
  c.measurement_sigma = 5;
  c.initial_variance = 100;
  const double sigmas[2][2] = {{50, 2.0}, {1000, 10}};
  for (const auto& s : sigmas) {
    std::vector<double> heading, cartesian;
    int larger = 0;
    for (unsigned seed = 0; seed < 20; ++seed) {
      heading.push_back(start_spread(
          ExtendedKalmanFilter<CoordinatedTurn<double>>(CoordinatedTurn<double>(s[0], s[1]), c),
          seed, 0.05));
      cartesian.push_back(start_spread(ExtendedKalmanFilter<Ct>(Ct(s[0], s[1]), c), seed, 0.05));
      larger += heading.back() > cartesian.back();
    }
    std::sort(heading.begin(), heading.end());
    std::sort(cartesian.begin(), cartesian.end());
    const double h50 = (heading[9] + heading[10]) / 2, c50 = (cartesian[9] + cartesian[10]) / 2;
    std::printf(
        "sigma %g px/s^2, %g rad/s^2: point-to-point spread after the start, median [max] over "
        "20 seeds: heading EKF %.3f [%.3f] px, Cartesian EKF %.3f [%.3f] px; heading larger in "
        "%d of 20\n",
        s[0], s[1], h50, heading.back(), c50, cartesian.back(), larger);
    EXPECT_GE(larger, 18);  // one-sided sign test p = 2.0e-4
    EXPECT_GE(h50, 5 * c50);
    EXPECT_LE(cartesian.back(), 0.3);
  }
}

// The turning IMM held in its turning model (a straight sojourn of 1 ms, a turning one of
// 1000 s): parallax_catch's case for a filter of the turning CartesianTurn alone
// (`--predictors imm_turn --imm-quiet-sojourn 0.001 --imm-manoeuvre-sojourn 1000`,
// docs/catching.md, failure class 10). On the same measurements as one EKF over the turning
// model (still for 1 s, then abrupt turns at 30 px/s, noise 0.5 px, 30 Hz), the turning
// model's probability stays above 0.9999 from the third frame on (the first two start the
// track at the prior), and the forecasts two frames ahead stay within 1 px of the EKF's
// (measured: 0.41 px at most). Close, not equal.
TEST(CartesianTurn, TheImmCanBeHeldInItsTurningModel) {
  FilterConfig<double> c;
  c.measurement_sigma = 5;
  c.initial_variance = 100;
  ModelPair<Ct> pair = turning_pair(50.0, 2.0);
  pair.first_sojourn = 0.001;
  pair.second_sojourn = 1000;
  ImmFilter<Ct> imm(pair, c);
  ExtendedKalmanFilter<Ct> ekf(Ct(50.0, 2.0, true), c);
  std::mt19937 gen(7);
  std::normal_distribution<double> n(0, 0.5);
  const double dt = 1.0 / 30;
  Vec2<double> p = Vec2<double>::Zero(), v(30, 0);
  double worst = 0, least_turning = 1;
  for (int k = 0; k < 300; ++k) {
    if (k >= 30) p += v * dt;
    if (k % 40 == 39) v = Eigen::Rotation2Dd(k % 80 == 39 ? 1.4 : -2.1) * v;  // abrupt turns
    const Vec2<double> z = p + Vec2<double>(n(gen), n(gen));
    if (k > 0) {
      ASSERT_EQ(imm.predict(dt), Status::ok);
      ASSERT_EQ(ekf.predict(dt), Status::ok);
    }
    ASSERT_EQ(imm.update(z), Status::ok);
    ASSERT_EQ(ekf.update(z), Status::ok);
    if (k >= 2) least_turning = std::min(least_turning, imm.probability(1));
    worst = std::max(worst, (imm.position_ahead(2 * dt) - ekf.position_ahead(2 * dt)).norm());
  }
  std::printf(
      "IMM held in its turning model: least turning probability %.6f; largest forecast "
      "difference from the turning EKF %.3f px\n",
      least_turning, worst);
  EXPECT_GE(least_turning, 0.9999);
  EXPECT_LE(worst, 1.0);
}
