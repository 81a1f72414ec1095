// Generators of hostile inputs for the hostile-input property tests: values a careless or hostile
// integrator passes — NaN, ±inf, the largest and smallest finite doubles, denormals, negative
// zero, huge and tiny magnitudes — mixed with ordinary ones, from a seeded generator.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace hostile {

/// One hostile double: a third ordinary (|x| ≤ 10), the rest drawn from the edge cases and
/// from magnitudes spread over the whole exponent range, either sign.
inline double scalar(std::mt19937_64& g) {
  using L = std::numeric_limits<double>;
  const int kind = static_cast<int>(g() % 15);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  switch (kind) {
    case 0:
      return L::quiet_NaN();
    case 1:
      return L::infinity();
    case 2:
      return -L::infinity();
    case 3:
      return (g() % 2 ? 1 : -1) * L::max();
    case 4:
      return (g() % 2 ? 1 : -1) * L::denorm_min();
    case 5:
      return (g() % 2 ? 1 : -1) * L::min();
    case 6:
      return -0.0;
    case 7:
    case 8:
      return u(g) * std::ldexp(1.0, static_cast<int>(g() % 2098) - 1074);  // any exponent
    case 9:
      return u(g) * 1e-9;
    default:
      return 10.0 * u(g);
  }
}

/// A hostile 64-bit time near `now`: mostly close to it (ms to s either side), sometimes far
/// (hours, 1.7e18 ns realtime-like), sometimes INT64_MIN / INT64_MAX or any 64-bit value.
inline std::int64_t time_value(std::mt19937_64& g, std::int64_t now) {
  using L = std::numeric_limits<std::int64_t>;
  const int kind = static_cast<int>(g() % 10);
  const auto sat_add = [](std::int64_t a, std::int64_t b) {
    if (b > 0 && a > L::max() - b) return L::max();
    if (b < 0 && a < L::min() - b) return L::min();
    return a + b;
  };
  switch (kind) {
    case 0:
      return L::min();
    case 1:
      return L::max();
    case 2:
      return static_cast<std::int64_t>(g());
    case 3:
      return 1'700'000'000'000'000'000 + static_cast<std::int64_t>(g() % 1'000'000'000);
    case 4:
      return sat_add(now, static_cast<std::int64_t>(g() % 7'200'000'000'000) - 3'600'000'000'000);
    default:
      return sat_add(now, static_cast<std::int64_t>(g() % 200'000'000) - 100'000'000);
  }
}

/// A hostile fixed-size vector: each coefficient ordinary with probability `p_ok`, else
/// `scalar()`.
template <int N>
Eigen::Matrix<double, N, 1> vector(std::mt19937_64& g, double scale = 1.0, double p_ok = 0.5) {
  Eigen::Matrix<double, N, 1> v;
  std::uniform_real_distribution<double> u(-1.0, 1.0), coin(0.0, 1.0);
  for (int i = 0; i < N; ++i) v(i) = coin(g) < p_ok ? scale * u(g) : scalar(g);
  return v;
}

inline Eigen::Matrix<double, 6, 1> joints(std::mt19937_64& g) { return vector<6>(g, 1.0, 0.6); }

}  // namespace hostile
