#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "catch/catch_runs.hpp"
#include "parallax/sim/trajectory_file.hpp"

namespace {

using namespace parallax;
using namespace parallax::catching;

// Wilson score intervals at z = 1.96 against published values (Newcombe 1998, Table I:
// 81/263 → 0.2553–0.3662; 0/10 → 0–0.2775; 10/10 → 0.7225–1).
TEST(Catch, WilsonIntervalMatchesPublishedValues) {
  double lo, hi;
  wilson(81, 263, 1.96, lo, hi);
  EXPECT_NEAR(lo, 0.2553, 5e-5);
  EXPECT_NEAR(hi, 0.3662, 5e-5);
  wilson(0, 10, 1.96, lo, hi);
  EXPECT_NEAR(lo, 0.0, 1e-12);
  EXPECT_NEAR(hi, 0.2775, 5e-5);
  wilson(10, 10, 1.96, lo, hi);
  EXPECT_NEAR(lo, 0.7225, 5e-5);
  EXPECT_NEAR(hi, 1.0, 1e-12);
  wilson(0, 0, 1.96, lo, hi);
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, 1.0);
}

// The summary counts what the rows say: hand-written rows, two cases, two speed bands.
TEST(Catch, SummaryCountsTheRows) {
  const std::string h =
      "scenario,sensor,predictor,law,speed_mps,grasped,track_p50_px,track_p95_px,feature_p95_px,"
      "final_error_m,final_status";
  const std::vector<std::string> rows = {
      "0,verged,default,ff,0.01,1,1,2,3,0.001,ok",
      "0,mono,default,ff,0.01,0,5,6,7,0.05,not_converged",
      "1,verged,default,ff,0.07,0,2,4,9,0.03,ok",
      "1,mono,default,ff,0.07,1,1,1,1,0.002,ok",
  };
  const std::string s = summary_csv(h, rows);
  EXPECT_NE(s.find("verged,default,ff,all,2,1,0.5,"), std::string::npos) << s;
  EXPECT_NE(s.find("verged,default,ff,0-5cm/s,1,1,1,"), std::string::npos) << s;
  EXPECT_NE(s.find("verged,default,ff,5-10cm/s,1,0,0,"), std::string::npos) << s;
  // The verged miss at 30 mm said ok: counted in misses_reported_ok.
  EXPECT_NE(s.find("verged,default,ff,all,2,1,0.5,0.0945287,0.905471,1,4,9,1,1"), std::string::npos)
      << s;
  EXPECT_NE(s.find("mono,default,ff,all,2,1,0.5,"), std::string::npos) << s;
  EXPECT_THROW(summary_csv(h, {"0,verged"}), std::invalid_argument);
  EXPECT_THROW(summary_csv("a,b", rows), std::invalid_argument);
}

// A recorded trajectory written here drives a grasp: the target's pose in the base at the
// drawn start, then a slow straight line (1 cm/s along the base's y for 4 s, then still).
TEST(Catch, RecordedTrajectoryFileDrivesAGrasp) {
  Plan plan;
  plan.scenarios = 1;
  plan.space.duration = 12;
  const sim::ScenarioDraw d = scenario_draw(plan, 0);
  thesis::PixelSetup px;
  const sim::ArmModel arm;
  Pose<double> start = Pose<double>::Identity();
  start.linear() = (Eigen::AngleAxisd(d.start_tilt_deg * M_PI / 180, Vec3<double>::UnitX()) *
                    Eigen::AngleAxisd(d.start_roll_deg * M_PI / 180, Vec3<double>::UnitZ()))
                       .toRotationMatrix();
  start.translation() = Vec3<double>(d.start_x_m, d.start_y_m, d.start_distance_m);
  const Pose<double> w_T_t = arm.arm.forward(arm.q0) * arm.flange_T_sensor * start;
  const Eigen::Quaterniond q(w_T_t.linear());
  const std::string file = ::testing::TempDir() + "/parallax_catch_trajectory.csv";
  {
    std::ofstream out(file);
    out << "t,x,y,z,qx,qy,qz,qw\n";
    char line[200];
    for (int k = 0; k <= 40; ++k) {
      const double t = 0.1 * k;
      const Vec3<double> p = w_T_t.translation() + Vec3<double>(0, 0.01 * t, 0);
      std::snprintf(line, sizeof line, "%.3f,%.9f,%.9f,%.9f,%.12f,%.12f,%.12f,%.12f\n", t, p.x(),
                    p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
      out << line;
    }
  }
  plan.trajectory = sim::load_trajectory(file);
  const RunResult r = run_one(plan, 0, d, default_case(Camera::verged));
  EXPECT_TRUE(r.recorded);
  EXPECT_TRUE(r.metrics.caught) << "error " << r.metrics.grasp_error_mm << " mm";
  EXPECT_LT(r.metrics.grasp_error_mm, 2.0);
  EXPECT_NE(format_row(r).find(",recorded,"), std::string::npos);
  std::remove(file.c_str());
}

// The reach check on the thesis arm: a target 35 cm ahead with the grasp 20 cm from it is
// within reach over the whole ±10 cm path square; the same target 35 cm farther is not, nor is
// the near one when every joint must keep 1 rad from its limits.
TEST(Catch, TheReachCheckTellsAReachableSceneFromOneBeyondTheArm) {
  const sim::ArmModel arm;
  sim::Scenario sc;
  sc.sensor_T_target0 = Pose<double>::Identity();
  sc.sensor_T_target0.translation() = Vec3<double>(0, 0, 0.35);
  sc.target_T_grasp = Pose<double>::Identity();
  sc.target_T_grasp.translation() = Vec3<double>(0, 0, -0.2);
  EXPECT_TRUE(grasp_within_reach(sc, arm, 0.1));
  EXPECT_FALSE(grasp_within_reach(sc, arm, 0.1, 1.0));
  sim::Scenario far = sc;
  far.sensor_T_target0.translation().z() = 0.7;
  EXPECT_FALSE(grasp_within_reach(far, arm, 0.1));
}

// Every drawn scene passes it: scenario_draw draws the start pose again where the path square
// leaves the reach, and some of the first 100 seeds need that.
TEST(Catch, DrawnScenesStayWithinTheArmsReach) {
  Plan plan;
  int redrawn = 0;
  for (int i = 0; i < 100; ++i) {
    const sim::ScenarioDraw first = sim::draw(plan.space, plan.seed_base + i);
    const sim::ScenarioDraw d = scenario_draw(plan, i);
    if (d.start_distance_m != first.start_distance_m) ++redrawn;
    EXPECT_EQ(d.path, first.path);  // only the start pose is drawn again
    EXPECT_EQ(d.speed_mps, first.speed_mps);
  }
  EXPECT_GT(redrawn, 0);
  EXPECT_LT(redrawn, 50);
}

TEST(Catch, MergeRefusesMissingAndOverlappingShards) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(::testing::TempDir()) / "parallax_catch_merge";
  fs::remove_all(root);
  fs::create_directories(root / "a");
  fs::create_directories(root / "b");
  fs::create_directories(root / "out");
  const std::string h =
      "scenario,sensor,predictor,law,speed_mps,grasped,track_p50_px,track_p95_px,feature_p95_px,"
      "final_error_m,final_status";
  std::ofstream(root / "a" / "runs.csv") << h << "\n1,verged,default,ff,0.01,1,1,2,3,0.001,ok\n";
  std::ofstream(root / "b" / "runs.csv") << h << "\n0,verged,default,ff,0.02,0,1,2,3,0.03,ok\n";
  std::string error;
  ASSERT_TRUE(
      merge_shards({(root / "a").string(), (root / "b").string()}, (root / "out").string(), error))
      << error;
  std::ifstream merged(root / "out" / "runs.csv");
  std::string l0, l1, l2;
  std::getline(merged, l0);
  std::getline(merged, l1);
  std::getline(merged, l2);
  EXPECT_EQ(l1.substr(0, 2), "0,");  // scenario order, not shard order
  EXPECT_EQ(l2.substr(0, 2), "1,");
  EXPECT_FALSE(merge_shards({(root / "a").string(), (root / "a").string() + "x"},
                            (root / "out").string(), error));
  EXPECT_NE(error.find("cannot be opened"), std::string::npos) << error;
  fs::create_directories(root / "c");
  std::ofstream(root / "c" / "runs.csv") << h << "\n1,mono,default,ff,0.01,1,1,2,3,0.001,ok\n";
  EXPECT_FALSE(
      merge_shards({(root / "a").string(), (root / "c").string()}, (root / "out").string(), error));
  EXPECT_NE(error.find("scenario 1 is also in"), std::string::npos) << error;
  fs::create_directories(root / "d");
  std::ofstream(root / "d" / "runs.csv") << "scenario,other\n";
  EXPECT_FALSE(
      merge_shards({(root / "a").string(), (root / "d").string()}, (root / "out").string(), error));
  EXPECT_NE(error.find("header differs"), std::string::npos) << error;
  fs::remove_all(root);
}

}  // namespace

namespace {

// The Monte Carlo's two misses the frames could not show (default configuration, exact
// projections): mono scenario 902 of seeds 1–1000 (a Singer path at 19 cm/s) and verged
// scenario 948 of seeds 5001–6000 (a line at 15.6 cm/s that turns back at 14.92 s). Both end
// more than 20 mm off, and their dwell's pose check passes (within 15 mm at three standard
// deviations). What flags them is the target's possible motion since the newest frame, 66 ms
// before the end: a turn back at the speed the fits showed.
TEST(Catch, AMissAfterTheNewestFrameIsNotReportedOk) {
  using parallax::thesis::Camera;
  const struct {
    unsigned seed_base;
    int scenario;
    Camera sensor;
  } misses[] = {{1, 902, Camera::mono}, {5001, 948, Camera::verged}};
  for (const auto& miss : misses) {
    Plan plan;
    plan.seed_base = miss.seed_base;
    plan.scenarios = miss.scenario + 1;
    const RunResult r =
        run_one(plan, miss.scenario, scenario_draw(plan, miss.scenario), default_case(miss.sensor));
    const sim::Metrics& m = r.metrics;
    const double bound = m.pose_offset_mm + 3 * m.pose_offset_sd_mm;
    EXPECT_GT(m.grasp_error_mm, 20.0);
    EXPECT_LT(bound, 15.0);
    EXPECT_NEAR(m.unseen_s, 0.066, 0.002);  // a frame's latency and a frame period
    // A turn back at the path's own speed, as the fits show it (within 20 %).
    EXPECT_GT(m.unseen_motion_mm, 2 * r.draw.speed_mps * 1000 * m.unseen_s * 0.8);
    EXPECT_GT(bound + m.unseen_motion_mm, 20.0);
    EXPECT_EQ(m.final_status, Status::not_converged) << "scenario " << miss.scenario;
    RecordProperty("unseen_motion_mm_" + std::to_string(miss.scenario),
                   std::to_string(m.unseen_motion_mm));
  }
}

// The default servo's λ: 6 s⁻¹ from exact projections, at most 0.2 × the frame rate (3 at
// 15 Hz); from rendered images 14 s⁻¹, at most 0.47 × the frame rate (7.05 at 15 Hz); mono 3
// on both feeds. `--gain-per-rate` bounds both feeds alike, and `--gain` overrides them all.
TEST(Catch, TheDefaultGainFollowsTheFeedAndTheFrameRate) {
  using parallax::thesis::Camera;
  const std::vector<Case> stereo = make_cases({"parallel", "verged", "mono"}, {"default"}, {});
  ASSERT_EQ(stereo.size(), 3u);
  Plan exact, images;
  images.from_pixels = true;
  for (int k = 0; k < 2; ++k) {
    EXPECT_DOUBLE_EQ(moving_gain(exact, stereo[k], 30, 1), 6);
    EXPECT_DOUBLE_EQ(moving_gain(exact, stereo[k], 15, 1), 3);
    EXPECT_DOUBLE_EQ(moving_gain(images, stereo[k], 30, 1), 14);
    EXPECT_DOUBLE_EQ(moving_gain(images, stereo[k], 60, 1), 14);
    EXPECT_NEAR(moving_gain(images, stereo[k], 15, 1), 7.05, 1e-12);
  }
  EXPECT_DOUBLE_EQ(moving_gain(exact, stereo[2], 30, 1), 3);
  EXPECT_DOUBLE_EQ(moving_gain(images, stereo[2], 30, 1), 3);
  CaseOptions bound;
  bound.gain_per_rate = 0.1;
  const std::vector<Case> bounded = make_cases({"verged"}, {"default"}, {}, bound);
  EXPECT_DOUBLE_EQ(moving_gain(exact, bounded[0], 30, 1), 3);
  EXPECT_DOUBLE_EQ(moving_gain(images, bounded[0], 30, 1), 3);
  images.gain = 9;
  EXPECT_DOUBLE_EQ(moving_gain(images, stereo[0], 15, 1), 9);
  // A case with no gain of its own takes the setting's.
  EXPECT_DOUBLE_EQ(moving_gain(exact, make_cases({"verged"}, {"kf"}, {"pi"})[0], 30, 2.5), 2.5);
}

}  // namespace
