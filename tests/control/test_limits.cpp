#include "parallax/control/limits.hpp"
#include "parallax/robot/denso_vp6242.hpp"
#include "test_util.hpp"

namespace {

using namespace parallax;
using namespace parallax::control;
using J6 = Eigen::Matrix<double, 6, 1>;

robot::JointLimits<double, 6> denso_limits() {
  const auto r = robot::denso_vp6242<double>();
  robot::JointLimits<double, 6> l;
  l.lower = r.lower();
  l.upper = r.upper();
  l.max_velocity = r.max_velocity();
  l.max_acceleration = J6::Constant(4.0);
  l.validate();
  return l;
}

double nasty() {
  const double pool[] = {std::nan(""), INFINITY, -INFINITY, 0.0, 1e300, -1e300, 1e-300};
  const int k = static_cast<int>(ptest::uniform(0, 14));
  return k < 7 ? pool[k] : ptest::uniform(-10, 10);
}

TEST(JointLimits, AMillionRandomStatesNeverGiveANonFiniteOrTooFastCommand) {
  const auto lim = denso_limits();
  J6 q, qd, prev, out;
  for (int i = 0; i < 1000000; ++i) {
    for (int k = 0; k < 6; ++k) {
      q(k) = i % 3 == 0 ? nasty() : ptest::uniform(lim.lower(k) - 0.2, lim.upper(k) + 0.2);
      qd(k) = nasty();
      prev(k) = i % 5 == 0 ? nasty() : ptest::uniform(-1, 1);
    }
    const double dt = i % 97 == 0 ? nasty() : ptest::uniform(1e-4, 0.02);
    (void)lim.limit(q, qd, prev, dt, out);
    ASSERT_TRUE(out.allFinite()) << i;
    ASSERT_TRUE((out.cwiseAbs().array() <= lim.max_velocity.array() + 1e-12).all()) << i;
  }
}

TEST(JointLimits, BrakingNeverCrossesAPositionLimit) {
  const auto lim = denso_limits();
  for (int run = 0; run < 200; ++run) {
    J6 q;
    for (int k = 0; k < 6; ++k) q(k) = ptest::uniform(lim.lower(k) + 0.01, lim.upper(k) - 0.01);
    J6 v = J6::Zero();
    const double dt = ptest::uniform(0.001, 0.01);
    const J6 push = J6::Constant(run % 2 ? 5.0 : -5.0);  // drive every joint into its limit
    for (int step = 0; step < 5000; ++step) {
      J6 out;
      lim.limit(q, push, v, dt, out);
      ASSERT_TRUE(
          ((out - v).cwiseAbs().array() <= lim.max_acceleration.array() * dt + 1e-9).all() ||
          ((q + out * dt).array() <= lim.upper.array()).all())
          << "acceleration limit broken away from a limit";
      v = out;
      q += v * dt;
      ASSERT_TRUE(lim.within(q)) << run << " " << step;
    }
  }
}

TEST(JointLimits, NonFiniteCommandBrakesWithinTheAccelerationLimit) {
  const auto lim = denso_limits();
  J6 q = (lim.lower + lim.upper) / 2;
  const J6 prev = J6::Constant(0.8);
  J6 cmd = J6::Constant(0.5);
  cmd(2) = std::nan("");
  J6 out;
  EXPECT_EQ(lim.limit(q, cmd, prev, 0.01, out), Status::non_finite_input);
  EXPECT_TRUE(out.allFinite());
  EXPECT_TRUE(((out - prev).cwiseAbs().array() <= 0.04 + 1e-12).all());  // 4 rad/s² · 10 ms
  EXPECT_TRUE((out.array() < prev.array()).all());                       // slowing down
}

TEST(TwistLimits, SaturationKeepsTheDirection) {
  TwistLimits<double> lim;
  lim.max_linear = 0.1;
  lim.max_angular = 0.5;
  Twist<double> v;
  v << 0.3, -0.4, 0, 0.1, 0.2, 0;
  const Twist<double> before = v;
  EXPECT_EQ(lim.saturate(v), Status::saturated);
  EXPECT_NEAR(v.head<3>().norm(), 0.1, 1e-15);
  EXPECT_NEAR(v.normalized().dot(before.normalized()), 1.0, 1e-15);
  lim.max_axis(5) = 0.01;
  v << 0, 0, 0, 0, 0, 0.02;
  EXPECT_EQ(lim.saturate(v), Status::saturated);
  EXPECT_NEAR(v(5), 0.01, 1e-15);
  v(0) = std::nan("");
  EXPECT_EQ(lim.saturate(v), Status::non_finite_input);
  EXPECT_TRUE(v.isZero());
  // Acceleration: the change from the last command is bounded and keeps its direction.
  lim = TwistLimits<double>();
  lim.max_linear_acceleration = 1.0;
  Twist<double> prev = Twist<double>::Zero();
  v << 0.2, 0, 0, 0, 0, 0;
  EXPECT_EQ(lim.limit(v, prev, 0.01), Status::saturated);
  EXPECT_NEAR(v(0), 0.01, 1e-15);
}

TEST(ConditionGuard, SlowsDownHaltsAndResumesWithHysteresis) {
  ConditionGuard<double> g(100, 1000, 500);
  Status st;
  EXPECT_EQ(g.scale(50.0, &st), 1.0);
  EXPECT_EQ(st, Status::ok);
  EXPECT_NEAR(g.scale(550.0, &st), 0.5, 1e-12);
  EXPECT_EQ(st, Status::saturated);
  EXPECT_EQ(g.scale(1200.0, &st), 0.0);
  EXPECT_EQ(st, Status::degenerate);
  EXPECT_EQ(g.scale(800.0), 0.0);  // below halt but above resume: still halted
  EXPECT_TRUE(g.halted());
  EXPECT_GT(g.scale(400.0), 0.0);  // below resume: moving again
  EXPECT_EQ(g.scale(INFINITY), 0.0);
  EXPECT_THROW(ConditionGuard<double>(100, 50, 20), std::invalid_argument);
}

TEST(Watchdog, FiresWithinOnePeriodOfItsTimeout) {
  Watchdog<double> w(0.1);
  EXPECT_TRUE(w.expired(0.0));  // never kicked
  w.kick(1.0);
  const double period = 0.008;
  double fired = -1;
  for (double t = 1.0; t < 2.0; t += period) {
    if (w.expired(t)) {
      fired = t;
      break;
    }
  }
  EXPECT_GT(fired, 1.1);
  EXPECT_LE(fired, 1.1 + period + 1e-12);
  EXPECT_TRUE(w.expired(std::nan("")));
}

}  // namespace
