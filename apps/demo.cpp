// 03 — the main demo: thesis §4.2 on the DENSO VP-6242, closed loop at 1 kHz with 30 Hz cameras,
// in two named settings on one scene (docs/simulation.md "Two settings"):
//   thesis:   the thesis's filters as written (no ego-motion input, eq 4.6's Q, RLS without
//             forgetting, §4.2.2's EKF noises), mono at its constant 1 m, μ_I = 0.5;
//   parallax: ours (ego-motion input, tuned noises, mono at Z*, μ_I = 2), with a UKF bank and
//             the predictor feed-forward law beside the thesis's predictors.
//   (a) §4.2.1: a fixed target, P law (eq 4.4, λ = 0.4), mono vs parallel vs verged stereo;
//   (b) §4.2.2: a target on a sinusoid at 2 cm/s, PI law (eq 4.5, λ = 3), mono / parallel /
//       verged × KF / EKF / RLS (and, in `parallax`, UKF and the feed-forward law).
// One grasp pose per task for every sensor. Every case runs over --seeds seeds (pixel noise);
// the CSVs have a row per run, summary.csv and the printed Table 4.1 the median [min, max].
//
//   parallax_demo [--out DIR] [--seeds N] [--seed N] [--setting thesis|parallax|both] [--jobs N]
//                 [--duration S] [--fixed-duration S] [--noise PX] [--no-quantize] [--latency S]
//                 [--frame-rate HZ] [--control-rate HZ] [--mono-depth M] [--integral-gain MU]
//   parallax_demo --from-pixels [--out DIR] [--seeds N] [--seed N] [--setting …] [--jobs N]
//                 [--calibration-error-deg DEG] [--method hsv|rgb] [--brightness G]
//     thesis §5.6 instead: the C270 rig of §5.3 at 320 × 240, 30 Hz, a frame of
//     latency; every run from rendered images through the marker detector and from exact
//     projections, Table 5.2 beside; and runs with a rig calibration error (demo_from_pixels.cpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "demo_common.hpp"
#include "demo_from_pixels.hpp"
#include "thesis/experiments.hpp"

namespace {

using namespace parallax;
using namespace parallax::sim;
using namespace parallax::thesis;
using namespace parallax::demo;

struct Options {
  std::string out = "parallax_out";
  std::string setting = "both";
  int seeds = 10;
  unsigned first_seed = 1;
  int jobs = 0;          // 0: one per hardware thread
  ThesisSetup base;      // what the command line sets for both settings
  ThesisSetup parallax;  // the parallax setting's --mono-depth, --integral-gain
  CameraModel cam;
  bool from_pixels = false;
  demo::PixelOptions pixels;
};

/// Parses argv into `o`: -1 to go on, else the exit code (0 after --help, 2 on bad input).
int parse(int argc, char** argv, Options& o) {
  o.cam.noise_px = 1.0;
  o.cam.quantize = true;
  bool no_quantize = false;
  cli::Parser cli(
      "parallax_demo",
      "[--out DIR] [--seeds N] [--seed N] [--setting thesis|parallax|both] [--jobs N] "
      "[--duration S] [--fixed-duration S] [--noise PX] [--no-quantize] [--latency S] "
      "[--frame-rate HZ] [--control-rate HZ] [--mono-depth M] [--integral-gain MU] "
      "| --from-pixels [--calibration-error-deg DEG] [--method hsv|rgb] [--brightness G]",
      "The thesis's 4.2 in closed loop on the simulated DENSO VP-6242, in the thesis's\n"
      "setting and in ours: the fixed target (mono, parallel, verged) and the\n"
      "moving-target grasp (x KF, EKF, RLS; ours adds UKF and the predictor\n"
      "feed-forward law), each over --seeds noise seeds. Prints Table 4.1 beside the\n"
      "thesis's (median [min, max]) and writes CSVs and the first seed's traces to --out.");
  cli.text("--out", &o.out, "DIR", "output directory (parents created)");
  cli.integer("--seeds", &o.seeds, "[1, 1000]",
              "runs of every case, seeds --seed, --seed + 1, ...");
  cli.integer("--seed", &o.first_seed, "[0, 4294966295]", "the first pixel-noise seed");
  cli.choice("--setting", &o.setting, {"thesis", "parallax", "both"}, "which settings to run");
  cli.integer("--jobs", &o.jobs, "[0, 256]", "runs in parallel (0: one per hardware thread)");
  cli.number("--duration", &o.base.moving_duration, "(1, 60]", "s", "moving-target run length");
  cli.number("--fixed-duration", &o.base.fixed_duration, "(1, 120]", "s",
             "fixed-target run length");
  cli.number("--noise", &o.cam.noise_px, "[0, 50]", "px", "sigma of the pixel noise");
  cli.flag("--no-quantize", &no_quantize, "do not round pixels to integers");
  cli.number("--latency", &o.cam.latency, "[0, 0.2]", "s", "capture-to-servo latency");
  cli.number("--frame-rate", &o.cam.frame_rate, "[5, 1000]", "Hz", "camera frame rate");
  cli.number("--control-rate", &o.base.control_rate, "[30, 10000]", "Hz", "servo rate");
  cli.number("--mono-depth", &o.parallax.mono_depth, "[0, 10]", "m",
             "the parallax setting's mono depth (0: Z* at the grasp pose; thesis: 1 m)");
  cli.number("--integral-gain", &o.parallax.integral_gain, "[0, 100]", "1/s^2",
             "the parallax setting's PI law mu_I (thesis: 0.5)");
  cli.flag("--from-pixels", &o.from_pixels,
           "thesis 5.6 instead: the C270 rig, every run from rendered images through the marker "
           "detector and from exact projections, Table 5.2 beside (default --seeds 5)");
  cli.number(
      "--calibration-error-deg", &o.pixels.calibration_error_deg, "[0, 20]", "deg",
      "with --from-pixels: the calibration-error runs' error (right camera turned about its axis)");
  cli.choice("--method", &o.pixels.method, {"hsv", "rgb"},
             "with --from-pixels: the detector's colour test");
  cli.number("--brightness", &o.pixels.brightness, "[0.1, 3]", "",
             "with --from-pixels: the images' brightness gain");
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;
  // The 4.2 demo's camera and scene options have no meaning for the 5.6 runs (their own
  // cameras and scene), and the 5.6 options none without --from-pixels: refused, not ignored.
  for (const char* name :
       {"--duration", "--fixed-duration", "--noise", "--no-quantize", "--latency", "--frame-rate",
        "--control-rate", "--mono-depth", "--integral-gain"})
    if (o.from_pixels && cli.given(name)) {
      std::fprintf(stderr,
                   "parallax_demo: %s does not apply with --from-pixels (the 5.6 runs have their "
                   "own cameras and scene)\n",
                   name);
      return 2;
    }
  for (const char* name : {"--calibration-error-deg", "--method", "--brightness"})
    if (!o.from_pixels && cli.given(name)) {
      std::fprintf(stderr, "parallax_demo: %s applies only with --from-pixels\n", name);
      return 2;
    }
  if (o.from_pixels) {
    o.pixels.out = o.out;
    o.pixels.setting = o.setting;
    o.pixels.seeds = cli.given("--seeds") ? o.seeds : 5;
    o.pixels.first_seed = o.first_seed;
    o.pixels.jobs = o.jobs;
  }
  if (no_quantize) o.cam.quantize = false;
  if (o.base.control_rate < o.cam.frame_rate) {
    std::fprintf(stderr, "parallax_demo: --control-rate must be >= --frame-rate\n");
    return 2;
  }
  if (o.first_seed + static_cast<unsigned>(o.seeds) < o.first_seed) {
    std::fprintf(stderr, "parallax_demo: --seed + --seeds overflows\n");
    return 2;
  }
  return -1;
}

/// The setup of setting `s` with the command line's changes.
ThesisSetup setup_of(Setting s, const Options& o) {
  ThesisSetup r = setup_for(s);
  r.moving_duration = o.base.moving_duration;
  r.fixed_duration = o.base.fixed_duration;
  r.control_rate = o.base.control_rate;
  if (s == Setting::parallax) {
    r.mono_depth = o.parallax.mono_depth;
    r.integral_gain = o.parallax.integral_gain;
  }
  return r;
}

/// The moving-target predictors the demo runs, as type lists (thesis/predictors.hpp): Table
/// 4.1's three under the PI law in both settings; in the parallax setting, beyond the thesis,
/// more under the PI law and some under the predictor feed-forward law.
using Table41Predictors = PredictorList<Kf, Ekf, Rls>;
using MorePiPredictors = PredictorList<Ukf>;
using FeedForwardPredictors = PredictorList<Kf>;

/// One run to do.
struct Job {
  Setting setting;
  Task task;
  Camera camera;
  Predictor predictor;  // raw for the fixed target
  MovingLaw law;
  unsigned seed;
  bool trace;
  ThesisRun run;
  std::string error;
};

std::string law_name(const Job& j) { return j.task == Task::fixed ? "p" : to_string(j.law); }

/// Trace and case names: <setting>_fixed_<camera>, <setting>_moving_<camera>_<predictor>_<law>.
std::string case_stem(const Job& j) {
  std::string s = std::string(to_string(j.setting)) +
                  (j.task == Task::fixed ? "_fixed_" : "_moving_") + to_string(j.camera);
  if (j.task == Task::moving) s += std::string("_") + to_string(j.predictor) + "_" + law_name(j);
  return s;
}

/// Image-point labels of a run: m1…m4 (mono) or l1, r1, …, l4, r4 (stereo).
std::vector<std::string> point_labels(const ThesisRun& r) {
  std::vector<std::string> l;
  for (int i = 0; i < 4; ++i) {
    if (r.image_points == 4) {
      l.push_back("m" + std::to_string(i + 1));
    } else {
      l.push_back("l" + std::to_string(i + 1));
      l.push_back("r" + std::to_string(i + 1));
    }
  }
  return l;
}

void write_trace(const std::string& path, const ThesisRun& r) {
  std::ofstream f(path);
  f << "t,status,visible";
  for (int j = 1; j <= 6; ++j) f << ",q" << j;
  f << ",x,y,z,vx,vy,vz,wx,wy,wz";
  for (const std::string& p : point_labels(r))
    f << "," << p << "_u," << p << "_v," << p << "_pu," << p << "_pv," << p << "_eu," << p << "_ev";
  f << "\n";
  for (const TraceRow& row : r.trace) {
    f << row.t << "," << to_string(row.status) << "," << row.visible;
    for (int j = 0; j < 6; ++j) f << "," << row.q(j);
    for (int j = 0; j < 3; ++j) f << "," << row.sensor_position(j);
    for (int j = 0; j < 6; ++j) f << "," << row.twist(j);
    for (int i = 0; i < r.image_points; ++i)
      f << "," << row.features_px(2 * i) << "," << row.features_px(2 * i + 1) << ","
        << row.predicted_px(2 * i) << "," << row.predicted_px(2 * i + 1) << ","
        << row.error_px(2 * i) << "," << row.error_px(2 * i + 1);
    f << "\n";
  }
}

/// Thesis Table 4.1: convergence [s], angular [deg/s] and linear [cm/s] speed at t = 0, max
/// tracking error [px].
struct ThesisRow {
  Camera camera;
  Predictor predictor;
  double conv, w0, v0, track;
};
const ThesisRow kTable41[] = {
    {Camera::mono, Kf::id, 4.3, 18, 160, 612},   {Camera::mono, Ekf::id, 5, 12, 106, 402},
    {Camera::mono, Rls::id, 5.1, 20, 193, 651},  {Camera::parallel, Kf::id, 3.5, 4, 28, 36},
    {Camera::parallel, Ekf::id, 2.5, 5, 35, 18}, {Camera::parallel, Rls::id, 3.6, 11, 127, 124},
    {Camera::verged, Kf::id, 6.3, 9, 105, 130},  {Camera::verged, Ekf::id, 5.8, 9, 90, 121},
    {Camera::verged, Rls::id, 7, 12, 122, 188},
};

const ThesisRow* thesis_row(const Job& j) {
  if (j.task != Task::moving || j.law != MovingLaw::integral) return nullptr;
  for (const ThesisRow& r : kTable41)
    if (r.camera == j.camera && r.predictor == j.predictor) return &r;
  return nullptr;
}

void run_all(std::vector<Job>& jobs, const Options& o) {
  run_parallel(
      jobs.size(), o.jobs,
      [&](std::size_t k) {
        Job& j = jobs[k];
        CameraModel cam = o.cam;
        cam.seed = j.seed;
        try {
          const ThesisSetup setup = setup_of(j.setting, o);
          if (j.task == Task::fixed) {
            j.run = run_thesis_fixed(j.camera, setup, cam, ArmModel(), j.trace, 20);
          } else {
            j.run = run_thesis_moving(j.camera, j.predictor, j.law, setup, tuning_for(j.setting),
                                      cam, ArmModel(), j.trace, 20);
          }
          j.run.setting = j.setting;
        } catch (const std::exception& e) {
          j.error = e.what();
        }
      },
      "parallax_demo");
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const int rc = parse(argc, argv, o); rc >= 0) return rc;
  if (o.from_pixels) return demo::run_from_pixels(o.pixels);
  if (!cli::make_dirs("parallax_demo", o.out + "/traces")) return 1;
  const auto t_start = std::chrono::steady_clock::now();
  std::vector<Setting> settings;
  if (o.setting != "parallax") settings.push_back(Setting::thesis);
  if (o.setting != "thesis") settings.push_back(Setting::parallax);
  const Camera cameras[] = {Camera::mono, Camera::parallel, Camera::verged};

  // Every case × every seed, in a fixed order (the CSVs' order).
  std::vector<Job> jobs;
  for (Setting s : settings) {
    for (int k = 0; k < o.seeds; ++k) {
      const unsigned seed = o.first_seed + static_cast<unsigned>(k);
      for (Camera c : cameras)
        jobs.push_back({s, Task::fixed, c, Raw::id, MovingLaw::integral, seed, k == 0, {}, {}});
      std::vector<std::pair<Predictor, MovingLaw>> cases;
      for (Predictor p : Table41Predictors::ids()) cases.push_back({p, MovingLaw::integral});
      if (s == Setting::parallax) {
        for (Predictor p : MorePiPredictors::ids()) cases.push_back({p, MovingLaw::integral});
        for (Predictor p : FeedForwardPredictors::ids())
          cases.push_back({p, MovingLaw::predictor_feedforward});
      }
      for (const auto& [p, l] : cases)
        for (Camera c : cameras) jobs.push_back({s, Task::moving, c, p, l, seed, k == 0, {}, {}});
    }
  }
  std::printf(
      "Parallax demo: thesis §4.2 on the DENSO VP-6242 (control %.0f Hz, cameras %.0f Hz, "
      "noise %.1f px%s, latency %.0f ms), %zu runs: %d seed(s) from %u\n",
      o.base.control_rate, o.cam.frame_rate, o.cam.noise_px,
      o.cam.quantize ? " + quantization" : "", o.cam.latency * 1000, jobs.size(), o.seeds,
      o.first_seed);
  run_all(jobs, o);
  for (const Job& j : jobs)
    if (!j.error.empty()) {
      std::fprintf(stderr, "parallax_demo: %s seed %u: %s\n", case_stem(j).c_str(), j.seed,
                   j.error.c_str());
      return 1;
    }

  // Per-run CSVs and the first seed's traces.
  std::ofstream fixed_csv(o.out + "/fixed_target.csv");
  fixed_csv << "setting,seed,camera,depth_m,law,gain,convergence_time_s,settling_time_s,"
               "angular_speed_t0_deg_s,linear_speed_t0_cm_s,final_error_px,grasp_error_mm,grasped,"
               "grasp_distance_m,grasp_backoff_m,lost_point_frames,limit_events,stopped_cycles\n";
  std::ofstream moving_csv(o.out + "/moving_target.csv");
  moving_csv
      << "setting,seed,camera,predictor,law,depth_m,convergence_time_s,settling_time_s,"
         "angular_speed_t0_deg_s,linear_speed_t0_cm_s,max_tracking_error_px,"
         "max_tracking_error_after_start_px,rms_tracking_error_px,grasp_error_mm,grasped,"
         "grasp_time_s,steady_error_px,final_error_px,grasp_distance_m,grasp_backoff_m,"
         "lost_point_frames,limit_events,stopped_cycles,thesis_convergence_time_s,"
         "thesis_angular_speed_t0_deg_s,thesis_linear_speed_t0_cm_s,thesis_max_tracking_error_px\n";
  // What each trace is, for the figures' titles (scripts/plot_demo.py).
  std::ofstream runs_csv(o.out + "/trace_index.csv");
  runs_csv << "trace,setting,task,camera,predictor,law,gain,integral_gain,depth_m,noise_px,seed\n";
  for (Job& j : jobs) {
    const Metrics& m = j.run.metrics;
    const ThesisSetup setup = setup_of(j.setting, o);
    if (j.trace)
      runs_csv << case_stem(j) << "," << to_string(j.setting) << ","
               << (j.task == Task::fixed ? "fixed" : "moving") << "," << to_string(j.camera) << ","
               << (j.task == Task::fixed ? "none" : to_string(j.predictor)) << "," << law_name(j)
               << "," << (j.task == Task::fixed ? setup.fixed_gain : setup.moving_gain) << ","
               << (j.task == Task::moving && j.law == MovingLaw::integral ? setup.integral_gain
                                                                          : 0.0)
               << "," << num(j.run.depth_m, 4) << "," << o.cam.noise_px << "," << j.seed << "\n";
    std::ostringstream common;
    common << num(m.convergence_time_s) << "," << num(m.settling_time_s) << ","
           << num(m.angular_speed_t0_deg_s) << "," << num(m.linear_speed_t0_cm_s);
    if (j.task == Task::fixed) {
      fixed_csv << to_string(j.setting) << "," << j.seed << "," << to_string(j.camera) << ","
                << num(j.run.depth_m, 4) << ",p," << setup.fixed_gain << "," << common.str() << ","
                << num(m.final_error_px) << "," << num(m.grasp_error_mm) << ","
                << (m.grasped ? 1 : 0) << "," << num(j.run.grasp_distance_m, 4) << ","
                << num(j.run.grasp_backoff_m, 4) << "," << m.lost_point_frames << ","
                << m.limit_events << "," << m.stopped_cycles << "\n";
    } else {
      moving_csv << to_string(j.setting) << "," << j.seed << "," << to_string(j.camera) << ","
                 << to_string(j.predictor) << "," << law_name(j) << "," << num(j.run.depth_m, 4)
                 << "," << common.str() << "," << num(m.max_tracking_error_px) << ","
                 << num(m.max_tracking_error_after_start_px) << "," << num(m.rms_tracking_error_px)
                 << "," << num(m.grasp_error_mm) << "," << (m.grasped ? 1 : 0) << ","
                 << num(m.grasp_time_s) << "," << num(m.steady_error_px) << ","
                 << num(m.final_error_px) << "," << num(j.run.grasp_distance_m, 4) << ","
                 << num(j.run.grasp_backoff_m, 4) << "," << m.lost_point_frames << ","
                 << m.limit_events << "," << m.stopped_cycles;
      if (const ThesisRow* t = thesis_row(j))
        moving_csv << "," << t->conv << "," << t->w0 << "," << t->v0 << "," << t->track << "\n";
      else
        moving_csv << ",,,,\n";
    }
    if (j.trace) write_trace(o.out + "/traces/" + case_stem(j) + ".csv", j.run);
    j.run.trace.clear();
  }

  // The summary: per setting and case, median [min, max] over the seeds.
  std::ofstream summary(o.out + "/summary.csv");
  summary << "setting,task,camera,predictor,law,seeds";
  const char* metric_names[] = {"convergence_time_s",    "settling_time_s",
                                "max_tracking_error_px", "max_tracking_error_after_start_px",
                                "grasp_error_mm",        "angular_speed_t0_deg_s",
                                "linear_speed_t0_cm_s"};
  for (const char* n : metric_names)
    summary << "," << n << "_median," << n << "_min," << n << "_max";
  summary << ",converged_runs,settled_runs,grasped_runs,runs_with_lost_points\n";
  for (Setting s : settings) {
    for (Task task : {Task::fixed, Task::moving}) {
      std::printf(
          "\n%s setting, %s, %d seed(s): median [min, max]; 'never': not within 5 px by the end\n",
          to_string(s),
          task == Task::fixed ? "(a) §4.2.1 fixed target, P law λ = 0.4"
                              : "(b) §4.2.2 moving target, PI law λ = 3 / predictor feed-forward",
          o.seeds);
      if (task == Task::fixed)
        std::printf("  %-24s %-26s %-26s %-22s %s\n", "case", "first within 5 px [s]",
                    "settled within 5 px [s]", "grasp error [mm]", "grasped");
      else
        std::printf("  %-24s %-11s %-24s %-24s %-24s %-20s %s\n", "case", "thesis conv",
                    "first within 5 px [s]", "max track [px] (thesis)", "track after 0.5 s [px]",
                    "grasp error [mm]", "grasped");
      std::vector<const Job*> heads;  // one job per case, the first seed's
      for (const Job& j : jobs)
        if (j.setting == s && j.task == task && j.seed == o.first_seed) heads.push_back(&j);
      std::vector<std::pair<std::string, std::pair<double, double>>> speeds;
      for (const Job* h : heads) {
        std::vector<double> v[7];
        int converged = 0, settled = 0, grasped = 0, lost = 0;
        for (const Job& j : jobs) {
          if (j.setting != s || j.task != task || j.camera != h->camera ||
              j.predictor != h->predictor || j.law != h->law)
            continue;
          const Metrics& m = j.run.metrics;
          const double vals[7] = {m.convergence_time_s,    m.settling_time_s,
                                  m.max_tracking_error_px, m.max_tracking_error_after_start_px,
                                  m.grasp_error_mm,        m.angular_speed_t0_deg_s,
                                  m.linear_speed_t0_cm_s};
          for (int i = 0; i < 7; ++i) v[i].push_back(vals[i]);
          converged += std::isfinite(m.convergence_time_s) ? 1 : 0;
          settled += std::isfinite(m.settling_time_s) ? 1 : 0;
          grasped += m.grasped ? 1 : 0;
          lost += m.lost_point_frames > 0 ? 1 : 0;
        }
        Stats st[7];
        summary << to_string(s) << "," << (task == Task::fixed ? "fixed" : "moving") << ","
                << to_string(h->camera) << ","
                << (task == Task::fixed ? "none" : to_string(h->predictor)) << "," << law_name(*h)
                << "," << v[0].size();
        for (int i = 0; i < 7; ++i) {
          st[i] = stats(v[i]);
          summary << "," << num(st[i].median) << "," << num(st[i].min) << "," << num(st[i].max);
        }
        summary << "," << converged << "," << settled << "," << grasped << "," << lost << "\n";
        std::string name = to_string(h->camera);
        if (task == Task::moving) name += std::string("+") + to_string(h->predictor);
        if (h->law == MovingLaw::predictor_feedforward && task == Task::moving) name += " (ff)";
        const std::string grasp_rate = std::to_string(grasped) + "/" + std::to_string(v[0].size());
        if (task == Task::fixed) {
          std::printf("  %-24s %-26s %-26s %-22s %s\n", name.c_str(), cell(st[0], 2).c_str(),
                      cell(st[1], 2).c_str(), cell(st[4], 2).c_str(), grasp_rate.c_str());
        } else {
          const ThesisRow* t = thesis_row(*h);
          std::printf("  %-24s %-11s %-24s %-24s %-24s %-20s %s\n", name.c_str(),
                      t ? num(t->conv, 1).c_str() : "-", cell(st[0], 2).c_str(),
                      (cell(st[2], 0) + (t ? " (" + num(t->track, 0) + ")" : "")).c_str(),
                      cell(st[3], 0).c_str(), cell(st[4], 2).c_str(), grasp_rate.c_str());
        }
        // ω0, v0: the first command, before any prediction. Listed once per sensor when every
        // predictor and every seed gives the same (to 1e-6), else per case.
        speeds.push_back({name, {st[5].median, st[6].median}});
      }
      // ω0, v0 (Table 4.1's speeds at t = 0) come from the first command, before any
      // prediction: one value per sensor unless a predictor or law changes them.
      std::printf("  w0 [deg/s] / v0 [cm/s] at t = 0, median over seeds:");
      for (Camera c : cameras) {
        const std::string cam = to_string(c);
        std::vector<std::pair<std::string, std::pair<double, double>>> mine;
        for (const auto& e : speeds)
          if (e.first.compare(0, cam.size(), cam) == 0) mine.push_back(e);
        bool same = true;
        for (const auto& e : mine)
          same = same && std::abs(e.second.first - mine[0].second.first) < 1e-6 &&
                 std::abs(e.second.second - mine[0].second.second) < 1e-6;
        if (same && !mine.empty()) {
          std::printf(" %s %.1f / %.1f%s;", cam.c_str(), mine[0].second.first,
                      mine[0].second.second,
                      mine.size() > 1 ? " (every predictor and law: equal by construction)" : "");
        } else {
          for (const auto& e : mine)
            std::printf(" %s %.1f / %.1f;", e.first.c_str(), e.second.first, e.second.second);
        }
      }
      std::printf("\n");
    }
  }
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::printf(
      "\nwrote %s/fixed_target.csv, moving_target.csv, summary.csv, trace_index.csv and traces/ "
      "(first seed) "
      "(%zu runs in %.1f s)\n",
      o.out.c_str(), jobs.size(), secs);
  int failed = 0;
  for (const Job& j : jobs) failed += (j.task == Task::moving && !j.run.metrics.grasped) ? 1 : 0;
  if (failed) std::printf("%d moving-target run(s) did not grasp\n", failed);
  return 0;
}
