#include <gtest/gtest.h>

#include "parallax/sim/target_motion.hpp"

namespace {

using parallax::sim::TargetMotion;
using V3 = Eigen::Vector3d;

// Speed measured by finite differences of the position, independent of the reported velocity.
double fd_speed(const TargetMotion& m, double t) {
  const double h = 1e-3;
  return (m.state(t + h).position - m.state(t - h).position).norm() / (2 * h);
}

TEST(TargetMotion, SinusoidTravelsAtTheThesisSpeedAlongTheCurve) {
  const TargetMotion m = TargetMotion::sinusoid(V3(0.3, 0, 0.1), 0.02);  // 2 cm/s (§4.2.2)
  for (double t = 1; t < 60; t += 3.7) {
    EXPECT_NEAR(fd_speed(m, t), 0.02, 2e-5) << t;  // 0.1 % (the 1 ms sampling)
    EXPECT_NEAR(m.state(t).velocity.norm(), 0.02, 2e-5) << t;
  }
  // It oscillates sideways by the amplitude and stays in its plane.
  double ymax = 0;
  for (double t = 0; t < 60; t += 0.01) ymax = std::max(ymax, m.state(t).position.y());
  EXPECT_NEAR(ymax, 0.04, 1e-4);
  EXPECT_NEAR(m.state(30).position.z(), 0.1, 1e-12);
}

TEST(TargetMotion, CircleConstantVelocityAndFixed) {
  const TargetMotion c = TargetMotion::circle(V3(0, 0, 0), 0.1, 0.05);
  EXPECT_LT(c.state(0).position.norm(), 1e-12);  // starts where it is told
  EXPECT_NEAR(fd_speed(c, 3.3), 0.05, 1e-6);
  EXPECT_NEAR((c.state(2 * M_PI * 0.1 / 0.05).position).norm(), 0.0, 1e-9);  // one lap
  EXPECT_NEAR(
      (c.state(1.0).velocity - (c.state(1.0 + 1e-6).position - c.state(1.0 - 1e-6).position) / 2e-6)
          .norm(),
      0, 1e-6);
  const TargetMotion v = TargetMotion::constant_velocity(V3(1, 2, 3), V3(0.01, 0, -0.02));
  EXPECT_TRUE(v.state(10).position.isApprox(V3(1.1, 2, 2.8)));
  const TargetMotion f = TargetMotion::fixed(V3(0.4, 0.1, 0));
  EXPECT_EQ(f.state(100).position, V3(0.4, 0.1, 0));
  EXPECT_TRUE(f.state(100).velocity.isZero());
  EXPECT_EQ(f.state(std::nan("")).position, V3(0.4, 0.1, 0));  // bad time: the start
}

TEST(TargetMotion, RandomSmoothIsSeededSmoothAndPlanar) {
  const TargetMotion a = TargetMotion::random_smooth(V3(0, 0, 0), 0.03, 5);
  const TargetMotion b = TargetMotion::random_smooth(V3(0, 0, 0), 0.03, 5);
  const TargetMotion c = TargetMotion::random_smooth(V3(0, 0, 0), 0.03, 6);
  EXPECT_EQ(a.state(17.3).position, b.state(17.3).position);
  EXPECT_NE(a.state(17.3).position, c.state(17.3).position);
  double vmax = 0, amax = 0;
  for (double t = 0.01; t < 60; t += 0.01) {
    vmax = std::max(vmax, a.state(t).velocity.norm());
    amax = std::max(amax, (a.state(t + 0.01).velocity - a.state(t).velocity).norm() / 0.01);
    EXPECT_EQ(a.state(t).position.z(), 0.0);
  }
  EXPECT_LT(vmax, 0.1);  // a few times the typical speed at most
  EXPECT_LT(amax, 0.2);  // smooth: bounded acceleration [m/s²]
}

TEST(TargetMotion, BadParametersThrow) {
  EXPECT_THROW(TargetMotion::circle(V3::Zero(), 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(TargetMotion::sinusoid(V3::Zero(), -1.0), std::invalid_argument);
  EXPECT_THROW(TargetMotion::constant_velocity(V3::Zero(), V3(std::nan(""), 0, 0)),
               std::invalid_argument);
}

}  // namespace
