// 03 — the main demo: thesis §4.2 on the DENSO VP-6242, closed loop at 1 kHz with 30 Hz cameras.
//   (a) §4.2.1: a fixed target, P law (eq 4.4, λ = 0.4), mono vs parallel vs verged stereo, from
//       the thesis's initial to its desired pixels;
//   (b) §4.2.2: a target on a sinusoid at 2 cm/s, PI law (eq 4.5, λ = 3), the 9 cases
//       mono / parallel / verged × KF / EKF / RLS, then ours: a UKF bank, and the predictor
//       feed-forward law with a KF bank.
// Prints a progress line per run and Table 4.1 with the thesis's numbers beside ours; writes
// CSVs (and per-run traces for scripts/plot_demo.py) to --out DIR (default ./parallax_out).
//
//   parallax_demo [--out DIR] [--duration S] [--fixed-duration S] [--noise PX] [--no-quantize]
//                 [--latency S] [--frame-rate HZ] [--control-rate HZ] [--seed N]
//                 [--mono-depth M] [--integral-gain MU]
#include "cli.hpp"
#include "thesis/experiments.hpp"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace {

using namespace parallax;
using namespace parallax::sim;

struct Options {
  std::string out = "parallax_out";
  ThesisSetup setup;
  CameraModel cam;
};

/// Parses argv into `o`: -1 to go on, else the exit code (0 after --help, 2 on bad input).
int parse(int argc, char** argv, Options& o) {
  o.cam.noise_px = 1.0;
  o.cam.quantize = true;
  bool no_quantize = false;
  cli::Parser cli("parallax_demo",
                  "[--out DIR] [--duration S] [--fixed-duration S] [--noise PX] [--no-quantize] "
                  "[--latency S] [--frame-rate HZ] [--control-rate HZ] [--seed N] [--mono-depth M] "
                  "[--integral-gain MU]",
                  "The thesis's 4.2 in closed loop on the simulated DENSO VP-6242: the fixed target\n"
                  "(mono, parallel, verged) and the moving-target grasp (x KF, EKF, RLS, UKF, and the\n"
                  "predictor feed-forward law). Prints a line per run and Table 4.1 beside the\n"
                  "thesis's, and writes CSVs and traces to --out.");
  cli.text("--out", &o.out, "DIR", "output directory (parents created)");
  cli.number("--duration", &o.setup.moving_duration, "(1, 60]", "s", "moving-target run length");
  cli.number("--fixed-duration", &o.setup.fixed_duration, "(1, 120]", "s", "fixed-target run length");
  cli.number("--noise", &o.cam.noise_px, "[0, 50]", "px", "sigma of the pixel noise");
  cli.flag("--no-quantize", &no_quantize, "do not round pixels to integers");
  cli.number("--latency", &o.cam.latency, "[0, 0.2]", "s", "capture-to-servo latency");
  cli.number("--frame-rate", &o.cam.frame_rate, "[5, 1000]", "Hz", "camera frame rate");
  cli.number("--control-rate", &o.setup.control_rate, "[30, 10000]", "Hz", "servo rate");
  cli.integer("--seed", &o.cam.seed, "[0, 4294967295]", "pixel-noise seed");
  cli.number("--mono-depth", &o.setup.mono_depth, "[0, 10]", "m",
             "the mono servo's constant depth (0: Z* at the grasp pose)");
  cli.number("--integral-gain", &o.setup.integral_gain, "[0, 100]", "1/s^2", "PI law's mu_I");
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;
  if (no_quantize) o.cam.quantize = false;
  if (o.setup.control_rate < o.cam.frame_rate) {
    std::fprintf(stderr, "parallax_demo: --control-rate must be >= --frame-rate\n");
    return 2;
  }
  return -1;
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
    {Camera::mono, Predictor::kf, 4.3, 18, 160, 612},     {Camera::mono, Predictor::ekf, 5, 12, 106, 402},
    {Camera::mono, Predictor::rls, 5.1, 20, 193, 651},    {Camera::parallel, Predictor::kf, 3.5, 4, 28, 36},
    {Camera::parallel, Predictor::ekf, 2.5, 5, 35, 18},   {Camera::parallel, Predictor::rls, 3.6, 11, 127, 124},
    {Camera::verged, Predictor::kf, 6.3, 9, 105, 130},    {Camera::verged, Predictor::ekf, 5.8, 9, 90, 121},
    {Camera::verged, Predictor::rls, 7, 12, 122, 188},
};

const ThesisRow* thesis_row(Camera c, Predictor p, const std::string& law) {
  if (law != "pi") return nullptr;
  for (const ThesisRow& r : kTable41)
    if (r.camera == c && r.predictor == p) return &r;
  return nullptr;
}

std::string num(double v, int digits = 2) {
  if (!std::isfinite(v)) return "inf";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const int rc = parse(argc, argv, o); rc >= 0) return rc;
  if (!cli::make_dirs("parallax_demo", o.out + "/traces")) return 1;
  const auto t_start = std::chrono::steady_clock::now();
  const Camera cameras[] = {Camera::mono, Camera::parallel, Camera::verged};
  const int total = 4 + 3 * 5;
  int done = 0;
  std::printf("Parallax demo: thesis §4.2 on the DENSO VP-6242 (control %.0f Hz, cameras %.0f Hz, "
              "noise %.1f px%s, latency %.0f ms, seed %u)\n\n",
              o.setup.control_rate, o.cam.frame_rate, o.cam.noise_px,
              o.cam.quantize ? " + quantization" : "", o.cam.latency * 1000, o.cam.seed);

  // (a) §4.2.1, fixed target.
  std::printf("(a) §4.2.1 fixed target, P law λ = %.2f, %.0f s\n", o.setup.fixed_gain, o.setup.fixed_duration);
  std::ofstream fixed_csv(o.out + "/fixed_target.csv");
  fixed_csv << "camera,depth,law,gain,convergence_time_s,angular_speed_t0_deg_s,linear_speed_t0_cm_s,"
               "settling_time_s,final_error_px,grasp_error_mm,grasped,grasp_distance_m,grasp_backoff_m,"
               "limit_events,stopped_cycles\n";
  std::vector<ThesisRun> fixed_runs;
  struct FixedCase {
    Camera camera;
    double mono_depth;
    const char* name;
  };
  const FixedCase fixed_cases[] = {{Camera::mono, o.setup.mono_depth, "mono"},
                                   {Camera::mono, 1.0, "mono_z1m"},
                                   {Camera::parallel, 0, "parallel"},
                                   {Camera::verged, 0, "verged"}};
  for (const FixedCase& fc : fixed_cases) {
    ThesisSetup s = o.setup;
    s.mono_depth = fc.mono_depth;
    const ThesisRun r = run_thesis_fixed(fc.camera, s, o.cam, ArmModel(), true, 20);
    const Metrics& m = r.metrics;
    const Scenario sc = thesis_fixed_scenario(fc.camera, s, o.cam);
    const std::string depth = fc.camera != Camera::mono
                                  ? "triangulated"
                                  : "fixed " + num(fc.mono_depth > 0 ? fc.mono_depth : sim::detail::desired_depth(sc), 3) + " m";
    std::printf("  [%2d/%d] %-9s depth %-14s within 5 px at %6s s, settled at %6s s  v0 %5.1f cm/s  w0 %5.1f deg/s  grasp error %.2f mm%s\n",
                ++done, total, fc.name, depth.c_str(), num(m.convergence_time_s).c_str(),
                num(m.settling_time_s).c_str(),
                m.linear_speed_t0_cm_s, m.angular_speed_t0_deg_s, m.grasp_error_mm,
                m.limits_respected ? "" : "  JOINT LIMIT CROSSED");
    fixed_csv << to_string(fc.camera) << "," << depth << ",p," << s.fixed_gain << ","
              << num(m.convergence_time_s, 3) << "," << num(m.angular_speed_t0_deg_s, 3) << ","
              << num(m.linear_speed_t0_cm_s, 3) << "," << num(m.settling_time_s, 3) << ","
              << num(m.final_error_px, 3) << "," << num(m.grasp_error_mm, 3) << ","
              << (m.grasped ? 1 : 0) << "," << num(r.grasp_distance_m, 4) << ","
              << num(r.grasp_backoff_m, 4) << "," << m.limit_events << "," << m.stopped_cycles << "\n";
    write_trace(o.out + "/traces/fixed_" + fc.name + ".csv", r);
  }

  // (b) §4.2.2, moving target.
  std::printf("\n(b) §4.2.2 moving target (sinusoid, %.0f cm/s), λ = %.1f, %.0f s\n",
              o.setup.target_speed * 100, o.setup.moving_gain, o.setup.moving_duration);
  std::ofstream moving_csv(o.out + "/moving_target.csv");
  moving_csv << "camera,predictor,law,convergence_time_s,angular_speed_t0_deg_s,linear_speed_t0_cm_s,"
                "max_tracking_error_px,rms_tracking_error_px,grasp_error_mm,grasped,grasp_time_s,"
                "settling_time_s,steady_error_px,final_error_px,"
                "grasp_distance_m,grasp_backoff_m,limit_events,stopped_cycles,"
                "thesis_convergence_time_s,thesis_angular_speed_t0_deg_s,thesis_linear_speed_t0_cm_s,"
                "thesis_max_tracking_error_px\n";
  struct MovingCase {
    Predictor p;
    MovingLaw l;
  };
  const MovingCase moving_cases[] = {{Predictor::kf, MovingLaw::integral},
                                     {Predictor::ekf, MovingLaw::integral},
                                     {Predictor::rls, MovingLaw::integral},
                                     {Predictor::ukf, MovingLaw::integral},
                                     {Predictor::kf, MovingLaw::predictor_feedforward}};
  std::vector<ThesisRun> runs;
  for (const MovingCase& mc : moving_cases) {
    for (Camera c : cameras) {
      ThesisRun r = run_thesis_moving(c, mc.p, mc.l, o.setup, PredictorTuning(), o.cam, ArmModel(), true, 20);
      const Metrics& m = r.metrics;
      std::printf("  [%2d/%d] %-8s %-3s %-12s within 5 px at %6s s  error late %5.1f px  max tracking %6.1f px  grasp %s (%.2f mm)\n",
                  ++done, total, to_string(c), to_string(mc.p), r.law.c_str(),
                  num(m.convergence_time_s).c_str(), m.steady_error_px, m.max_tracking_error_px,
                  m.grasped ? "yes" : "NO ", m.grasp_error_mm);
      const ThesisRow* t = thesis_row(c, mc.p, r.law);
      moving_csv << to_string(c) << "," << to_string(mc.p) << "," << r.law << ","
                 << num(m.convergence_time_s, 3) << "," << num(m.angular_speed_t0_deg_s, 3) << ","
                 << num(m.linear_speed_t0_cm_s, 3) << "," << num(m.max_tracking_error_px, 3) << ","
                 << num(m.rms_tracking_error_px, 3) << "," << num(m.grasp_error_mm, 3) << ","
                 << (m.grasped ? 1 : 0) << "," << num(m.grasp_time_s, 3) << ","
                 << num(m.settling_time_s, 3) << "," << num(m.steady_error_px, 3) << ","
                 << num(m.final_error_px, 3) << "," << num(r.grasp_distance_m, 4) << "," << num(r.grasp_backoff_m, 4) << ","
                 << m.limit_events << "," << m.stopped_cycles;
      if (t)
        moving_csv << "," << t->conv << "," << t->w0 << "," << t->v0 << "," << t->track << "\n";
      else
        moving_csv << ",,,,\n";
      write_trace(o.out + "/traces/moving_" + std::string(to_string(c)) + "_" + to_string(mc.p) +
                      "_" + r.law + ".csv",
                  r);
      r.trace.clear();
      runs.push_back(std::move(r));
    }
  }

  // Table 4.1 beside ours.
  std::printf("\nTable 4.1 (thesis | Parallax). conv: to 5 px [s]; w0, v0: sensor speed at t = 0 "
              "[deg/s, cm/s]; track: max tracking error [px]; grasp [mm]\n");
  std::printf("  %-26s %13s %13s %13s %15s %8s\n", "case", "conv", "w0", "v0", "track", "grasp");
  std::vector<const ThesisRun*> ordered;  // the thesis's order: by sensor, then predictor
  for (Camera c : cameras)
    for (const ThesisRun& r : runs)
      if (r.camera == c) ordered.push_back(&r);
  for (const ThesisRun* rp : ordered) {
    const ThesisRun& r = *rp;
    const ThesisRow* t = thesis_row(r.camera, r.predictor, r.law);
    const Metrics& m = r.metrics;
    const std::string name = std::string(to_string(r.camera)) + "+" + to_string(r.predictor) +
                             (r.law == "pi" ? "" : " (" + r.law + ")");
    auto cell = [&](double thesis, double ours, int w, int digits) {
      const std::string a = t ? num(thesis, digits) : "-";
      const std::string b = num(ours, digits);
      char buf[64];
      std::snprintf(buf, sizeof buf, "%*s | %-*s", w, a.c_str(), w, b.c_str());
      return std::string(buf);
    };
    std::printf("  %-26s %s %s %s %s %8.2f\n", name.c_str(),
                cell(t ? t->conv : 0, m.convergence_time_s, 5, 1).c_str(),
                cell(t ? t->w0 : 0, m.angular_speed_t0_deg_s, 5, 0).c_str(),
                cell(t ? t->v0 : 0, m.linear_speed_t0_cm_s, 5, 0).c_str(),
                cell(t ? t->track : 0, m.max_tracking_error_px, 6, 0).c_str(), m.grasp_error_mm);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::printf("\nwrote %s/fixed_target.csv, %s/moving_target.csv and %s/traces/ (%d runs in %.1f s)\n",
              o.out.c_str(), o.out.c_str(), o.out.c_str(), done, secs);
  int failed = 0;
  for (const ThesisRun& r : runs) failed += r.metrics.grasped ? 0 : 1;
  if (failed) std::printf("%d moving-target run(s) did not grasp\n", failed);
  return 0;
}
