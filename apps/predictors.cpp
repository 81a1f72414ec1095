// 02 — predictors: a target's image point on the thesis's sinusoidal path (2 cm/s), on a
// circle (a coordinated turn) and on a random smooth manoeuvre, seen at 30 Hz with 5 px noise
// and one frame of latency. Each predictor forecasts one frame ahead of the measurement's
// arrival; the table gives the RMS and maximum forecast error against the truth.
//
//   parallax_predictors [--out DIR] [--seed N] [--noise PX] [--rate HZ] [--latency FRAMES]
//
// With --out, writes DIR/prediction_errors.csv (trajectory,predictor,rms_px,max_px) and one
// per-step trace per trajectory, DIR/prediction_trace_<trajectory>.csv.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "cli.hpp"
#include "thesis/prediction_experiment.hpp"

int main(int argc, char** argv) {
  using namespace parallax::thesis;
  PredictionSetup setup;
  std::string out_dir;
  cli::Parser cli(
      "parallax_predictors", "[--out DIR] [--seed N] [--noise PX] [--rate HZ] [--latency FRAMES]",
      "Forecasts a target's image point one frame ahead of the measurement's arrival with\n"
      "every predictor, on the thesis's sinusoid, a circle and a random manoeuvre, and\n"
      "prints the RMS and maximum forecast error against the truth.");
  cli.text("--out", &out_dir, "DIR",
           "write DIR/prediction_errors.csv and per-trajectory traces (parents created)");
  cli.integer("--seed", &setup.seed, "[0, 4294967295]", "random seed (noise, manoeuvre)");
  cli.number("--noise", &setup.noise_px, "(0, 1000]", "px", "sigma of the pixel noise");
  cli.number("--rate", &setup.frame_rate, "(0, 1000]", "Hz", "camera frame rate");
  cli.integer("--latency", &setup.latency_frames, "[0, 100]", "latency in frames");
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;

  const ImagePath paths[] = {sinusoid_path(), circle_path(), manoeuvre_path(setup.seed)};
  std::printf(
      "one-frame-ahead forecast error [px], %.0f Hz, %.1f px noise, %d frame(s) latency, "
      "seed %u\n\n",
      setup.frame_rate, setup.noise_px, setup.latency_frames, setup.seed);
  std::printf("%-10s %-5s %10s %10s\n", "trajectory", "pred", "rms_px", "max_px");
  FILE* summary = nullptr;
  if (!out_dir.empty()) {
    if (!cli::make_dirs("parallax_predictors", out_dir)) return 1;
    summary = std::fopen((out_dir + "/prediction_errors.csv").c_str(), "w");
    if (!summary) {
      std::fprintf(stderr, "parallax_predictors: cannot write in %s\n", out_dir.c_str());
      return 1;
    }
    std::fprintf(summary, "trajectory,predictor,rms_px,max_px\n");
  }
  for (const ImagePath& path : paths) {
    const PredictionRun run = run_prediction(path, setup);
    for (std::size_t p = 0; p < run.predictors.size(); ++p) {
      const char* name = to_string(run.predictors[p]);
      std::printf("%-10s %-5s %10.3f %10.3f\n", path.name.c_str(), name, run.score[p].rms,
                  run.score[p].max);
      if (summary)
        std::fprintf(summary, "%s,%s,%.6f,%.6f\n", path.name.c_str(), name, run.score[p].rms,
                     run.score[p].max);
    }
    std::printf("\n");
    if (!out_dir.empty()) {
      const std::string file = out_dir + "/prediction_trace_" + path.name + ".csv";
      FILE* f = std::fopen(file.c_str(), "w");
      if (!f) {
        std::fprintf(stderr, "parallax_predictors: cannot write %s\n", file.c_str());
        return 1;
      }
      std::fprintf(f, "t_arrival,t_target,true_x,true_y,meas_x,meas_y");
      for (const Predictor p : run.predictors) {
        const char* n = to_string(p);
        std::fprintf(f, ",%s_x,%s_y", n, n);
      }
      std::fprintf(f, "\n");
      for (const PredictionSample& s : run.trace) {
        std::fprintf(f, "%.6f,%.6f,%.4f,%.4f,%.4f,%.4f", s.t_arrival, s.t_target, s.truth.x(),
                     s.truth.y(), s.measurement.x(), s.measurement.y());
        for (const auto& q : s.forecast) std::fprintf(f, ",%.4f,%.4f", q.x(), q.y());
        std::fprintf(f, "\n");
      }
      std::fclose(f);
    }
  }
  if (summary) {
    std::fclose(summary);
    std::printf("wrote %s/prediction_errors.csv and prediction_trace_*.csv\n", out_dir.c_str());
  }
  return 0;
}
