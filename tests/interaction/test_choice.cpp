#include <gtest/gtest.h>

#include "parallax/interaction/choice.hpp"

namespace {

TEST(InteractionChoice, SelectsCurrentDesiredOrTheirMean) {
  const Eigen::Matrix<double, 8, 6> l = Eigen::Matrix<double, 8, 6>::Constant(2.0);
  const Eigen::Matrix<double, 8, 6> ld = Eigen::Matrix<double, 8, 6>::Constant(4.0);
  Eigen::Matrix<double, 8, 6> out;
  parallax::interaction::Current::select(l, ld, out);
  EXPECT_EQ(out, l);
  parallax::interaction::Desired::select(l, ld, out);
  EXPECT_EQ(out, ld);
  parallax::interaction::Mean::select(l, ld, out);
  EXPECT_TRUE(out.isApproxToConstant(3.0));
  using M4 = Eigen::Matrix<float, 4, 6>;
  const M4 one = M4::Constant(1.0f), two = M4::Constant(2.0f);
  M4 of;
  parallax::interaction::Mean::select(one, two, of);
  EXPECT_TRUE(of.isApproxToConstant(1.5f));
  static_assert(parallax::interaction::Current::kNeedsCurrent &&
                !parallax::interaction::Current::kNeedsDesired);
  static_assert(!parallax::interaction::Desired::kNeedsCurrent &&
                parallax::interaction::Desired::kNeedsDesired);
  static_assert(parallax::interaction::Mean::kNeedsCurrent &&
                parallax::interaction::Mean::kNeedsDesired);
}

}  // namespace
