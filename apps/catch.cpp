// parallax_catch: the catch Monte Carlo (docs/catching.md). Scenarios drawn from the scenario
// space (target path family and speed, start pose, size, camera rate and latency, detection
// realism) × sensors × predictors × laws on the §5.6 scene; one CSV row per run, a summary
// with Wilson intervals, shards for a cluster and their merge.
#include <chrono>
#include <cstdio>
#include <initializer_list>
#include <optional>
#include <sstream>

#include "catch/catch_runs.hpp"
#include "cli.hpp"
#include "parallax/sim/trajectory_file.hpp"

namespace {

using namespace parallax;
using namespace parallax::catching;

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string x;
  while (std::getline(ss, x, ','))
    if (!x.empty()) out.push_back(x);
  return out;
}

/// A run's trace: per row the time, the larger feature error |s − s*| and tracking error over
/// the image points [px] (true pixels), the points in view, the servo's status, the sensor's
/// speed [m/s] and position in the base [m]; then how far the forecasts of one camera's points
/// disagree (the largest |d_i − mean d| over its points, d = predicted − true [px]: a shift of
/// every point alike counts nothing) and the sensor's distance [mm] and angle [deg] from the
/// grasp pose, and whether a joint limit cut the command (0/1). `cameras`: 1 (mono) or 2 (stereo,
/// whose image points alternate left, right).
bool write_trace(const std::string& name, const std::vector<sim::TraceRow>& trace, int cameras) {
  std::FILE* f = std::fopen(name.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "parallax_catch: cannot write %s\n", name.c_str());
    return false;
  }
  std::fprintf(f,
               "t,feature_error_px,tracking_error_px,visible,status,speed_mps,x,y,z,"
               "prediction_spread_px,grasp_error_mm,grasp_error_deg,limited\n");
  for (const sim::TraceRow& r : trace) {
    double fe = 0, te = 0, spread = 0;
    const Eigen::Index points = r.features_px.size() / 2;
    for (int cam = 0; cam < cameras; ++cam) {
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      int n = 0;
      for (Eigen::Index p = cam; p < points; p += cameras, ++n)
        mean += r.predicted_px.segment<2>(2 * p) - r.features_px.segment<2>(2 * p);
      if (n > 0) mean /= n;
      for (Eigen::Index p = cam; p < points; p += cameras) {
        const Eigen::Vector2d d =  // predicted − true
            r.predicted_px.segment<2>(2 * p) - r.features_px.segment<2>(2 * p);
        fe = std::max(fe, (r.error_px.segment<2>(2 * p) - d).norm());  // error: predicted − s*
        te = std::max(te, d.norm());
        spread = std::max(spread, (d - mean).norm());
      }
    }
    std::fprintf(f, "%.3f,%.4f,%.4f,%d,%s,%.5f,%.5f,%.5f,%.5f,%.4f,%.3f,%.3f,%d\n", r.t, fe, te,
                 r.visible, to_string(r.status), r.twist.head<3>().norm(), r.sensor_position.x(),
                 r.sensor_position.y(), r.sensor_position.z(), spread, r.grasp_error_mm,
                 r.grasp_error_deg, r.limited ? 1 : 0);
  }
  return std::fclose(f) == 0;
}

int merge_main(int argc, char** argv) {
  std::string out_dir;
  std::vector<std::string> shards;
  cli::Parser cli("parallax_catch merge", "--out DIR SHARD_DIR...",
                  "Joins the runs.csv of shard directories (parallax_catch --shard K/N) into\n"
                  "DIR/runs.csv and DIR/summary.csv, the same bytes a single run writes.");
  cli.text("--out", &out_dir, "DIR", "where the merged runs.csv and summary.csv go (required)");
  cli.positionals(&shards);
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;
  if (out_dir.empty() || shards.empty()) {
    std::fprintf(stderr, "parallax_catch merge: needs --out DIR and at least one SHARD_DIR\n");
    return 2;
  }
  if (!cli::make_dirs("parallax_catch merge", out_dir)) return 1;
  std::string error;
  if (!merge_shards(shards, out_dir, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  std::printf("parallax_catch merge: %zu shards into %s/runs.csv and summary.csv\n", shards.size(),
              out_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "merge") return merge_main(argc - 1, argv + 1);
  Plan plan;
  std::string out_dir = "parallax_out/catch", trajectory, shard = "1/1", setting = "parallax";
  std::string sensors = "mono,parallel,verged", predictors = "default", laws = "pi";
  double speed_max = plan.space.speed_max, duration = plan.space.duration;
  bool vary_camera = false;
  int jobs = 0, trace_scenario = -1;
  cli::Parser cli(
      "parallax_catch",
      "[--scenarios N] [--seed-base S] [--trajectory FILE] [--from-pixels] [--setting "
      "parallax|thesis] [--speed-max MPS] [--shard K/N] [--out DIR] | merge --out DIR "
      "SHARD_DIR...",
      "The catch Monte Carlo: scenarios drawn from a seed (target path family and speed,\n"
      "start pose, target size, camera rate and latency, detection realism) x sensors x\n"
      "predictors x laws on the thesis's 5.6 scene. A grasp is a catch a gripper could make:\n"
      "within 5 mm and 2 deg of the grasp pose for 0.3 s. Writes DIR/runs.csv (one row a run)\n"
      "and DIR/summary.csv (grasp rate with its Wilson 95 % interval per case and speed band).\n"
      "With no case flags: the default configuration on mono and both stereo rigs.");
  cli.integer("--scenarios", &plan.scenarios, "[1, 1000000]", "how many scenarios");
  cli.integer("--seed-base", &plan.seed_base, "[0, 4000000000]", "scenario i has seed S + i");
  cli.text("--trajectory", &trajectory, "FILE",
           "the target follows this recorded CSV (t,x,y,z,qx,qy,qz,qw; robot base, m, s)");
  cli.flag("--from-pixels", &plan.from_pixels,
           "render the images and detect the markers (default: exact projections + noise)");
  cli.choice("--setting", &setting, {"parallax", "thesis"}, "the setting of filters and gains");
  cli.number("--speed-max", &speed_max, "[0, 2]", "m/s", "target speeds drawn in [0, MPS]");
  cli.text("--shard", &shard, "K/N", "run only scenarios i with i mod N = K - 1");
  cli.text("--out", &out_dir, "DIR", "where runs.csv and summary.csv go (parents created)");
  cli.text("--sensors", &sensors, "LIST", "of mono, parallel, verged");
  cli.text("--predictors", &predictors, "LIST",
           "of default, default_cv, raw, kf, ca, imm, imm_turn, rls, ekf, ukf (each but the "
           "defaults with every law of --laws)");
  cli.text("--laws", &laws, "LIST", "of pi, ff (predictor feed-forward)");
  cli.number("--duration", &duration, "(0, 600]", "s", "length of every run");
  cli.flag("--vary-camera", &vary_camera,
           "draw the frame rate from 15/30/60 Hz and the latency from 0-3 frames with jitter "
           "(default: 30 Hz, one frame)");
  double frame_rate = 0, noise_max = -1, occlusion = -1;
  int latency_frames = -1;
  cli.number("--frame-rate", &frame_rate, "[0, 1000]", "Hz",
             "every camera at this rate (0: 30 Hz, or drawn with --vary-camera)");
  cli.integer("--latency-frames", &latency_frames, "[-1, 100]",
              "every camera this many frames late, no jitter (-1: 1, or drawn with --vary-camera)");
  cli.number("--noise-max", &noise_max, "[-1, 100]", "px",
             "exact feed: pixel noise sigma drawn in [0, PX] (-1: 0.5)");
  cli.number("--occlusion", &occlusion, "[-1, 1]", "",
             "the probability that a scenario hides one marker for 0.3-1.0 s (-1: 0.25)");
  bool no_ego = false;
  double jerk = 0, gain_per_rate = -1;
  cli.number("--gain-per-rate", &gain_per_rate, "[-1, 100]", "",
             "lambda at most this x the frame rate (-1: the case's own; 0: no bound)");
  cli.number("--jerk", &jerk, "[0, 1e9]", "px/s^3",
             "the constant-acceleration KF's white-jerk sigma (0: 5000)");
  double imm_quiet = 0, imm_manoeuvre = 0, imm_sojourn[2] = {0, 0};
  cli.number("--imm-quiet", &imm_quiet, "[0, 1e7]", "px/s^2",
             "the IMMs' quiet white-acceleration sigma (0: the default's, 1000; mono 500; from "
             "images 30000)");
  cli.number("--imm-manoeuvre", &imm_manoeuvre, "[0, 1e7]", "px/s^2",
             "the IMM's manoeuvring white-acceleration sigma (0: 5000)");
  cli.number("--imm-quiet-sojourn", &imm_sojourn[0], "[0, 1000]", "s",
             "mean time in the IMM's quiet (imm_turn: straight) regime (0: 2)");
  cli.number("--imm-manoeuvre-sojourn", &imm_sojourn[1], "[0, 1000]", "s",
             "mean time in the IMM's manoeuvring (imm_turn: turning) regime (0: 0.1; imm_turn 2)");
  double imm_turn = 0;
  cli.number("--imm-turn", &imm_turn, "[0, 1e4]", "rad/s^2",
             "imm_turn: the turning model's turn-rate acceleration sigma (0: 10)");
  cli.number("--joint-speed", &plan.joint_speed, "[0, 100]", "rad/s",
             "the arm's joint speed limit on every joint (0: the arm model's, 1)");
  cli.number("--joint-accel", &plan.joint_accel, "[0, 10000]", "rad/s^2",
             "the arm's joint acceleration limit on every joint (0: the arm model's, 8)");
  cli.number("--sigma", &plan.measurement_sigma_px, "[0, 100]", "px",
             "the filters' measurement sigma, R = sigma^2 I (0: the case's own)");
  cli.number("--gain", &plan.gain, "[0, 100]", "1/s", "lambda of the laws (0: the setting's)");
  cli.number("--damping", &plan.damping, "[0, 10]", "",
             "mu of the servo's damped pseudo-inverse, in L's units (0: the case's own; the "
             "defaults' 0.04, else 0.01)");
  cli.number("--stale-timeout", &plan.stale_timeout, "[0, 10]", "s",
             "features older than this stop the servo (0: from the camera, max(0.25 s, latency + "
             "jitter + 3 frame periods))");
  cli.number("--ct-accel", &plan.ct_accel_px, "[0, 1e6]", "px/s^2",
             "ekf, ukf: the coordinated turn's acceleration sigma along the heading (0: the "
             "setting's)");
  cli.number("--ct-turn", &plan.ct_turn_rad, "[0, 1e4]", "rad/s^2",
             "ekf, ukf: the coordinated turn's turn-rate acceleration sigma (0: the setting's)");
  cli.number("--kf-accel", &plan.kf_accel_px, "[0, 1e6]", "px/s^2",
             "the KF's white-acceleration sigma (0: the setting's)");
  cli.flag("--no-ego-motion", &no_ego, "the predictors get no ego-motion input");
  cli.integer("--max-missing", &plan.max_missing_frames, "[-1, 1000]",
              "frames a point is predicted unmeasured before the servo leaves it out (-1: the "
              "case's own)");
  cli.integer("--integrate-ego", &plan.integrate_ego_motion, "[-1, 1]",
              "latency compensation by the executed motion: 1 on, 0 off, -1 the case's own");
  cli.integer("--prefer-measured", &plan.prefer_measured_points, "[-1, 1]",
              "leave a point missing from the last frame out while 3 others were measured: 1 "
              "on, 0 off, -1 the case's own");
  cli.integer("--jobs", &jobs, "[0, 256]", "worker threads (0: one per core)");
  cli.integer("--trace", &trace_scenario, "[-1, 1000000]",
              "also write DIR/trace_<scenario>_<sensor>_<predictor>_<law>.csv of this scenario "
              "(every 10 ms; -1: none)");
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;

  plan.setting = setting == "thesis" ? Setting::thesis : Setting::parallax;
  plan.space.speed_max = speed_max;
  plan.space.duration = duration;
  plan.jobs = jobs;
  plan.ego_motion = !no_ego;
  if (vary_camera) {
    plan.space.frame_rates = {15, 30, 60};
    plan.space.latency_frames_min = 0;
    plan.space.latency_frames_max = 3;
    plan.space.jitter_max_frames = 0.5;
  }
  // These change only the drawn values they name: every other parameter of a seed stays.
  if (frame_rate > 0) plan.space.frame_rates = {frame_rate};
  if (latency_frames >= 0) {
    plan.space.latency_frames_min = plan.space.latency_frames_max = latency_frames;
    plan.space.jitter_max_frames = 0;
  }
  if (noise_max >= 0) plan.space.noise_px_max = noise_max;
  if (occlusion >= 0) plan.space.occlusion_probability = occlusion;
  {
    const auto slash = shard.find('/');
    char* e1 = nullptr;
    char* e2 = nullptr;
    const long k = slash == std::string::npos ? 0 : std::strtol(shard.c_str(), &e1, 10);
    const long n = slash == std::string::npos ? 0 : std::strtol(shard.c_str() + slash + 1, &e2, 10);
    if (slash == std::string::npos || e1 != shard.c_str() + slash || *e2 != '\0' || n < 1 ||
        k < 1 || k > n || n > 100000) {
      std::fprintf(stderr, "parallax_catch: --shard %s: must be K/N with 1 <= K <= N\n",
                   shard.c_str());
      return 2;
    }
    plan.shard = static_cast<int>(k);
    plan.shards = static_cast<int>(n);
  }
  CaseOptions case_options;
  case_options.gain_per_rate = gain_per_rate;
  case_options.jerk = jerk;
  case_options.imm_quiet = imm_quiet;
  case_options.imm_manoeuvre = imm_manoeuvre;
  case_options.imm_sojourn[0] = imm_sojourn[0];
  case_options.imm_sojourn[1] = imm_sojourn[1];
  case_options.imm_turn = imm_turn;
  try {
    plan.cases =
        make_cases(split_list(sensors), split_list(predictors), split_list(laws), case_options);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "parallax_catch: %s\n", e.what());
    return 2;
  }
  if (plan.cases.empty()) {
    std::fprintf(stderr, "parallax_catch: no case (empty --sensors or --predictors)\n");
    return 2;
  }
  if (!trajectory.empty()) {
    try {
      plan.trajectory = sim::load_trajectory(trajectory);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 1;
    }
  }
  if (!cli::make_dirs("parallax_catch", out_dir)) return 1;

  const auto start = std::chrono::steady_clock::now();
  double last_print = -1;
  const auto progress = [&](int done, int total) {
    const double el =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (done < total && el - last_print < 1.0) return;
    last_print = el;
    const double eta = done > 0 ? el * (total - done) / done : 0;
    std::fprintf(stderr, "parallax_catch: %d/%d runs, %.0f s, ETA %.0f s\n", done, total, el, eta);
  };
  std::vector<RunResult> results;
  try {
    results = run_plan(plan, progress);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "parallax_catch: %s\n", e.what());
    return 1;
  }
  std::vector<std::string> rows;
  for (const RunResult& r : results) rows.push_back(format_row(r));
  if (trace_scenario >= 0 && trace_scenario < plan.scenarios) {
    const sim::ScenarioDraw d = scenario_draw(plan, trace_scenario);
    for (const Case& c : plan.cases) {
      std::vector<sim::TraceRow> trace;
      (void)run_one(plan, trace_scenario, d, c, &trace);
      const std::string name = out_dir + "/trace_" + std::to_string(trace_scenario) + "_" +
                               thesis::to_string(c.sensor) + "_" + c.name + "_" +
                               thesis::to_string(c.law) + ".csv";
      if (!write_trace(name, trace, c.sensor == Camera::mono ? 1 : 2)) return 1;
    }
  }
  if (!write_outputs(out_dir, runs_header(), rows)) return 1;
  std::printf("parallax_catch: %zu runs (%s) in %s/runs.csv and summary.csv\n", rows.size(),
              plan.from_pixels ? "from rendered images" : "exact projections + noise",
              out_dir.c_str());
  std::fputs(summary_csv(runs_header(), rows).c_str(), stdout);
  return 0;
}
