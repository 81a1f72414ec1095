// Helpers of the predictor tests: χ² quantiles and seeded truth simulators, written from the
// model definitions independently of the filters' code paths.
#pragma once

#include <cmath>

#include "test_util.hpp"

namespace ptest {

/// χ²_ν quantile by the Wilson–Hilferty cube-root approximation, accurate to < 0.5 % for the
/// ν ≥ 100 used here; z is the standard normal quantile of the probability.
inline double chi2_quantile(double nu, double z) {
  const double c = 2.0 / (9.0 * nu);
  const double t = 1.0 - c + z * std::sqrt(c);
  return nu * t * t * t;
}
inline constexpr double kZ975 = 1.959963984540054;

/// Standard normal sample vector.
template <int N>
Eigen::Matrix<double, N, 1> normal_vector() {
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = gaussian(1.0);
  return v;
}

/// A sample of N(0, P).
template <int N>
Eigen::Matrix<double, N, 1> sample(const Eigen::Matrix<double, N, N>& p) {
  const Eigen::Matrix<double, N, N> l = p.llt().matrixL();
  return l * normal_vector<N>();
}

}  // namespace ptest
