// No heap allocation: predictors and the feature bank.
#include <gtest/gtest.h>

#include "allocation/counter.hpp"
#include "parallax/parallax.hpp"

namespace {

using ptest_alloc::allocations_in;
template <class S>
class NoAllocationPredict : public ptest_alloc::NoAllocation<S> {};
TYPED_TEST_SUITE(NoAllocationPredict, ptest_alloc::Scalars);

TYPED_TEST(NoAllocationPredict, PredictorsAndTheFeatureBank) {
  using S = TypeParam;
  using namespace parallax;
  using namespace parallax::predict;
  KalmanFilter<ConstantVelocity<S>> kf;
  KalmanFilter<ConstantAcceleration<S>> ca;
  RecursiveLeastSquares<ConstantVelocity<S>> rls;
  ExtendedKalmanFilter<CoordinatedTurn<S>> ekf;
  UnscentedKalmanFilter<CoordinatedTurn<S>> ukf;
  ImmFilter<ConstantVelocity<S>> imm(manoeuvring_pair(S(100), S(5000)));
  ImmFilter<CartesianTurn<S>> turn(turning_pair(S(100), S(10)));
  FeatureBank<ImmFilter<ConstantVelocity<S>>, 4> imm_bank(manoeuvring_pair(S(100), S(5000)));
  FeatureBank<ExtendedKalmanFilter<CoordinatedTurn<S>>, 8> bank;
  typename decltype(bank)::Mask mask;
  mask.fill(true);
  mask[3] = false;
  Eigen::Matrix<S, 2, 8> z = Eigen::Matrix<S, 2, 8>::Constant(S(100));
  S sink = S(0);
  const long n = allocations_in([&] {
    for (int k = 0; k < 50; ++k) {
      const Vec2<S> m(S(100) + S(k), S(50) - S(k));
      const Vec2<S> ego(S(1), S(-2));
      auto step = [&](auto& f) {
        (void)f.predict(S(0.033), ego);
        (void)f.update(m);
        sink += f.position_ahead(S(0.066), ego).x() + f.velocity().y() + f.covariance()(0, 0);
      };
      step(kf);
      step(ca);
      step(rls);
      step(ekf);
      step(ukf);
      step(imm);
      step(turn);
      (void)imm.update(Vec2<S>(S(1e30), S(0)));  // an outlier: rejection path
      (void)kf.update(Vec2<S>(std::numeric_limits<S>::quiet_NaN(), S(0)));  // rejection path
      z.row(0).array() += S(1);
      (void)bank.observe(S(k) * S(0.033), z, mask);
      sink += bank.positions_at(S(k) * S(0.033) + S(0.07)).sum();
      (void)imm_bank.observe(S(k) * S(0.033), z.template leftCols<4>(), {true, true, false, true});
      sink += imm_bank.positions_at(S(k) * S(0.033) + S(0.07)).sum() + imm_bank.velocities().sum();
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(std::isfinite(static_cast<double>(sink)));
}

}  // namespace
