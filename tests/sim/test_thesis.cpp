// Thesis §4.2 on the closed-loop simulator: the pose fit behind the scenarios, the one grasp
// pose, the two settings, and every claim docs/results.md makes about orderings, asserted over
// seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>

#include "thesis/experiments.hpp"

namespace {

using namespace parallax;
using namespace parallax::sim;
using namespace parallax::thesis;

CameraModel demo_camera() {  // the demo's default camera: 1 px noise, quantized, 30 Hz
  CameraModel cam;
  cam.noise_px = 1.0;
  cam.quantize = true;
  return cam;
}

TEST(ThesisScenarios, FitPoseRecoversAKnownPoseFromItsPixels) {
  const CameraModel cam;
  const Points<double, 4> pts = square_target(0.05);
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 200; ++k) {
    Pose<double> truth = Pose<double>::Identity();
    truth.linear() = so3_exp(Vec3<double>(0.4 * u(gen), 0.4 * u(gen), 0.6 * u(gen)));
    truth.translation() = Vec3<double>(0.02 * u(gen), 0.02 * u(gen), 0.12 + 0.05 * u(gen));
    Eigen::Matrix<double, 2, 4> px;
    for (int i = 0; i < 4; ++i) {
      const Vec3<double> p = truth * Vec3<double>(pts.col(i));
      px.col(i) = cam.camera.to_pixel(Vec2<double>(p.head<2>() / p.z()));
    }
    Pose<double> guess = Pose<double>::Identity();
    guess.translation() = Vec3<double>(0, 0, 0.15);
    const PoseFit fit = fit_pose<4>(cam.camera, pts, px, guess);
    ASSERT_EQ(fit.status, Status::ok) << k;
    // Gauss–Newton converges quadratically; 1e-9 m / rad is far above double round-off.
    EXPECT_LT((fit.camera_T_target.translation() - truth.translation()).norm(), 1e-9) << k;
    EXPECT_LT((fit.camera_T_target.linear() - truth.linear()).norm(), 1e-9) << k;
  }
}

// A fact about the thesis's data: its three pixel sets are views of one square (residual well
// under the 0.5 px of integer rounding), so the poses of the scenarios are determined.
TEST(ThesisScenarios, TheThesisPixelsAreViewsOfASquare) {
  const CameraModel cam;
  const Points<double, 4> pts = square_target(0.05);
  Pose<double> guess = Pose<double>::Identity();
  guess.translation() = Vec3<double>(0, 0, 0.15);
  for (const auto& px :
       {ThesisPixels::initial(), ThesisPixels::fixed_desired(), ThesisPixels::grasp_desired()}) {
    const PoseFit fit = fit_pose<4>(cam.camera, pts, px, guess);
    EXPECT_EQ(fit.status, Status::ok);
    EXPECT_LT(fit.rms_px, 0.5);
  }
}

// One grasp pose per task for every sensor: every sensor sees every point with the
// margin there, and it had to move back from where the thesis's grasp pixels put the mono camera
// (a stereo camera 4 cm off-axis cannot see a target 5 cm ahead that fills the mono image).
TEST(ThesisScenarios, OneGraspPoseKeepsTheTargetInEveryImageOfEverySensor) {
  const CameraModel cam;
  const ThesisSetup setup;
  for (Task task : {Task::fixed, Task::moving}) {
    double backoff = -1;
    const auto& px =
        task == Task::fixed ? ThesisPixels::fixed_desired() : ThesisPixels::grasp_desired();
    const double margin = task == Task::fixed ? setup.view_margin_px : setup.moving_view_margin_px;
    const Pose<double> g = grasp_pose(task, setup, cam, px, margin, &backoff);
    for (Camera c : {Camera::mono, Camera::parallel, Camera::verged})
      EXPECT_GE(view_margin(c, setup, task, cam, g, square_target(setup.target_side)), margin)
          << to_string(c);
    EXPECT_GT(backoff, 0.03);
    // The scenarios of every sensor share it.
    const Scenario a = thesis_moving_scenario(Camera::mono, setup, cam);
    const Scenario b = thesis_moving_scenario(Camera::verged, setup, cam);
    EXPECT_LT((a.target_T_grasp.matrix() - b.target_T_grasp.matrix()).norm(), 1e-12);
  }
}

// The settings differ only where docs/simulation.md says (a test against an accidental change).
TEST(ThesisScenarios, TheThesisSettingIsTheThesisAsWritten) {
  const ThesisSetup t = setup_for(Setting::thesis), p = setup_for(Setting::parallax);
  EXPECT_EQ(t.mono_depth, 1.0);
  EXPECT_EQ(t.integral_gain, 0.5);
  EXPECT_FALSE(t.ego_motion);
  EXPECT_TRUE(p.ego_motion);
  EXPECT_EQ(t.moving_baseline, 0.08);
  EXPECT_EQ(t.fixed_baseline, 0.11);
  EXPECT_EQ(t.moving_gain, 3.0);
  EXPECT_EQ(t.fixed_gain, 0.4);
  const PredictorTuning q = tuning_for(Setting::thesis);
  EXPECT_TRUE(q.kf_thesis_q);
  EXPECT_EQ(q.rls_forgetting, 1.0);
  EXPECT_EQ(q.ct_linear_accel_px, 5.0);
  EXPECT_NEAR(q.ct_angular_accel, 10 * M_PI / 180, 1e-15);
  EXPECT_EQ(q.measurement_sigma_px, 5.0);
  EXPECT_EQ(q.initial_variance_px2, 100.0);
}

// Every predictor of both settings runs (short runs: this is the sanitizer pass's cover of the
// settings' code — the thesis KF's fixed Q, banks without ego input — the claims below are
// left out there, .ci/run): finite metrics, no stop on the verged rig, limits respected.
TEST(ThesisScenarios, EverySettingRunsEveryPredictor) {
  for (Setting s : {Setting::thesis, Setting::parallax}) {
    ThesisSetup setup = setup_for(s);
    setup.moving_duration = 1.5;
    for (Predictor p : {Kf::id, Ekf::id, Rls::id, Ukf::id}) {
      const ThesisRun r = run_thesis_moving(Camera::verged, p, MovingLaw::integral, setup,
                                            tuning_for(s), demo_camera());
      EXPECT_TRUE(std::isfinite(r.metrics.max_tracking_error_px))
          << to_string(s) << " " << to_string(p);
      EXPECT_GT(r.metrics.max_tracking_error_px, 0.0);
      EXPECT_EQ(r.metrics.stopped_cycles, 0) << to_string(s) << " " << to_string(p);
      EXPECT_TRUE(r.metrics.limits_respected);
    }
  }
}

// ---- Claims of docs/results.md over seeds 1..kSeeds (the seeds of its tables). Two kinds:
// - an ordering ("A is below B") is a one-sided sign test over the paired seeds, ties dropped:
//   asserted at p < 0.05 (EXPECT_ORDERED);
// - a count ("grasps in 18/20") is a count, guarded at a stated threshold
//   (EXPECT_COUNT_AT_LEAST), and the docs state it as a count, not as an ordering.
// What the docs call a count only (an ordering that is not significant) is recorded, not
// asserted (RECORD_COUNT).

constexpr unsigned kSeeds = 20;

CameraModel camera_with_seed(unsigned seed) {
  CameraModel cam = demo_camera();
  cam.seed = seed;
  return cam;
}

/// runs[seed][camera] of one case.
using Runs = std::map<unsigned, std::map<Camera, Metrics>>;

Runs moving_runs(Setting s, Predictor p, MovingLaw l) {
  Runs r;
  for (unsigned seed = 1; seed <= kSeeds; ++seed)
    for (Camera c : {Camera::mono, Camera::parallel, Camera::verged})
      r[seed][c] =
          run_thesis_moving(c, p, l, setup_for(s), tuning_for(s), camera_with_seed(seed)).metrics;
  return r;
}

Runs fixed_runs(Setting s) {
  Runs r;
  for (unsigned seed = 1; seed <= kSeeds; ++seed)
    for (Camera c : {Camera::mono, Camera::parallel, Camera::verged})
      r[seed][c] = run_thesis_fixed(c, setup_for(s), camera_with_seed(seed)).metrics;
  return r;
}

int count(const std::function<bool(unsigned)>& holds) {
  int n = 0;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) n += holds(seed) ? 1 : 0;
  return n;
}

/// One-sided sign test: P(X ≥ wins) for X ~ Binomial(wins + losses, 1/2).
double sign_test_p(int wins, int losses) {
  const int n = wins + losses;
  double p = 0, c = 1;  // c = C(n, i), built up from C(n, 0)
  for (int i = 0; i <= n; ++i) {
    if (i >= wins) p += c;
    c = c * (n - i) / (i + 1);
  }
  return p / std::pow(2.0, n);
}

/// No joint leaves its range; the servo never stops, except where `may_stop` (the thesis
/// setting's mono servo loses points out of view and stops below `min_points`: counted in the
/// CSV's `lost_point_frames` and `stopped_cycles`, and part of the result).
void check_sane(const Runs& runs, bool mono_may_stop = false) {
  for (const auto& [seed, by_camera] : runs)
    for (const auto& [c, m] : by_camera) {
      EXPECT_TRUE(m.limits_respected) << to_string(c) << " seed " << seed;
      if (!(mono_may_stop && c == Camera::mono)) {
        EXPECT_EQ(m.stopped_cycles, 0) << to_string(c) << " seed " << seed;
        EXPECT_EQ(m.lost_point_frames, 0) << to_string(c) << " seed " << seed;
      }
    }
}

/// The ordering a(seed) < b(seed) over the seeds, by a one-sided sign test (ties dropped).
void expect_ordered(const std::string& claim, const std::function<double(unsigned)>& a,
                    const std::function<double(unsigned)>& b) {
  int wins = 0, losses = 0;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    if (a(seed) < b(seed)) ++wins;
    if (a(seed) > b(seed)) ++losses;
  }
  const double p = sign_test_p(wins, losses);
  ::testing::Test::RecordProperty(
      claim,
      std::to_string(wins) + " of " + std::to_string(wins + losses) + ", p " + std::to_string(p));
  EXPECT_LT(p, 0.05) << claim << ": holds in " << wins << " of " << wins + losses
                     << " untied seeds (one-sided sign test p = " << p << ")";
}

#define EXPECT_COUNT_AT_LEAST(claim, n, threshold)                                             \
  do {                                                                                         \
    const int n_ = (n);                                                                        \
    RecordProperty(claim, std::to_string(n_) + " of " + std::to_string(kSeeds));               \
    EXPECT_GE(n_, threshold) << claim << ": holds for " << n_ << " of " << kSeeds << " seeds"; \
  } while (0)
#define RECORD_COUNT(claim, n) \
  RecordProperty(claim, std::to_string(n) + " of " + std::to_string(kSeeds))

// §4.2.1 in the thesis setting (mono at 1 m): both stereo rigs settle (stay within 5 px) before
// the mono servo; by Table 4.1's metric, the first time within 5 px, the mono servo
// overshooting through the band is ahead of parallel (an ordering) and of verged (a count).
TEST(ThesisClaims, ThesisSettingFixedTargetStereoSettlesFirstMonoTouchesFirst) {
  const Runs r = fixed_runs(Setting::thesis);
  check_sane(r);
  auto settle = [&](Camera c) {
    return [&r, c](unsigned s) { return r.at(s).at(c).settling_time_s; };
  };
  auto first = [&](Camera c) {
    return [&r, c](unsigned s) { return r.at(s).at(c).convergence_time_s; };
  };
  for (Camera c : {Camera::parallel, Camera::verged})
    expect_ordered(std::string(to_string(c)) + "_settles_before_mono_1m", settle(c),
                   settle(Camera::mono));
  expect_ordered("mono_1m_within_5px_before_parallel", first(Camera::mono),
                 first(Camera::parallel));
  RECORD_COUNT("mono_1m_within_5px_before_verged", count([&](unsigned s) {
                 return r.at(s).at(Camera::mono).convergence_time_s <
                        r.at(s).at(Camera::verged).convergence_time_s;
               }));
  EXPECT_COUNT_AT_LEAST("every_sensor_grasps", count([&](unsigned s) {
                          return r.at(s).at(Camera::mono).grasped &&
                                 r.at(s).at(Camera::parallel).grasped &&
                                 r.at(s).at(Camera::verged).grasped;
                        }),
                        18);
}

// §4.2.1 in the parallax setting (mono at Z*): the mono servo is within 5 px and settles before
// both stereo rigs: with the right depth at the goal, stereo is not faster here.
TEST(ThesisClaims, ParallaxSettingFixedTargetMonoAtZStarIsFirst) {
  const Runs r = fixed_runs(Setting::parallax);
  check_sane(r);
  auto settle = [&](Camera c) {
    return [&r, c](unsigned s) { return r.at(s).at(c).settling_time_s; };
  };
  auto first = [&](Camera c) {
    return [&r, c](unsigned s) { return r.at(s).at(c).convergence_time_s; };
  };
  for (Camera c : {Camera::parallel, Camera::verged}) {
    expect_ordered(std::string("mono_zstar_settles_before_") + to_string(c), settle(Camera::mono),
                   settle(c));
    expect_ordered(std::string("mono_zstar_within_5px_before_") + to_string(c), first(Camera::mono),
                   first(c));
  }
}

// §4.2.2 in the thesis setting, one grasp pose for all: with every predictor both stereo rigs
// track better than mono, over the whole run and after the start-up; stereo grasps (a count),
// mono does not (a count); the EKF tracks better than the KF and the RLS on both rigs.
TEST(ThesisClaims, ThesisSettingMovingTargetStereoTracksBetterAndEkfIsBestOnStereo) {
  std::map<Predictor, Runs> by;
  for (Predictor p : {Kf::id, Ekf::id, Rls::id}) {
    by[p] = moving_runs(Setting::thesis, p, MovingLaw::integral);
    check_sane(by[p], true);
    const Runs& r = by[p];
    const std::string name = to_string(p);
    auto whole = [&r](Camera c) {
      return [&r, c](unsigned s) { return r.at(s).at(c).max_tracking_error_px; };
    };
    auto after = [&r](Camera c) {
      return [&r, c](unsigned s) { return r.at(s).at(c).max_tracking_error_after_start_px; };
    };
    for (Camera c : {Camera::parallel, Camera::verged}) {
      const std::string cn = std::string(to_string(c)) + "_" + name;
      expect_ordered(cn + "_tracks_better_than_mono", whole(c), whole(Camera::mono));
      expect_ordered(cn + "_tracks_better_than_mono_after_start", after(c), after(Camera::mono));
      EXPECT_COUNT_AT_LEAST(cn + "_grasps",
                            count([&](unsigned s) { return r.at(s).at(c).grasped; }), 15);
    }
    EXPECT_COUNT_AT_LEAST("mono_" + name + "_does_not_grasp",
                          count([&](unsigned s) { return !r.at(s).at(Camera::mono).grasped; }), 18);
  }
  for (Camera c : {Camera::parallel, Camera::verged}) {
    // The EKF against the better of the KF and the RLS in each seed.
    expect_ordered(
        std::string("ekf_best_on_") + to_string(c),
        [&](unsigned s) { return by[Ekf::id].at(s).at(c).max_tracking_error_after_start_px; },
        [&](unsigned s) {
          return std::min(by[Kf::id].at(s).at(c).max_tracking_error_after_start_px,
                          by[Rls::id].at(s).at(c).max_tracking_error_after_start_px);
        });
  }
}

// §4.2.2 in the parallax setting: every run grasps (a count); after the start-up the EKF tracks
// better than the KF and the RLS on every sensor; with the EKF or UKF both stereo rigs track
// better than mono after the start-up, with the KF or RLS mono tracks better; over the whole
// run and to the first time within 5 px mono is ahead of both rigs for every predictor; the
// predictor feed-forward is within 5 px sooner than PI and ends with a smaller error on every
// sensor.
TEST(ThesisClaims, ParallaxSettingMovingTarget) {
  std::map<Predictor, Runs> by;
  for (Predictor p : {Kf::id, Ekf::id, Rls::id, Ukf::id}) {
    by[p] = moving_runs(Setting::parallax, p, MovingLaw::integral);
    check_sane(by[p]);
    for (Camera c : {Camera::mono, Camera::parallel, Camera::verged})
      EXPECT_COUNT_AT_LEAST(std::string(to_string(c)) + "_" + to_string(p) + "_grasps",
                            count([&](unsigned s) { return by[p].at(s).at(c).grasped; }), 18);
  }
  auto after = [&](Predictor p, Camera c) {
    return [&by, p, c](unsigned s) { return by[p].at(s).at(c).max_tracking_error_after_start_px; };
  };
  auto whole = [&](Predictor p, Camera c) {
    return [&by, p, c](unsigned s) { return by[p].at(s).at(c).max_tracking_error_px; };
  };
  auto first = [&](Predictor p, Camera c) {
    return [&by, p, c](unsigned s) { return by[p].at(s).at(c).convergence_time_s; };
  };
  for (Camera c : {Camera::mono, Camera::parallel, Camera::verged})
    expect_ordered(std::string("ekf_better_than_kf_and_rls_on_") + to_string(c), after(Ekf::id, c),
                   [&](unsigned s) { return std::min(after(Kf::id, c)(s), after(Rls::id, c)(s)); });
  for (Camera c : {Camera::parallel, Camera::verged}) {
    for (Predictor p : {Ekf::id, Ukf::id})
      expect_ordered(
          std::string(to_string(c)) + "_" + to_string(p) + "_tracks_better_than_mono_after_start",
          after(p, c), after(p, Camera::mono));
    for (Predictor p : {Kf::id, Rls::id})
      expect_ordered(std::string("mono_") + to_string(p) + "_tracks_better_than_" + to_string(c),
                     after(p, Camera::mono), after(p, c));
    for (Predictor p : {Kf::id, Ekf::id, Rls::id, Ukf::id}) {
      const std::string pc = std::string(to_string(p)) + "_" + to_string(c);
      expect_ordered("mono_whole_run_below_" + pc, whole(p, Camera::mono), whole(p, c));
      expect_ordered("mono_within_5px_before_" + pc, first(p, Camera::mono), first(p, c));
    }
  }
  const Runs ff = moving_runs(Setting::parallax, Kf::id, MovingLaw::predictor_feedforward);
  check_sane(ff);
  const Runs& pi = by[Kf::id];
  for (Camera c : {Camera::mono, Camera::parallel, Camera::verged}) {
    // A run that never converges has time +inf: two such runs tie, and are dropped.
    expect_ordered(
        std::string("ff_sooner_than_pi_on_") + to_string(c),
        [&, c](unsigned s) { return ff.at(s).at(c).convergence_time_s; },
        [&, c](unsigned s) { return pi.at(s).at(c).convergence_time_s; });
    expect_ordered(
        std::string("ff_smaller_late_error_on_") + to_string(c),
        [&, c](unsigned s) { return ff.at(s).at(c).steady_error_px; },
        [&, c](unsigned s) { return pi.at(s).at(c).steady_error_px; });
    EXPECT_COUNT_AT_LEAST(std::string("ff_grasps_on_") + to_string(c),
                          count([&](unsigned s) { return ff.at(s).at(c).grasped; }), 18);
  }
}

}  // namespace
