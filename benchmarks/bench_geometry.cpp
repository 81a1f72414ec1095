// Geometry microbenchmarks: point interaction, 4-point stereo stacking, triangulation, and each
// pseudo-inverse policy on a 16 × 6 stereo task; float and double.
#include <parallax/parallax.hpp>

#include "bench_common.hpp"

namespace {

template <class S>
parallax::Points<S, 4> target() {
  parallax::Points<S, 4> p;
  p << S(-0.05), S(0.05), S(0.05), S(-0.05), S(-0.05), S(-0.05), S(0.05), S(0.05), S(0.5), S(0.5),
      S(0.55), S(0.55);
  return p;
}

template <class S>
void BM_PointInteraction(benchmark::State& state) {
  S x = S(0.1), y = S(-0.2), z = S(0.8);
  pbench::run_with_worst_case(state, [&] {
    benchmark::DoNotOptimize(x);
    Eigen::Matrix<S, 2, 6> l = parallax::point_interaction(x, y, z);
    benchmark::DoNotOptimize(l.data());
  });
}

template <class S>
void BM_StereoStack4(benchmark::State& state) {
  const auto rig = parallax::StereoRig<S>::verged(S(0.11), S(0.5236));
  parallax::Points<S, 4> pts = target<S>();
  Eigen::Matrix<S, 16, 6> l;
  pbench::run_with_worst_case(state, [&] {
    benchmark::DoNotOptimize(pts.data());
    auto st = parallax::stereo_point_interaction<S, 4>(rig, pts, l);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(l.data());
  });
}

template <class S>
void BM_Triangulate(benchmark::State& state) {
  const auto rig = parallax::StereoRig<S>::verged(S(0.11), S(0.5236));
  parallax::Vec4<S> s;
  (void)rig.project(parallax::Vec3<S>(S(0.02), S(-0.03), S(0.6)), s);
  parallax::Vec2<S> l = s.template head<2>(), r = s.template tail<2>();
  pbench::run_with_worst_case(state, [&] {
    benchmark::DoNotOptimize(l.data());
    auto t = parallax::triangulate(rig, l, r);
    benchmark::DoNotOptimize(t);
  });
}

template <class S, class Policy>
void BM_Pinv16x6(benchmark::State& state) {
  const auto rig = parallax::StereoRig<S>::verged(S(0.11), S(0.5236));
  Eigen::Matrix<S, 16, 6> l;
  (void)parallax::stereo_point_interaction<S, 4>(rig, target<S>(), l);
  Eigen::Matrix<S, 6, 16> p;
  const Policy policy{};
  pbench::run_with_worst_case(state, [&] {
    benchmark::DoNotOptimize(l.data());
    auto info = policy.compute(l, p);
    benchmark::DoNotOptimize(info);
    benchmark::DoNotOptimize(p.data());
  });
}

using parallax::pinv::DampedLeastSquares;
using parallax::pinv::Guarded;
using parallax::pinv::NormalEquations;
using parallax::pinv::Svd;

BENCHMARK_TEMPLATE(BM_PointInteraction, float);
BENCHMARK_TEMPLATE(BM_PointInteraction, double);
BENCHMARK_TEMPLATE(BM_StereoStack4, float);
BENCHMARK_TEMPLATE(BM_StereoStack4, double);
BENCHMARK_TEMPLATE(BM_Triangulate, float);
BENCHMARK_TEMPLATE(BM_Triangulate, double);
BENCHMARK_TEMPLATE(BM_Pinv16x6, float, Svd);
BENCHMARK_TEMPLATE(BM_Pinv16x6, double, Svd);
BENCHMARK_TEMPLATE(BM_Pinv16x6, float, DampedLeastSquares);
BENCHMARK_TEMPLATE(BM_Pinv16x6, double, DampedLeastSquares);
BENCHMARK_TEMPLATE(BM_Pinv16x6, float, Guarded);
BENCHMARK_TEMPLATE(BM_Pinv16x6, double, Guarded);
BENCHMARK_TEMPLATE(BM_Pinv16x6, float, NormalEquations);
BENCHMARK_TEMPLATE(BM_Pinv16x6, double, NormalEquations);

}  // namespace

BENCHMARK_MAIN();
