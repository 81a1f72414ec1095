// all_finite() (core/types.hpp) against std::isfinite, coefficient by coefficient, on values
// drawn as raw bit patterns (every exponent, NaN payloads, ±inf, subnormals, ±0) and on the
// edge values, for double and float, plain matrices and expressions (the check was
// rewritten from Eigen's allFinite() to an exponent-bit loop).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "parallax/core/types.hpp"

namespace {

template <class S, class U>
S from_bits(U u) {
  S v;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

template <class U, class S>
U to_bits(S v) {
  U u;
  std::memcpy(&u, &v, sizeof u);
  return u;
}

template <class S, class U>
void check_scalar_type() {
  using Vec = Eigen::Matrix<S, 7, 1>;
  using Lim = std::numeric_limits<S>;
  const S edges[] = {S(0),
                     -S(0),
                     Lim::min(),
                     Lim::denorm_min(),
                     -Lim::denorm_min(),
                     Lim::max(),
                     -Lim::max(),
                     Lim::infinity(),
                     -Lim::infinity(),
                     Lim::quiet_NaN(),
                     -Lim::quiet_NaN(),
                     Lim::signaling_NaN(),
                     S(1),
                     S(-1)};
  for (S e : edges) {
    for (int at = 0; at < 7; ++at) {
      Vec v = Vec::Constant(S(2));
      v(at) = e;
      EXPECT_EQ(parallax::all_finite(v), static_cast<bool>(std::isfinite(e))) << e << " at " << at;
      // An expression goes through the coefficient loop: the same answer.
      EXPECT_EQ(parallax::all_finite(v * S(1)), static_cast<bool>(std::isfinite(e))) << e;
    }
  }
  std::mt19937_64 gen(11);
  int non_finite = 0;
  for (int k = 0; k < 200000; ++k) {
    Vec v;
    bool expect = true;
    for (int i = 0; i < 7; ++i) {
      // One value in 16 gets the exponent to all ones, so both answers occur often.
      U bits = static_cast<U>(gen());
      if (gen() % 16 == 0) bits |= to_bits<U>(Lim::infinity());
      v(i) = from_bits<S>(bits);
      expect = expect && std::isfinite(v(i));
    }
    non_finite += expect ? 0 : 1;
    ASSERT_EQ(parallax::all_finite(v), expect) << k;
  }
  EXPECT_GT(non_finite, 10000);  // the draw reached the non-finite side often
  // Dynamic size, empty.
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> d(0, 3);
  EXPECT_TRUE(parallax::all_finite(d));
}

TEST(AllFinite, AgreesWithIsfiniteOnEveryKindOfDouble) {
  check_scalar_type<double, std::uint64_t>();
}

TEST(AllFinite, AgreesWithIsfiniteOnEveryKindOfFloat) { check_scalar_type<float, std::uint32_t>(); }

}  // namespace
