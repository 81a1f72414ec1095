// Hostile inputs against limits, kinematics and the servo (cases 9, 10) and a
// randomized property test per module (fixed seed, >= 1e5 hostile inputs: no non-finite
// output, no limit exceeded).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "hostile/hostile_util.hpp"
#include "parallax/control/limits.hpp"
#include "parallax/predict/kalman.hpp"
#include "parallax/robot/denso_vp6242.hpp"
#include "parallax/robot/joint_space.hpp"
#include "parallax/servo/servo.hpp"

namespace {

using namespace parallax;
using J6 = Eigen::Matrix<double, 6, 1>;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

control::TwistLimits<double> accel_limited() {
  control::TwistLimits<double> t;
  t.max_linear_acceleration = 1.0;
  t.max_angular_acceleration = 2.0;
  return t;
}

// ---- case 9: limits that skipped ---------------------------------------------------------

TEST(HostileCase09, TwistLimitNeverSkipsTheAccelerationLimit) {
  const auto lim = accel_limited();
  const Twist<double> prev = (Twist<double>() << 0.1, 0, 0, 0, 0, 0).finished();
  for (double dt : {kNaN, -0.01, 0.0, std::numeric_limits<double>::infinity()}) {
    Twist<double> v = (Twist<double>() << -0.2, 0.2, 0, 0, 0, 0.9).finished();
    EXPECT_EQ(lim.limit(v, prev, dt), Status::invalid_argument) << dt;
    EXPECT_EQ(v, prev) << "holds the previous twist: no change, no acceleration";
  }
  Twist<double> v = (Twist<double>() << 0.2, 0, 0, 0, 0, 0).finished();
  Twist<double> bad_prev = prev;
  bad_prev(2) = kNaN;
  EXPECT_EQ(lim.limit(v, bad_prev, 0.01), Status::non_finite_input);
  EXPECT_LE(v.head<3>().norm(), 1.0 * 0.01 + 1e-15);  // braked from zero, within the limit
}

TEST(HostileCase09, SaturationKeepsTheDirectionOfAHugeFiniteTwist) {
  const control::TwistLimits<double> lim;
  Twist<double> v = (Twist<double>() << 1e200, 1e200, 0, 0, 0, 0).finished();
  EXPECT_EQ(lim.saturate(v), Status::saturated);
  EXPECT_NEAR(v.head<3>().norm(), lim.max_linear, 1e-12);
  EXPECT_NEAR(v(0), v(1), 1e-15);
  EXPECT_GT(v(0), 0.0);
  Twist<double> w = (Twist<double>() << 0, 0, 0, -1.7e308, 1.7e308, 1.7e308).finished();
  EXPECT_EQ(lim.saturate(w), Status::saturated);
  EXPECT_NEAR(w.tail<3>().norm(), lim.max_angular, 1e-12);
  EXPECT_LT(w(3), 0.0);
}

TEST(HostileCase09, ConditionGuardHaltsOnNaNOrBelowOneAndResumesOnlyOnAValidKappa) {
  control::ConditionGuard<double> g(1e3, 1e4, 5e3);
  Status st = Status::ok;
  EXPECT_EQ(g.scale(kNaN, &st), 0.0);
  EXPECT_EQ(st, Status::non_finite_input);
  EXPECT_EQ(g.scale(-5.0, &st), 0.0);  // not a condition number: stays halted
  EXPECT_EQ(st, Status::invalid_argument);
  EXPECT_EQ(g.scale(0.5, &st), 0.0);
  EXPECT_EQ(st, Status::invalid_argument);
  EXPECT_EQ(g.scale(2.0, &st), 1.0);  // a valid κ below resume: motion again
  EXPECT_EQ(st, Status::ok);
  EXPECT_EQ(g.scale(std::numeric_limits<double>::infinity(), &st), 0.0);
  EXPECT_EQ(st, Status::degenerate);
}

// ---- case 10: kinematics outside the limits or non-finite -----------------------------------

TEST(HostileCase10, JointSpaceLawAndTwistToJointsRefuseQOutsideTheLimits) {
  const auto arm = robot::denso_vp6242<double>();
  const Pose<double> f_T_s = robot::thesis_flange_T_sensor<double>();
  J6 q;
  q << 0, 0, -1.0, 0, 0.8, 0;  // q3 = −1 rad, its limit is 20°…160°
  Eigen::Matrix<double, 8, 6> l = Eigen::Matrix<double, 8, 6>::Identity();
  const Eigen::Matrix<double, 8, 1> e = Eigen::Matrix<double, 8, 1>::Constant(0.01);
  J6 qdot = J6::Constant(5);
  EXPECT_EQ(robot::joint_space_law(l, e, arm, q, f_T_s, 0.5, pinv::Guarded(), qdot),
            Status::invalid_argument);
  EXPECT_EQ(qdot, J6::Zero());
  qdot.setConstant(5);
  const Twist<double> v = Twist<double>::Constant(0.01);
  EXPECT_EQ(robot::twist_to_joints(arm, q, f_T_s, v, pinv::DampedLeastSquares(), qdot),
            Status::invalid_argument);
  EXPECT_EQ(qdot, J6::Zero());
  q << 1e300, 0, 2.3, 0, 0.8, 0;
  EXPECT_EQ(robot::twist_to_joints(arm, q, f_T_s, v, pinv::DampedLeastSquares(), qdot),
            Status::invalid_argument);
  q << 0, 0, 2.3, 0, 0.8, 0;  // inside: works
  EXPECT_EQ(robot::twist_to_joints(arm, q, f_T_s, v, pinv::DampedLeastSquares(), qdot), Status::ok);
  EXPECT_FALSE(qdot.isZero());
}

TEST(HostileCase10, ForwardAndJacobianHaveAStatusOverload) {
  const auto arm = robot::denso_vp6242<double>();
  J6 q;
  q << 0, kNaN, 2.3, 0, 0.8, 0;
  Pose<double> t;
  EXPECT_EQ(arm.forward(q, t), Status::non_finite_input);
  EXPECT_TRUE(t.isApprox(Pose<double>::Identity()));
  robot::SerialChain<double, 6>::Jacobian j;
  EXPECT_EQ(arm.jacobian_flange(q, j), Status::non_finite_input);
  EXPECT_TRUE(j.isZero(0));
  q << 0, 0, -1.0, 0, 0.8, 0;
  EXPECT_EQ(arm.jacobian_base(q, j), Status::invalid_argument);
  q << 0.1, 0.2, 2.3, 0, 0.8, 0;
  EXPECT_EQ(arm.forward(q, t), Status::ok);
  EXPECT_TRUE(t.isApprox(arm.forward(q)));
}

// ---- property tests ---------------------------------------------------------------------

TEST(HostileProperty, TwistLimitsUnderRandomTwistsAndSteps) {
  std::mt19937_64 gen(15301);
  const auto lim = accel_limited();
  long tried = 0, violations = 0;
  for (int k = 0; k < 100000; ++k) {
    Twist<double> v = hostile::vector<6>(gen, 2.0, 0.5);
    const Twist<double> prev = hostile::vector<6>(gen, 0.3, 0.7);
    const double dt = gen() % 2 ? 0.001 : hostile::scalar(gen);
    const Status st = lim.limit(v, prev, dt);
    ++tried;
    bool ok = all_finite(v) && v.head<3>().stableNorm() <= lim.max_linear * (1 + 1e-12) &&
              v.tail<3>().stableNorm() <= lim.max_angular * (1 + 1e-12);
    Twist<double> p = prev;
    lim.saturate(p);  // what the limit compares with
    if (st != Status::invalid_argument) {
      const double h = std::isfinite(dt) && dt > 0 ? dt : 0;
      // within the acceleration limit, to the rounding of v = p + k·(v₀ − p)
      ok = ok && (v - p).head<3>().stableNorm() <=
                     lim.max_linear_acceleration * h * (1 + 1e-9) + 4e-16 * p.norm();
    } else {
      ok = ok && v == p;
    }
    if (!ok && ++violations <= 3)
      ADD_FAILURE() << "step " << k << " dt " << dt << " " << to_string(st) << "\nv "
                    << v.transpose() << "\nprev " << prev.transpose() << "\np " << p.transpose();
  }
  EXPECT_EQ(tried, 100000);
  EXPECT_EQ(violations, 0);
}

TEST(HostileProperty, JointLimitsAndKinematicsUnderRandomJoints) {
  std::mt19937_64 gen(15302);
  const auto arm = robot::denso_vp6242<double>();
  const robot::JointLimits<double, 6> lim{arm.lower(), arm.upper(), arm.max_velocity(),
                                          J6::Constant(4.0)};
  const Pose<double> f_T_s = robot::thesis_flange_T_sensor<double>();
  long tried = 0, violations = 0;
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 100000; ++k) {
    J6 q =
        gen() % 2
            ? hostile::joints(gen)
            : J6(arm.lower() +
                 (arm.upper() - arm.lower()).cwiseProduct(J6::NullaryExpr([&] { return u(gen); })));
    J6 out;
    const double dt = gen() % 2 ? 0.008 : hostile::scalar(gen);
    const Status st = lim.limit(q, hostile::joints(gen), hostile::joints(gen), dt, out);
    bool ok =
        all_finite(out) && (out.cwiseAbs().array() <= lim.max_velocity.array() * (1 + 1e-12)).all();
    if (lim.within(q) && usable(st) && dt > 0 && std::isfinite(dt)) {
      // never past a position limit (up to the rounding of q + q̇ dt)
      const J6 next = q + out * dt;
      ok = ok && (next.array() >= lim.lower.array() - 1e-12).all() &&
           (next.array() <= lim.upper.array() + 1e-12).all();
    }
    J6 qdot;
    const Status ts = robot::twist_to_joints(arm, q, f_T_s, hostile::vector<6>(gen, 0.3, 0.7),
                                             pinv::DampedLeastSquares(1e-2, 2e-2), qdot);
    ok = ok && all_finite(qdot) && (arm.within_limits(q) || (ts != Status::ok && qdot.isZero(0)));
    Pose<double> t;
    const Status fs = arm.forward(q, t);
    ok = ok && all_finite(t.matrix()) && (fs == Status::ok) == arm.within_limits(q);
    ++tried;
    violations += ok ? 0 : 1;
  }
  EXPECT_EQ(tried, 100000);
  EXPECT_EQ(violations, 0);
}

// The stereo servo with a KF bank under 1e5 hostile frames and update times: the twist is
// always finite, zero unless ok or saturated, and never beyond what the features can justify
// (λ‖L⁺‖‖e‖ is bounded by the guarded pseudo-inverse; here simply: finite and < 1e6).
TEST(HostileProperty, ServoUnderRandomFramesAndTimes) {
  using Kf = predict::KalmanFilter<predict::ConstantVelocity<double>>;
  using ServoT =
      servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated, interaction::Current,
                   predict::Bank<Kf>, control::PredictorFeedForward>;
  ServoT::Config c;
  c.features.rig = StereoRig<double>::parallel(0.1);
  Eigen::Matrix<double, 3, 4> p;
  p << -0.05, 0.05, 0.05, -0.05, -0.05, -0.05, 0.05, 0.05, 0.5, 0.5, 0.5, 0.5;
  ASSERT_EQ(c.features.rig.project<4>(p, c.desired), Status::ok);
  c.predictor.config.measurement_sigma = 5.0 / 800;
  c.predictor.config.initial_variance = 1e-2;
  c.min_points = 3;
  ServoT servo(c);
  std::mt19937_64 gen(15303);
  std::normal_distribution<double> noise(0, 1e-3);
  double t = 0;
  long tried = 0, violations = 0;
  for (int k = 0; k < 100000; ++k) {
    ServoT::FeatureVector s = c.desired * 1.1;
    for (int i = 0; i < s.size(); ++i) s(i) += gen() % 20 ? noise(gen) : hostile::scalar(gen);
    ServoT::Mask valid;
    for (auto& b : valid) b = gen() % 8 != 0;
    t = gen() % 50 ? t + 0.033 : hostile::scalar(gen);
    servo.observe(t, s, valid);
    Twist<double> v;
    const double tu =
        gen() % 50 ? t + 0.001 * static_cast<double>(gen() % 30) : hostile::scalar(gen);
    const Status st = servo.update(tu, v);
    ++tried;
    bool ok = all_finite(v) && v.cwiseAbs().maxCoeff() < 1e6;
    if (!usable(st)) ok = ok && v.isZero(0);
    violations += ok ? 0 : 1;
  }
  EXPECT_EQ(tried, 100000);
  EXPECT_EQ(violations, 0);
}

}  // namespace
