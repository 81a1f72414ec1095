// Part of parallax_demo: `--from-pixels`, thesis §5.6 in simulation. Every case runs
// twice on the same scene, seed and servo: fed from rendered images through the marker
// detector, and fed the exact projections (no noise, no rounding), so the difference is the
// vision front end's cost. docs/simulation.md, "The §5.6 experiments from images", says what
// the scene is and why; docs/results.md has the tables.
//   - §5.6.1: the fixed target, P law, mono / parallel / verged;
//   - §5.6.2: the randomly moving target, PI law, mono / parallel / verged × KF / EKF / RLS,
//     Table 5.2 beside (its "Stereo" rows are the thesis's tilted rig, here "verged");
//   - the rig calibration error: both rigs, the fixed target and the moving target with the
//     EKF, the right camera turned by --calibration-error-deg about its optical axis, with s*
//     taught by showing and with s* computed from the calibrated model.
#include "demo_from_pixels.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "demo_common.hpp"
#include "thesis/pixels.hpp"

namespace parallax::demo {

namespace {

using namespace parallax::sim;
using namespace parallax::thesis;

struct PixelJob {
  Setting setting;
  Task task;
  Camera camera;
  Predictor predictor;  // raw for the fixed target
  Feed feed;
  double error_deg;
  bool taught;
  unsigned seed;
  PixelRun result;
  std::string error;
};

const char* task_name(Task t) { return t == Task::fixed ? "fixed" : "moving"; }

/// The jobs of one setting and seed, in the CSV's order.
void add_jobs(std::vector<PixelJob>& jobs, Setting s, unsigned seed, double error_deg) {
  for (Feed f : {Feed::exact, Feed::pixels}) {
    for (Camera c : {Camera::mono, Camera::parallel, Camera::verged})
      jobs.push_back({s, Task::fixed, c, Raw::id, f, 0.0, true, seed, {}, {}});
    for (Predictor p : Table52Predictors::ids())
      for (Camera c : {Camera::mono, Camera::parallel, Camera::verged})
        jobs.push_back({s, Task::moving, c, p, f, 0.0, true, seed, {}, {}});
    if (error_deg > 0)
      for (Task t : {Task::fixed, Task::moving})
        for (Camera c : {Camera::parallel, Camera::verged})
          for (bool taught : {true, false})
            jobs.push_back({s,
                            t,
                            c,
                            t == Task::fixed ? Raw::id : Ekf::id,
                            f,
                            error_deg,
                            taught,
                            seed,
                            {},
                            {}});
  }
}

double wz_deg_s(const PixelJob& j) { return j.result.run.metrics.steady_twist(5) * 180 / M_PI; }

/// Whether `j` is the case `h` is (every seed of it).
bool same_case(const PixelJob& j, const PixelJob& h) {
  return j.setting == h.setting && j.task == h.task && j.camera == h.camera &&
         j.predictor == h.predictor && j.feed == h.feed && j.error_deg == h.error_deg &&
         j.taught == h.taught;
}

/// The per-seed values of case `h`: metric `f` of every job of that case.
template <class F>
Stats over_seeds(const std::vector<PixelJob>& jobs, const PixelJob& h, F f) {
  std::vector<double> v;
  for (const PixelJob& j : jobs)
    if (same_case(j, h)) v.push_back(f(j));
  return stats(v);
}

int count_grasped(const std::vector<PixelJob>& jobs, const PixelJob& h) {
  int n = 0;
  for (const PixelJob& j : jobs) n += same_case(j, h) && j.result.run.metrics.grasped ? 1 : 0;
  return n;
}

}  // namespace

int run_from_pixels(const PixelOptions& o) {
  if (!cli::make_dirs("parallax_demo", o.out)) return 1;
  const auto t_start = std::chrono::steady_clock::now();
  PixelSetup px;
  px.method = o.method == "rgb" ? vision::ColorMethod::rgb : vision::ColorMethod::hsv;
  px.render.gain = o.brightness;
  std::vector<Setting> settings;
  if (o.setting != "parallax") settings.push_back(Setting::thesis);
  if (o.setting != "thesis") settings.push_back(Setting::parallax);
  std::vector<PixelJob> jobs;
  for (Setting s : settings)
    for (int k = 0; k < o.seeds; ++k)
      add_jobs(jobs, s, o.first_seed + static_cast<unsigned>(k), o.calibration_error_deg);

  double fixed_d = 0, moving_d = 0;
  try {
    const ThesisSetup setup = pixel_thesis_setup(Setting::parallax, px);
    const CameraModel cam = pixel_camera(px, 1);
    fixed_d = pixel_grasp_distance(Task::fixed, px, setup, cam);
    moving_d = pixel_grasp_distance(Task::moving, px, setup, cam);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "parallax_demo: %s\n", e.what());
    return 1;
  }
  std::printf(
      "Parallax demo --from-pixels: thesis §5.6 on the simulated DENSO VP-6242. Two C270 (Table "
      "5.1, "
      "320 x 240), %.0f cm apart, parallel or verged %.0f deg each; %.0f Hz, %.0f frame(s) of "
      "latency; "
      "%s detector, brightness %.2f, image noise %.0f grey levels; grasp at %.3f m (fixed) / %.3f "
      "m "
      "(moving). %zu runs: %d seed(s) from %u\n",
      px.baseline * 100, px.verged_angle * 180 / M_PI, px.frame_rate, px.latency_frames,
      o.method.c_str(), px.render.gain, px.render.noise, fixed_d, moving_d, jobs.size(), o.seeds,
      o.first_seed);
  run_parallel(
      jobs.size(), o.jobs,
      [&](std::size_t k) {
        PixelJob& j = jobs[k];
        try {
          PixelSetup mine = px;
          mine.calibration_error_deg = j.error_deg;
          mine.taught_desired = j.taught;
          j.result =
              run_pixel_experiment(j.setting, j.task, j.camera, j.predictor, j.feed, j.seed, mine);
        } catch (const std::exception& e) {
          j.error = e.what();
        }
      },
      "parallax_demo --from-pixels");
  for (const PixelJob& j : jobs)
    if (!j.error.empty()) {
      std::fprintf(stderr, "parallax_demo: %s %s %s seed %u: %s\n", to_string(j.setting),
                   task_name(j.task), to_string(j.camera), j.seed, j.error.c_str());
      return 1;
    }

  // Every run.
  std::ofstream runs(o.out + "/pixels_runs.csv");
  runs
      << "setting,seed,task,camera,predictor,feed,calibration_error_deg,desired,convergence_time_s,"
         "settling_time_s,angular_speed_t0_deg_s,linear_speed_t0_cm_s,max_tracking_error_px,"
         "max_tracking_error_after_start_px,grasp_error_mm,grasped,final_error_px,steady_wz_deg_s,"
         "lost_point_frames,stopped_cycles,detection_mean_error_px,detection_max_error_px,"
         "whole_markers_not_found\n";
  for (const PixelJob& j : jobs) {
    const Metrics& m = j.result.run.metrics;
    const FrontEndStats& fe = j.result.front_end;
    const bool px_feed = j.feed == Feed::pixels;
    runs << to_string(j.setting) << "," << j.seed << "," << task_name(j.task) << ","
         << to_string(j.camera) << "," << (j.task == Task::fixed ? "none" : to_string(j.predictor))
         << "," << to_string(j.feed) << "," << j.error_deg << "," << (j.taught ? "taught" : "model")
         << "," << num(m.convergence_time_s) << "," << num(m.settling_time_s) << ","
         << num(m.angular_speed_t0_deg_s) << "," << num(m.linear_speed_t0_cm_s) << ","
         << num(m.max_tracking_error_px) << "," << num(m.max_tracking_error_after_start_px) << ","
         << num(m.grasp_error_mm) << "," << (m.grasped ? 1 : 0) << "," << num(m.final_error_px)
         << "," << num(wz_deg_s(j), 4) << "," << m.lost_point_frames << "," << m.stopped_cycles
         << "," << (px_feed ? num(fe.mean_error_px, 4) : "") << ","
         << (px_feed ? num(fe.max_error_px, 4) : "") << ","
         << (px_feed ? std::to_string(fe.whole_not_found) : "") << "\n";
  }

  // Table 5.2 beside the thesis's, and the fixed target, per setting: median [min, max].
  std::ofstream table(o.out + "/table_5_2.csv");
  table << "setting,camera,predictor,seeds,thesis_convergence_time_s,thesis_angular_speed_t0_deg_s,"
           "thesis_linear_speed_t0_cm_s,thesis_max_tracking_error_px";
  for (const char* feed : {"exact", "pixels"})
    table << "," << feed << "_convergence_time_s," << feed << "_angular_speed_t0_deg_s," << feed
          << "_linear_speed_t0_cm_s," << feed << "_max_tracking_error_px," << feed
          << "_grasped_runs";
  table << ",pixels_detection_mean_error_px\n";
  auto conv = [](const PixelJob& j) { return j.result.run.metrics.convergence_time_s; };
  auto w0 = [](const PixelJob& j) { return j.result.run.metrics.angular_speed_t0_deg_s; };
  auto v0 = [](const PixelJob& j) { return j.result.run.metrics.linear_speed_t0_cm_s; };
  auto track = [](const PixelJob& j) { return j.result.run.metrics.max_tracking_error_px; };
  auto grasp_mm = [](const PixelJob& j) { return j.result.run.metrics.grasp_error_mm; };
  auto det = [](const PixelJob& j) { return j.result.front_end.mean_error_px; };
  for (Setting s : settings) {
    std::printf(
        "\n%s setting, §5.6.2 moving target (PI law), %d seed(s): median [min, max]; 'never': not "
        "within 5 px\n  %-12s %-22s | %-40s | %-40s\n  %-12s %-22s | %-40s | %-40s\n",
        to_string(s), o.seeds, "case", "thesis Table 5.2", "exact projections", "from images", "",
        "conv s / w0 / v0 / track", "conv s, track px, grasped", "conv s, track px, grasped");
    for (const PixelJob& h : jobs) {
      if (h.setting != s || h.seed != o.first_seed || h.task != Task::moving || h.error_deg != 0 ||
          h.feed != Feed::exact)
        continue;
      PixelJob hp = h;
      hp.feed = Feed::pixels;
      const Table52Row* t = table_5_2(h.camera, h.predictor);
      table << to_string(s) << "," << to_string(h.camera) << "," << to_string(h.predictor) << ","
            << o.seeds;
      if (t)
        table << "," << t->convergence_s << "," << t->angular_deg_s << "," << t->linear_cm_s << ","
              << t->max_tracking_px;
      else
        table << ",,,,";
      for (const PixelJob* c : {&h, static_cast<const PixelJob*>(&hp)})
        table << "," << num(over_seeds(jobs, *c, conv).median) << ","
              << num(over_seeds(jobs, *c, w0).median) << "," << num(over_seeds(jobs, *c, v0).median)
              << "," << num(over_seeds(jobs, *c, track).median) << "," << count_grasped(jobs, *c);
      table << "," << num(over_seeds(jobs, hp, det).median, 4) << "\n";
      char thesis[64] = "-";
      if (t)
        std::snprintf(thesis, sizeof thesis, "%.1f / %.0f / %.0f / %.0f", t->convergence_s,
                      t->angular_deg_s, t->linear_cm_s, t->max_tracking_px);
      auto side = [&](const PixelJob& c) {
        return cell(over_seeds(jobs, c, conv), 2) + ", " + cell(over_seeds(jobs, c, track), 0) +
               ", " + std::to_string(count_grasped(jobs, c)) + "/" + std::to_string(o.seeds);
      };
      const std::string name = std::string(to_string(h.camera)) + "+" + to_string(h.predictor);
      std::printf("  %-12s %-22s | %-40s | %-40s\n", name.c_str(), thesis, side(h).c_str(),
                  side(hp).c_str());
    }
    std::printf("  w0 / v0 at t = 0 [deg/s, cm/s], exact | images (median):");
    for (Camera c : {Camera::mono, Camera::parallel, Camera::verged})
      for (const PixelJob& h : jobs)
        if (h.setting == s && h.seed == o.first_seed && h.task == Task::moving &&
            h.error_deg == 0 && h.feed == Feed::exact && h.camera == c && h.predictor == Kf::id) {
          PixelJob hp = h;
          hp.feed = Feed::pixels;
          std::printf(" %s %.1f / %.1f | %.1f / %.1f;", to_string(c),
                      over_seeds(jobs, h, w0).median, over_seeds(jobs, h, v0).median,
                      over_seeds(jobs, hp, w0).median, over_seeds(jobs, hp, v0).median);
        }
    std::printf(
        "\n  §5.6.1 fixed target (P law): first within 5 px [s], grasp error [mm], exact | "
        "images\n");
    for (const PixelJob& h : jobs) {
      if (h.setting != s || h.seed != o.first_seed || h.task != Task::fixed || h.error_deg != 0 ||
          h.feed != Feed::exact)
        continue;
      PixelJob hp = h;
      hp.feed = Feed::pixels;
      std::printf("  %-12s %s, %s | %s, %s\n", to_string(h.camera),
                  cell(over_seeds(jobs, h, conv), 2).c_str(),
                  cell(over_seeds(jobs, h, grasp_mm), 1).c_str(),
                  cell(over_seeds(jobs, hp, conv), 2).c_str(),
                  cell(over_seeds(jobs, hp, grasp_mm), 1).c_str());
    }
  }

  // The calibration error: steady ω_z and the grasp, per rig, task, s* and feed.
  if (o.calibration_error_deg > 0) {
    std::ofstream cal(o.out + "/calibration_error.csv");
    cal << "setting,task,camera,predictor,desired,feed,calibration_error_deg,seeds,steady_wz_deg_s_"
           "median,"
           "steady_wz_deg_s_min,steady_wz_deg_s_max,grasp_error_mm_median,final_error_px_median,"
           "grasped_runs\n";
    auto wz = [](const PixelJob& j) { return wz_deg_s(j); };
    auto final_px = [](const PixelJob& j) { return j.result.run.metrics.final_error_px; };
    for (Setting s : settings) {
      std::printf(
          "\n%s setting, rig calibration error: the right camera turned %.1f deg about its optical "
          "axis; "
          "steady w_z [deg/s] (mean over the last third), grasp error [mm]: median [min, max]\n",
          to_string(s), o.calibration_error_deg);
      for (const PixelJob& h : jobs) {
        if (h.setting != s || h.seed != o.first_seed || h.camera == Camera::mono) continue;
        const bool wanted = (h.task == Task::fixed && h.predictor == Raw::id) ||
                            (h.task == Task::moving && h.predictor == Ekf::id);
        if (!wanted || (h.error_deg == 0 && !h.taught)) continue;
        const Stats w = over_seeds(jobs, h, wz);
        cal << to_string(s) << "," << task_name(h.task) << "," << to_string(h.camera) << ","
            << (h.task == Task::fixed ? "none" : to_string(h.predictor)) << ","
            << (h.taught ? "taught" : "model") << "," << to_string(h.feed) << "," << h.error_deg
            << "," << w.n << "," << num(w.median, 4) << "," << num(w.min, 4) << "," << num(w.max, 4)
            << "," << num(over_seeds(jobs, h, grasp_mm).median) << ","
            << num(over_seeds(jobs, h, final_px).median) << "," << count_grasped(jobs, h) << "\n";
        std::printf("  %-6s %-8s %-6s error %.1f, s* %-6s: w_z %s, grasp %s mm, grasped %d/%d\n",
                    task_name(h.task), to_string(h.camera), to_string(h.feed), h.error_deg,
                    h.error_deg == 0 ? "-" : (h.taught ? "taught" : "model"), cell(w, 3).c_str(),
                    cell(over_seeds(jobs, h, grasp_mm), 1).c_str(), count_grasped(jobs, h), w.n);
      }
    }
  }
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::printf("\nwrote %s/pixels_runs.csv, table_5_2.csv%s (%zu runs in %.1f s)\n", o.out.c_str(),
              o.calibration_error_deg > 0 ? ", calibration_error.csv" : "", jobs.size(), secs);
  return 0;
}

}  // namespace parallax::demo
