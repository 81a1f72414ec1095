// Worst-case latency of the full stereo 4-point step: N cycles (default 10⁶) of
// observe + update (+ set_executed_twist) of the default stereo servo (verged rig, triangulated
// depth, current L, no predictor, P law, pinv::Guarded), each timed alone with
// std::chrono::steady_clock. Prints mean, p50, p99, p99.9 and max per cycle [ns]. The times include
// the clock's own ≈ 25 ns; max on a shared virtual machine is dominated by preemption, not by the
// code.
//
//   latency_stereo [--cycles N] [--predictor none|kf]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <parallax/parallax.hpp>
#include <string>
#include <vector>

namespace {

using namespace parallax;

template <class ServoT>
int run(long cycles, const char* label) {
  typename ServoT::Config c;
  c.features.rig = StereoRig<double>::verged(0.11, 30 * M_PI / 180);
  Points<double, 4> target;  // a 5 cm square 0.12 m ahead: both cameras see it
  target << -0.025, 0.025, -0.025, 0.025, -0.025, -0.025, 0.025, 0.025, 0.12, 0.12, 0.12, 0.12;
  Eigen::Matrix<double, 16, 1> s, sd;
  (void)c.features.rig.project(target, s);
  Points<double, 4> goal = target;
  goal.row(2).array() = 0.1;
  (void)c.features.rig.project(goal, sd);
  c.desired = sd;
  ServoT servo(c);
  std::vector<double> ns(static_cast<std::size_t>(cycles));  // allocated before timing
  double t = 0, sign = 1;
  Twist<double> v;
  int bad = 0;
  auto step = [&] {
    t += 1e-3;
    s(0) += sign * 1e-7;
    sign = -sign;
    (void)servo.observe(t, s);
    if (servo.update(t, v) != Status::ok || !v.allFinite()) ++bad;
    // The camera of this harness does not move: the executed twist is zero (the predictors
    // then see a static target, as the features are).
    (void)servo.set_executed_twist(Twist<double>::Zero());
  };
  for (int i = 0; i < 10000; ++i) step();  // warm caches and the predictor
  for (long i = 0; i < cycles; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    step();
    const auto t1 = std::chrono::steady_clock::now();
    ns[static_cast<std::size_t>(i)] = std::chrono::duration<double, std::nano>(t1 - t0).count();
  }
  const double mean = std::accumulate(ns.begin(), ns.end(), 0.0) / static_cast<double>(cycles);
  std::sort(ns.begin(), ns.end());
  auto pct = [&](double p) {
    const auto k = static_cast<std::size_t>(p * static_cast<double>(cycles - 1));
    return ns[k];
  };
  std::printf(
      "latency_stereo (%s): %ld cycles  mean %.0f ns  p50 %.0f ns  p99 %.0f ns  "
      "p99.9 %.0f ns  max %.0f ns\n",
      label, cycles, mean, pct(0.5), pct(0.99), pct(0.999), ns.back());
  if (bad != 0) {
    std::fprintf(stderr, "latency_stereo: %d cycles did not give an ok, finite twist\n", bad);
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  long cycles = 1000000;
  std::string predictor = "none";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--cycles") == 0 && i + 1 < argc) {
      char* end = nullptr;
      cycles = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || cycles < 1 || cycles > 100000000) {
        std::fprintf(stderr, "latency_stereo: --cycles %s: must be an integer in [1, 1e8]\n",
                     argv[i]);
        return 2;
      }
    } else if (std::strcmp(argv[i], "--predictor") == 0 && i + 1 < argc) {
      predictor = argv[++i];
      if (predictor != "none" && predictor != "kf") {
        std::fprintf(stderr, "latency_stereo: --predictor %s: must be none or kf\n",
                     predictor.c_str());
        return 2;
      }
    } else {
      std::fprintf(stderr, "usage: latency_stereo [--cycles N] [--predictor none|kf]\n");
      return 2;
    }
  }
  using Plain = servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated>;
  using WithKf =
      servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated, interaction::Current,
                   predict::Bank<predict::KalmanFilter<predict::ConstantVelocity<double>>>,
                   control::PredictorFeedForward>;
  return predictor == "kf" ? run<WithKf>(cycles, "KF bank + predictor feed-forward")
                           : run<Plain>(cycles, "P law, no predictor");
}
