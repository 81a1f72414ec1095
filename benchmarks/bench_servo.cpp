// Servo microbenchmarks: one full 4-point mono step (features → L → L⁺ → law), one full stereo
// step (triangulation, 16 × 6 stacking, pseudo-inverse, law), with and without a predictor
// bank and with each pseudo-inverse policy, the joint-space step on the DENSO arm, and a 10 s
// closed-loop simulation; float and double. Default policies unless named.
#include <parallax/parallax.hpp>

#include "bench_common.hpp"
#include "thesis/experiments.hpp"

namespace {

using namespace parallax;

template <class S>
Points<S, 4> target() {
  Points<S, 4> p;
  p << S(-0.05), S(0.05), S(0.05), S(-0.05), S(-0.04), S(-0.05), S(0.05), S(0.06), S(0.5), S(0.52),
      S(0.55), S(0.5);
  return p;
}

template <class S>
void BM_MonoStep(benchmark::State& state) {
  using MonoServo = servo::Servo<servo::MonoPoints<S, 4>, depth::Fixed>;
  typename MonoServo::Config c;
  Eigen::Matrix<S, 8, 1> s;
  const Points<S, 4> p = target<S>();
  for (int i = 0; i < 4; ++i) s.template segment<2>(2 * i) = p.col(i).template head<2>() / p(2, i);
  c.desired = s * S(1.3);
  MonoServo servo(c);
  S t = S(0);
  pbench::run_with_worst_case(state, [&] {
    t += S(0.001);
    s(0) += S(1e-7);
    Twist<S> v;
    (void)servo.observe(t, s);
    auto st = servo.update(t, v);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(v.data());
  });
}

template <class S, class Predictor, class Law, class Pinv = pinv::Guarded>
void BM_StereoStep(benchmark::State& state) {
  using StereoServo = servo::Servo<servo::StereoPoints<S, 4>, depth::Triangulated,
                                   interaction::Current, Predictor, Law, Pinv>;
  typename StereoServo::Config c;
  c.features.rig = StereoRig<S>::verged(S(0.11), S(0.5236));
  Eigen::Matrix<S, 16, 1> s;
  (void)c.features.rig.project(target<S>(), s);
  c.desired = s * S(1.2);
  StereoServo servo(c);
  S t = S(0);
  pbench::run_with_worst_case(state, [&] {
    t += S(0.001);
    s(0) += S(1e-7);
    Twist<S> v;
    (void)servo.observe(t, s);
    auto st = servo.update(t, v);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(v.data());
  });
}

template <class S>
void BM_JointSpaceStep(benchmark::State& state) {
  const auto arm = robot::denso_vp6242<S>();
  const Pose<S> f_T_s = robot::thesis_flange_T_sensor<S>();
  const auto rig = StereoRig<S>::verged(S(0.11), S(0.5236));
  Eigen::Matrix<S, 16, 6> l;
  (void)stereo_point_interaction<S, 4>(rig, target<S>(), l);
  Eigen::Matrix<S, 16, 1> e = Eigen::Matrix<S, 16, 1>::Constant(S(0.01));
  Eigen::Matrix<S, 6, 1> q;
  q << S(0.1), S(0.3), S(1.6), S(0.05), S(1.1), S(0.2);
  Eigen::Matrix<S, 6, 1> qd;
  const pinv::DampedLeastSquares dls(1e-3, 1e-3);
  pbench::run_with_worst_case(state, [&] {
    q(0) += S(1e-7);
    auto st = robot::joint_space_law(l, e, arm, q, f_T_s, S(1), dls, qd);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(qd.data());
  });
}

using KfBank = predict::Bank<predict::KalmanFilter<predict::ConstantVelocity<double>>>;
using EkfBank = predict::Bank<predict::ExtendedKalmanFilter<predict::CoordinatedTurn<double>>>;

BENCHMARK_TEMPLATE(BM_MonoStep, float);
BENCHMARK_TEMPLATE(BM_MonoStep, double);
BENCHMARK_TEMPLATE(BM_StereoStep, float, predict::None, control::Proportional);
BENCHMARK_TEMPLATE(BM_StereoStep, double, predict::None, control::Proportional);
BENCHMARK_TEMPLATE(BM_StereoStep, double, predict::None, control::ProportionalIntegral);
// Each pseudo-inverse policy inside the same stereo step (the default is pinv::Guarded).
BENCHMARK_TEMPLATE(BM_StereoStep, double, predict::None, control::Proportional, pinv::Svd);
BENCHMARK_TEMPLATE(BM_StereoStep, double, predict::None, control::Proportional,
                   pinv::DampedLeastSquares);
BENCHMARK_TEMPLATE(BM_StereoStep, double, predict::None, control::Proportional,
                   pinv::NormalEquations);
BENCHMARK_TEMPLATE(BM_StereoStep, double, KfBank, control::PredictorFeedForward);
BENCHMARK_TEMPLATE(BM_StereoStep, double, EkfBank, control::PredictorFeedForward);
BENCHMARK_TEMPLATE(BM_JointSpaceStep, float);
BENCHMARK_TEMPLATE(BM_JointSpaceStep, double);

// A 10 s closed-loop simulation at 1 kHz (10 001 control cycles, 300 camera frames): the
// thesis §4.2.2 grasp with a parallel rig and a KF bank (PI law), or a mono camera: servo,
// DENSO kinematics, DLS twist-to-joints, limits, cameras and metrics. One iteration is one
// whole run; the `s_per_cycle` counter is the wall time per simulated control cycle.
void BM_ClosedLoop10s(benchmark::State& state) {
  const auto camera = static_cast<thesis::Camera>(state.range(0));
  thesis::ThesisSetup setup;
  setup.moving_duration = 10;
  thesis::CameraModel cam;
  cam.noise_px = 1;
  cam.quantize = true;
  double grasp = 0;
  for (auto _ : state) {
    const thesis::ThesisRun r = thesis::run_thesis_moving(
        camera, thesis::Kf::id, thesis::MovingLaw::integral, setup, {}, cam);
    grasp += r.metrics.grasp_error_mm;
    benchmark::DoNotOptimize(grasp);
  }
  const double cycles = setup.moving_duration * setup.control_rate + 1;
  // Seconds of wall time per simulated control cycle (printed with an SI prefix, e.g. 12u).
  state.counters["s_per_cycle"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * cycles,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(to_string(camera));
}
BENCHMARK(BM_ClosedLoop10s)
    ->Arg(static_cast<int>(thesis::Camera::mono))
    ->Arg(static_cast<int>(thesis::Camera::parallel))
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
