// The servo going on with a lost point (min_points) and taking the executed twist as the
// predictors' ego-motion input.
#include <gtest/gtest.h>

#include "parallax/predict/kalman.hpp"
#include "parallax/servo/servo.hpp"
#include "servo_util.hpp"

namespace {

using namespace parallax;

using Mono4 = servo::Servo<servo::MonoPoints<double, 4>, depth::Fixed, interaction::Current,
                           predict::None, control::Proportional, pinv::DampedLeastSquares>;
using Mono3 = servo::Servo<servo::MonoPoints<double, 3>, depth::Fixed, interaction::Current,
                           predict::None, control::Proportional, pinv::DampedLeastSquares>;
using Stereo4 =
    servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated, interaction::Current,
                 predict::None, control::Proportional, pinv::DampedLeastSquares>;
using Stereo3 =
    servo::Servo<servo::StereoPoints<double, 3>, depth::Triangulated, interaction::Current,
                 predict::None, control::Proportional, pinv::DampedLeastSquares>;

/// The features of the points `keep` (each `Per` rows) out of `s`.
template <int Per, int N, int K>
Eigen::Matrix<double, Per * K, 1> pick(const Eigen::Matrix<double, Per * N, 1>& s,
                                       const int (&keep)[K]) {
  Eigen::Matrix<double, Per * K, 1> out;
  for (int k = 0; k < K; ++k)
    out.template segment<Per>(Per * k) = s.template segment<Per>(Per * keep[k]);
  return out;
}

// With point 2 lost, the 4-point servo's twist is the 3-point servo's on the other three: the
// lost point's rows are out of e and L̂, and L̂⁺ of the stacked rows is that of the rest.
TEST(ServoPartial, LostPointGivesTheTwistOfTheRemainingPoints) {
  const Points<double, 4> pts = ptest::square_target();
  const Pose<double> now = ptest::view(0.5, 0.3, 0.02, -0.01, 0.1);
  const Pose<double> goal = ptest::view(0.3, 0.0, 0.0, 0.0);
  const Eigen::Matrix<double, 8, 1> s = ptest::mono_features(now, pts);
  const Eigen::Matrix<double, 8, 1> sd = ptest::mono_features(goal, pts);
  Mono4::Config c4;
  c4.depth.z = 0.4;
  c4.desired = sd;
  c4.min_points = 3;
  c4.pinv = pinv::DampedLeastSquares(0.0);  // exact: the comparison is of pseudo-inverses
  Mono4 servo4(c4);
  std::array<bool, 4> valid = {true, true, false, true};
  ASSERT_EQ(servo4.observe(0.0, s, valid), Status::ok);
  Twist<double> v4;
  ASSERT_EQ(servo4.update(0.0, v4), Status::ok);

  Mono3::Config c3;
  c3.depth.z = 0.4;
  c3.pinv = c4.pinv;
  const int keep[3] = {0, 1, 3};
  c3.desired = pick<2, 4>(sd, keep);
  Mono3 servo3(c3);
  ASSERT_EQ(servo3.observe(0.0, pick<2, 4>(s, keep)), Status::ok);
  Twist<double> v3;
  ASSERT_EQ(servo3.update(0.0, v3), Status::ok);
  EXPECT_GT(v3.norm(), 1e-3);
  EXPECT_LT((v4 - v3).norm(), 1e-10 * v3.norm());
  EXPECT_EQ(servo4.state().interaction.middleRows<2>(4).norm(), 0.0);
  EXPECT_EQ(servo4.state().error.segment<2>(4).norm(), 0.0);
}

TEST(ServoPartial, StereoPointSeenByOneCameraOnlyIsLeftOut) {
  const Points<double, 4> pts = ptest::square_target();
  const StereoRig<double> rig = StereoRig<double>::parallel(0.1);
  const Pose<double> now = ptest::view(0.6, -0.2, 0.01, 0.02, 0.05);
  const Pose<double> goal = ptest::view(0.4, 0.0, 0.0, 0.0);
  const auto s = ptest::stereo_features(rig, now, pts);
  const auto sd = ptest::stereo_features(rig, goal, pts);
  Stereo4::Config c4;
  c4.features.rig = rig;
  c4.desired = sd;
  c4.min_points = 3;
  c4.pinv = pinv::DampedLeastSquares(0.0);
  Stereo4 servo4(c4);
  std::array<bool, 8> valid;
  valid.fill(true);
  valid[2 * 1 + 1] = false;  // point 1 missing in the right image only
  ASSERT_EQ(servo4.observe(0.0, s, valid), Status::ok);
  Twist<double> v4;
  ASSERT_EQ(servo4.update(0.0, v4), Status::ok);

  Stereo3::Config c3;
  c3.features.rig = rig;
  c3.pinv = c4.pinv;
  const int keep[3] = {0, 2, 3};
  c3.desired = pick<4, 4>(sd, keep);
  Stereo3 servo3(c3);
  ASSERT_EQ(servo3.observe(0.0, pick<4, 4>(s, keep)), Status::ok);
  Twist<double> v3;
  ASSERT_EQ(servo3.update(0.0, v3), Status::ok);
  EXPECT_GT(v3.norm(), 1e-3);
  EXPECT_LT((v4 - v3).norm(), 1e-10 * v3.norm());
}

// prefer_measured_points: with a KF bank, a point missing from the last frame (predicted,
// not yet lost) is left out while min_points others were measured; the twist is then the
// one without it. With two of four missing and min_points 3, the predictions stand in.
TEST(ServoPartial, PreferMeasuredPointsLeavesAPredictedPointOutWhileEnoughAreMeasured) {
  using Kf = predict::Bank<predict::KalmanFilter<predict::ConstantVelocity<double>>>;
  using Mono4Kf = servo::Servo<servo::MonoPoints<double, 4>, depth::Fixed, interaction::Current, Kf,
                               control::Proportional, pinv::DampedLeastSquares>;
  const Points<double, 4> pts = ptest::square_target();
  const Pose<double> goal = ptest::view(0.3, 0.0, 0.0, 0.0);
  const Eigen::Matrix<double, 8, 1> sd = ptest::mono_features(goal, pts);
  const Pose<double> now = ptest::view(0.5, 0.3, 0.02, -0.01, 0.1);
  const Eigen::Matrix<double, 8, 1> s = ptest::mono_features(now, pts);
  const auto run = [&](bool prefer, const std::array<bool, 4>& last, Twist<double>& v) {
    Mono4Kf::Config c;
    c.depth.z = 0.4;
    c.desired = sd;
    c.min_points = 3;
    c.prefer_measured_points = prefer;
    c.pinv = pinv::DampedLeastSquares(0.0);
    c.predictor.config.measurement_sigma = 1e-3;  // the filters sit on the still points
    c.predictor.ego_motion = false;
    Mono4Kf servo(c);
    const std::array<bool, 4> all = {true, true, true, true};
    for (int k = 0; k < 5; ++k) EXPECT_EQ(servo.observe(0.1 * k, s, all), Status::ok);
    Eigen::Matrix<double, 8, 1> moved = s;
    for (int i = 0; i < 4; ++i)
      if (!last[i]) moved.segment<2>(2 * i) += Eigen::Vector2d(0.05, -0.03);  // would be wrong
    EXPECT_EQ(servo.observe(0.5, moved, last), Status::ok);
    const Status st = servo.update(0.5, v);
    return std::make_pair(st, servo.state().interaction);
  };
  const std::array<bool, 4> one_missing = {true, true, false, true};
  Twist<double> v_prefer, v_all, v_three;
  const auto [st_p, l_p] = run(true, one_missing, v_prefer);
  const auto [st_a, l_a] = run(false, one_missing, v_all);
  ASSERT_EQ(st_p, Status::ok);
  ASSERT_EQ(st_a, Status::ok);
  EXPECT_EQ(l_p.middleRows<2>(4).norm(), 0.0);  // left out
  EXPECT_GT(l_a.middleRows<2>(4).norm(), 0.1);  // its prediction used
  // Left out, the twist is the 3-point servo's on the measured three.
  Mono3::Config c3;
  c3.depth.z = 0.4;
  c3.pinv = pinv::DampedLeastSquares(0.0);
  const int keep[3] = {0, 1, 3};
  c3.desired = pick<2, 4>(sd, keep);
  Mono3 servo3(c3);
  ASSERT_EQ(servo3.observe(0.0, pick<2, 4>(s, keep)), Status::ok);
  ASSERT_EQ(servo3.update(0.0, v_three), Status::ok);
  EXPECT_LT((v_prefer - v_three).norm(), 1e-6 * v_three.norm());
  EXPECT_GT((v_all - v_three).norm(), 1e-4 * v_three.norm());
  // Two missing: only two measured, fewer than min_points: the predictions stand in.
  const std::array<bool, 4> two_missing = {true, false, false, true};
  Twist<double> v2;
  const auto [st_2, l_2] = run(true, two_missing, v2);
  ASSERT_EQ(st_2, Status::ok);
  EXPECT_GT(l_2.middleRows<2>(2).norm(), 0.1);
  EXPECT_GT(l_2.middleRows<2>(4).norm(), 0.1);
}

TEST(ServoPartial, FewerThanMinPointsStopsAndTheDefaultStopsOnAnyLoss) {
  const Points<double, 4> pts = ptest::square_target();
  const auto s = ptest::mono_features(ptest::view(0.5, 0.1, 0, 0), pts);
  Mono4::Config c;
  c.depth.z = 0.5;
  c.desired = ptest::mono_features(ptest::view(0.3, 0, 0, 0), pts);
  Twist<double> v;
  {
    Mono4 servo(c);  // default min_points = 4
    ASSERT_EQ(servo.observe(0.0, s, {true, true, true, false}), Status::ok);
    EXPECT_EQ(servo.update(0.0, v), Status::degenerate);
    EXPECT_EQ(v.norm(), 0.0);
  }
  c.min_points = 3;
  Mono4 servo(c);
  ASSERT_EQ(servo.observe(0.0, s, {true, false, true, false}), Status::ok);
  EXPECT_EQ(servo.update(0.0, v), Status::degenerate);
  EXPECT_EQ(v.norm(), 0.0);
  ASSERT_EQ(servo.observe(0.01, s, {true, true, true, true}), Status::ok);
  EXPECT_EQ(servo.update(0.01, v), Status::ok);  // resumes when the points come back
  EXPECT_GT(v.norm(), 0.0);
  c.min_points = 2;
  EXPECT_THROW(Mono4{c}, std::invalid_argument);
  c.min_points = 5;
  EXPECT_THROW(Mono4{c}, std::invalid_argument);
}

// The bank extrapolates with the ego-motion it is given: after set_executed_twist(v) the
// predicted features move by L̂ v Δt more than with v = 0 (KF bank, target at rest).
TEST(ServoPartial, ExecutedTwistIsThePredictorsEgoInput) {
  using Kf = predict::KalmanFilter<predict::ConstantVelocity<double>>;
  using MonoKf = servo::Servo<servo::MonoPoints<double, 4>, depth::Fixed, interaction::Current,
                              predict::Bank<Kf>>;
  const Points<double, 4> pts = ptest::square_target();
  const auto s = ptest::mono_features(ptest::view(0.5, 0.1, 0.01, 0), pts);
  MonoKf::Config c;
  c.depth.z = 0.5;
  c.desired = ptest::mono_features(ptest::view(0.3, 0, 0, 0), pts);
  c.predictor.config.measurement_sigma = 1e-3;
  MonoKf a(c), b(c);
  Twist<double> v;
  EXPECT_EQ(a.set_executed_twist(Twist<double>::Ones()), Status::stale_input);  // no L̂ yet
  for (MonoKf* sv : {&a, &b}) {
    ASSERT_EQ(sv->observe(0.0, s), Status::ok);
    ASSERT_EQ(sv->update(0.0, v), Status::ok);
  }
  const Eigen::Matrix<double, 8, 6> l = a.state().interaction;
  Twist<double> executed;
  executed << 0.02, -0.01, 0.03, 0.1, -0.05, 0.2;
  EXPECT_EQ(a.set_executed_twist(Twist<double>::Constant(NAN)), Status::non_finite_input);
  ASSERT_EQ(a.set_executed_twist(executed), Status::ok);
  ASSERT_EQ(b.set_executed_twist(Twist<double>::Zero()), Status::ok);
  ASSERT_EQ(a.update(0.02, v), Status::ok);
  ASSERT_EQ(b.update(0.02, v), Status::ok);
  const Eigen::Matrix<double, 8, 1> moved = a.state().features - b.state().features;
  EXPECT_LT((moved - l * executed * 0.02).norm(), 1e-12);
  EXPECT_GT(moved.norm(), 1e-4);
}

}  // namespace
