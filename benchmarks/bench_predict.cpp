// Predictor microbenchmarks: one predict + update per filter, and a bank of 8 points (a
// 4-point stereo target) observed once and queried once ahead; float and double.
#include <parallax/predict/ekf.hpp>
#include <parallax/predict/feature_bank.hpp>
#include <parallax/predict/kalman.hpp>
#include <parallax/predict/rls.hpp>
#include <parallax/predict/ukf.hpp>

#include "bench_common.hpp"

namespace {

using namespace parallax::predict;

template <class F>
void BM_PredictUpdate(benchmark::State& state) {
  using S = typename F::Scalar;
  F f;
  parallax::Vec2<S> z(S(100), S(100));
  f.reset(z);
  int k = 0;
  pbench::run_with_worst_case(state, [&] {
    z.x() += S(1);
    z.y() += S((++k % 3) - 1);
    auto a = f.predict(S(1) / S(30));
    auto b = f.update(z);
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
    benchmark::DoNotOptimize(f.state().data());
  });
}

template <class F>
void BM_Bank8(benchmark::State& state) {
  using S = typename F::Scalar;
  FeatureBank<F, 8> bank;
  typename FeatureBank<F, 8>::Mask all;
  all.fill(true);
  Eigen::Matrix<S, 2, 8> z;
  for (int i = 0; i < 8; ++i) z.col(i) << S(100 + 20 * i), S(300 - 10 * i);
  S t = S(0);
  pbench::run_with_worst_case(state, [&] {
    t += S(1) / S(30);
    z.row(0).array() += S(1);
    auto st = bank.observe(t, z, all);
    Eigen::Matrix<S, 2, 8> ahead = bank.positions_at(t + S(0.07));
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(ahead.data());
  });
}

BENCHMARK_TEMPLATE(BM_PredictUpdate, KalmanFilter<ConstantVelocity<float>>);
BENCHMARK_TEMPLATE(BM_PredictUpdate, KalmanFilter<ConstantVelocity<double>>);
BENCHMARK_TEMPLATE(BM_PredictUpdate, KalmanFilter<ConstantAcceleration<double>>);
BENCHMARK_TEMPLATE(BM_PredictUpdate, RecursiveLeastSquares<ConstantVelocity<float>>);
BENCHMARK_TEMPLATE(BM_PredictUpdate, RecursiveLeastSquares<ConstantVelocity<double>>);
BENCHMARK_TEMPLATE(BM_PredictUpdate, ExtendedKalmanFilter<CoordinatedTurn<float>>);
BENCHMARK_TEMPLATE(BM_PredictUpdate, ExtendedKalmanFilter<CoordinatedTurn<double>>);
BENCHMARK_TEMPLATE(BM_PredictUpdate, UnscentedKalmanFilter<CoordinatedTurn<float>>);
BENCHMARK_TEMPLATE(BM_PredictUpdate, UnscentedKalmanFilter<CoordinatedTurn<double>>);
BENCHMARK_TEMPLATE(BM_Bank8, KalmanFilter<ConstantVelocity<float>>);
BENCHMARK_TEMPLATE(BM_Bank8, KalmanFilter<ConstantVelocity<double>>);
BENCHMARK_TEMPLATE(BM_Bank8, RecursiveLeastSquares<ConstantVelocity<double>>);
BENCHMARK_TEMPLATE(BM_Bank8, ExtendedKalmanFilter<CoordinatedTurn<double>>);
BENCHMARK_TEMPLATE(BM_Bank8, UnscentedKalmanFilter<CoordinatedTurn<double>>);

}  // namespace

BENCHMARK_MAIN();
