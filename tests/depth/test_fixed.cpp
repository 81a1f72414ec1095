#include "parallax/depth/fixed.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(FixedDepth, GivesTheSameDepthToEveryPoint) {
  const parallax::depth::FixedDepth<double> d(1.0);  // the thesis's monocular Z = 1 m
  EXPECT_EQ(d.depth(), 1.0);
  Eigen::Vector4d z;
  d.depths<4>(z);
  EXPECT_EQ(z, Eigen::Vector4d::Constant(1.0));
  const parallax::depth::FixedDepth<float> f(0.5f);
  EXPECT_EQ(f.depth(), 0.5f);
}

TEST(FixedDepth, RejectsNonPositiveOrNonFiniteDepth) {
  for (const double z : {0.0, -1.0, std::nan(""), kInf}) {
    try {
      parallax::depth::FixedDepth<double> d(z);
      ADD_FAILURE() << "no throw for " << z;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("z must be finite and > 0"), std::string::npos);
    }
  }
}

}  // namespace
