#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "parallax/depth/fixed.hpp"

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(FixedDepth, GivesTheSameDepthToEveryPoint) {
  const parallax::depth::Fixed d{1.0};  // the thesis's monocular Z = 1 m
  d.validate();
  EXPECT_EQ(d.depth(), 1.0);
  Eigen::Vector4d z;
  d.depths(z);
  EXPECT_EQ(z, Eigen::Vector4d::Constant(1.0));
  const parallax::depth::Fixed f{0.5};
  Eigen::Vector3f zf;
  f.depths(zf);
  EXPECT_EQ(f.depth<float>(), 0.5f);
  EXPECT_EQ(zf, Eigen::Vector3f::Constant(0.5f));
}

TEST(FixedDepth, RejectsNonPositiveOrNonFiniteDepth) {
  for (const double z : {0.0, -1.0, std::nan(""), kInf}) {
    try {
      parallax::depth::Fixed{z}.validate();
      ADD_FAILURE() << "no throw for " << z;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("z must be finite and > 0"), std::string::npos);
    }
  }
}

}  // namespace
