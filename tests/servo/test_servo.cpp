#include "parallax/predict/kalman.hpp"
#include "parallax/servo/servo.hpp"
#include "servo_util.hpp"

namespace {

using namespace parallax;
using MonoServo = servo::Servo<servo::MonoPoints<double, 4>, depth::Fixed>;
using StereoServo = servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated>;

constexpr double kDt = 0.01;  // 100 Hz kinematic loop

/// Runs a servo from `start` toward the features seen at `goal`; returns the time [s] at which
/// the feature error (normalized, max over coordinates) fell below 1 px at f = 800 (or inf).
template <class ServoT, class FeaturesFn>
double converge(ServoT& servo, parallax::Pose<double> pose, FeaturesFn features, double t_max,
                parallax::Pose<double>* final_pose = nullptr) {
  double t = 0;
  for (; t < t_max; t += kDt) {
    const auto s = features(pose);
    EXPECT_EQ(servo.observe(t, s), Status::ok);
    Twist<double> v;
    const Status st = servo.update(t, v);
    EXPECT_EQ(st, Status::ok) << t;
    if (st != Status::ok) break;
    if (servo.state().error.cwiseAbs().maxCoeff() < 1.0 / 800) break;
    pose = pose * twist_exp(v, kDt);
  }
  if (final_pose) *final_pose = pose;
  return t < t_max ? t : INFINITY;
}

// Convergence from a displaced, yawed and tilted view. Whether stereo is faster than mono
// depends on the a priori depth: here the true depths (0.35–0.6 m) are below the thesis's
// Z = 1 m, which overestimates translation and makes mono faster (measured: mono 9.6 s,
// parallel 10.5 s, verged 10.7 s to 1 px). The thesis's comparison is made on its own
// scenario by the simulator's tests.
TEST(Servo, MonoAndBothStereoRigsConverge) {
  const auto target = ptest::square_target();
  const auto goal = ptest::view(0.35, 0.0, 0.0, 0.0);
  const auto start = ptest::view(0.6, 0.5, 0.08, -0.05, 0.1);
  const control::Proportional law{control::Gain::constant(0.5)};

  MonoServo::Config mc;
  mc.depth.z = 1.0;  // the thesis's a priori depth
  mc.law = law;
  mc.desired = ptest::mono_features(goal, target);
  MonoServo mono(mc);
  Pose<double> mono_end;
  const double t_mono = converge(
      mono, start, [&](const Pose<double>& p) { return ptest::mono_features(p, target); }, 60.0,
      &mono_end);

  double t_stereo[2];
  const StereoRig<double> rigs[2] = {StereoRig<double>::parallel(0.08),
                                     StereoRig<double>::verged(0.11, 30 * M_PI / 180)};
  for (int r = 0; r < 2; ++r) {
    StereoServo::Config sc;
    sc.features.rig = rigs[r];
    sc.law = law;
    sc.desired = ptest::stereo_features(rigs[r], goal, target);
    StereoServo stereo(sc);
    Pose<double> end;
    t_stereo[r] = converge(
        stereo, start,
        [&](const Pose<double>& p) { return ptest::stereo_features(rigs[r], p, target); }, 60.0,
        &end);
    // Converged to the goal pose itself (4 points fix the pose): within 1 mm.
    EXPECT_LT((end.translation() - goal.translation()).norm(), 1e-3) << r;
  }
  RecordProperty("t_mono", std::to_string(t_mono));
  RecordProperty("t_parallel", std::to_string(t_stereo[0]));
  RecordProperty("t_verged", std::to_string(t_stereo[1]));
  ASSERT_TRUE(std::isfinite(t_mono));
  EXPECT_LT((mono_end.translation() - goal.translation()).norm(), 5e-3);
  // With the true depth, stereo's convergence is the designed exponential: e(t) = e0 e^(−λt);
  // from ~0.3 normalized (240 px) to 1/800 at λ = 0.5 that takes ln(240)/0.5 ≈ 11 s.
  EXPECT_NEAR(t_stereo[0], std::log(240.0) / 0.5, 1.5);
  EXPECT_NEAR(t_stereo[1], std::log(240.0) / 0.5, 1.5);
}

// The built-in laws give v = L̂⁺ r by the pseudo-inverse's solve, without forming L̂⁺; state()
// forms it when asked. It must be exactly the policy's L̂⁺ of the reported L̂, and the twist
// −λ L̂⁺ e to rounding — for mono and stereo, and after a failed update (then of the last L̂).
TEST(Servo, StateFormsThePseudoInverseOfTheReportedInteraction) {
  const auto target = ptest::square_target();
  const auto goal = ptest::view(0.35, 0.0, 0.0, 0.0);
  const auto start = ptest::view(0.5, 0.1, 0.05, -0.05, 0.1);
  StereoServo::Config c;
  c.features.rig = StereoRig<double>::verged(0.11, 30 * M_PI / 180);
  c.law.gain = control::Gain::constant(0.7);
  c.desired = ptest::stereo_features(c.features.rig, goal, target);
  StereoServo servo(c);
  EXPECT_TRUE(servo.state().pseudo_inverse.isZero()) << "nothing before the first update";
  Pose<double> pose = start;
  for (int k = 0; k < 20; ++k) {
    const double t = k * kDt;
    ASSERT_EQ(servo.observe(t, ptest::stereo_features(c.features.rig, pose, target)), Status::ok);
    Twist<double> v;
    ASSERT_EQ(servo.update(t, v), Status::ok);
    const auto& st = servo.state();
    Eigen::Matrix<double, 6, 16> p;
    (void)c.pinv.compute(st.interaction, p);
    ASSERT_EQ(st.pseudo_inverse, p) << "step " << k;
    const Twist<double> expected = -0.7 * (p * st.error);
    EXPECT_LT((v - expected).norm(), 1e-12 * (1 + expected.norm())) << "step " << k;
    pose = pose * twist_exp(v, kDt);
  }
  const Eigen::Matrix<double, 6, 16> last = servo.state().pseudo_inverse;
  Twist<double> v;
  EXPECT_EQ(servo.update(10.0, v), Status::stale_input);  // fails before any new L̂
  EXPECT_EQ(servo.state().pseudo_inverse, last);

  MonoServo::Config mc;
  mc.depth.z = 0.4;
  mc.desired = ptest::mono_features(goal, target);
  MonoServo mono(mc);
  ASSERT_EQ(mono.observe(0.0, ptest::mono_features(start, target)), Status::ok);
  ASSERT_EQ(mono.update(0.0, v), Status::ok);
  Eigen::Matrix<double, 6, 8> pm;
  (void)mc.pinv.compute(mono.state().interaction, pm);
  EXPECT_EQ(mono.state().pseudo_inverse, pm);
  const Twist<double> expected = -0.5 * (pm * mono.state().error);
  EXPECT_LT((v - expected).norm(), 1e-12 * (1 + expected.norm()));
}

TEST(Servo, StaleOrMissingFeaturesGiveAZeroTwist) {
  const auto target = ptest::square_target();
  StereoServo::Config sc;
  sc.features.rig = StereoRig<double>::parallel(0.08);
  sc.desired = ptest::stereo_features(sc.features.rig, ptest::view(0.35, 0, 0, 0), target);
  sc.stale_timeout = 0.1;
  StereoServo servo(sc);
  Twist<double> v = Twist<double>::Constant(3);
  EXPECT_EQ(servo.update(0.0, v), Status::stale_input);  // nothing observed yet
  EXPECT_TRUE(v.isZero());
  const auto s = ptest::stereo_features(sc.features.rig, ptest::view(0.5, 0.2, 0.02, 0), target);
  ASSERT_EQ(servo.observe(1.0, s), Status::ok);
  EXPECT_EQ(servo.update(1.05, v), Status::ok);
  EXPECT_FALSE(v.isZero());
  EXPECT_EQ(servo.update(1.2, v), Status::stale_input);  // 200 ms old > 100 ms
  EXPECT_TRUE(v.isZero());
  // A point missing: safe stop.
  StereoServo::Mask mask;
  mask.fill(true);
  mask[3] = false;
  ASSERT_EQ(servo.observe(1.3, s, mask), Status::ok);
  EXPECT_EQ(servo.update(1.3, v), Status::degenerate);
  EXPECT_TRUE(v.isZero());
}

TEST(Servo, BadGeometryNeverGivesANonFiniteTwist) {
  const auto target = ptest::square_target();
  StereoServo::Config sc;
  sc.features.rig = StereoRig<double>::parallel(0.08);
  sc.desired = ptest::stereo_features(sc.features.rig, ptest::view(0.35, 0, 0, 0), target);
  StereoServo servo(sc);
  Eigen::Matrix<double, 16, 1> s =
      ptest::stereo_features(sc.features.rig, ptest::view(0.5, 0, 0, 0), target);
  Twist<double> v;
  // Zero disparity on point 2: triangulation invalid.
  Eigen::Matrix<double, 16, 1> z = s;
  z(6) = z(4);
  servo.observe(0.0, z);
  EXPECT_EQ(servo.update(0.0, v), Status::invalid_depth);
  EXPECT_TRUE(v.isZero());
  // NaN pixel: the point is missing, the servo stops safely.
  z = s;
  z(9) = std::nan("");
  servo.observe(0.01, z);
  EXPECT_NE(servo.update(0.01, v), Status::ok);
  EXPECT_TRUE(v.allFinite() && v.isZero());
  // Recovers with good features.
  servo.observe(0.02, s);
  EXPECT_EQ(servo.update(0.02, v), Status::ok);
  EXPECT_TRUE(v.allFinite());
  EXPECT_EQ(servo.update(std::nan(""), v), Status::stale_input);
  EXPECT_TRUE(v.isZero());
}

TEST(Servo, ConfigurationErrorsThrowWithAClearMessage) {
  MonoServo::Config mc;
  mc.depth.z = -1;
  EXPECT_THROW(MonoServo{mc}, std::invalid_argument);
  mc.depth.z = 1;
  mc.law.gain = control::Gain::constant(-0.4);  // the thesis's negative gain (erratum 4)
  try {
    MonoServo s(mc);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("erratum 4"), std::string::npos) << e.what();
  }
  using DesiredStereo =
      servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated, interaction::Desired>;
  DesiredStereo::Config dc;
  dc.desired.setZero();  // zero disparity everywhere: no L*
  EXPECT_THROW(DesiredStereo{dc}, std::invalid_argument);
}

// A target moving at constant velocity: the integral and the predictor feed-forward cancel
// the steady tracking error that a proportional law keeps (thesis §2.1, eqs 2.6–2.9).
template <class Law, class Pred>
double tracking_error(const Law& law, const Pred& pred) {
  using S = servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated, interaction::Current,
                         Pred, Law>;
  typename S::Config c;
  c.features.rig = StereoRig<double>::parallel(0.08);
  c.law = law;
  c.predictor = pred;
  auto target = ptest::square_target();
  c.desired = ptest::stereo_features(c.features.rig, ptest::view(0.35, 0, 0, 0), target);
  S servo(c);
  Pose<double> pose = ptest::view(0.35, 0, 0, 0);
  const Eigen::Vector3d vel(0.02, 0.01, 0);  // 2 cm/s, like the thesis's target
  double worst_late = 0;
  for (double t = 0; t < 20; t += kDt) {
    parallax::Points<double, 4> moved = target;
    moved.colwise() += vel * t;
    servo.observe(t, ptest::stereo_features(c.features.rig, pose, moved));
    Twist<double> v;
    EXPECT_EQ(servo.update(t, v), Status::ok);
    pose = pose * twist_exp(v, kDt);
    if (t > 15) worst_late = std::max(worst_late, servo.state().error.cwiseAbs().maxCoeff() * 800);
  }
  return worst_late;  // [px] at f = 800, over the last 5 s
}

TEST(Servo, IntegralAndPredictorFeedForwardCancelAConstantTargetVelocity) {
  const double p =
      tracking_error(control::Proportional{control::Gain::constant(1.0)}, predict::None{});
  control::ProportionalIntegral pi;
  pi.gain = control::Gain::constant(1.0);
  pi.integral_gain = 0.5;
  const double i = tracking_error(pi, predict::None{});
  control::FeedForward ff;
  ff.gain = control::Gain::constant(1.0);
  const double f = tracking_error(ff, predict::None{});
  predict::Bank<predict::KalmanFilter<predict::ConstantVelocity<double>>> bank;
  bank.model = predict::ConstantVelocity<double>(0.05);
  bank.config.measurement_sigma = 1e-3;
  const double k =
      tracking_error(control::PredictorFeedForward{control::Gain::constant(1.0)}, bank);
  RecordProperty("proportional_px", std::to_string(p));
  RecordProperty("integral_px", std::to_string(i));
  RecordProperty("feedforward_px", std::to_string(f));
  RecordProperty("predictor_px", std::to_string(k));
  // Bounds a few times above what docs/control.md reports (45.7, 0.048, 2e-6, < 1e-6 px), so a
  // regression of the laws fails here (0.2·p = 9 px could not).
  EXPECT_GT(p, 30.0);  // a proportional law lags a moving target: e ≈ −ṡ/λ
  EXPECT_LT(i, 0.25);
  EXPECT_LT(f, 0.02);
  EXPECT_LT(k, 0.02);
}

TEST(Gain, AdaptiveGainHasItsLimitsAndSlope) {
  const control::Gain g = control::Gain::adaptive(4.0, 0.4, 30.0);
  EXPECT_NEAR(g(0.0), 4.0, 1e-12);
  EXPECT_NEAR(g(1e6), 0.4, 1e-9);
  EXPECT_NEAR((g(1e-7) - g(0.0)) / 1e-7, -30.0, 1e-3);
  EXPECT_EQ(control::Gain::constant(0.7)(3.0), 0.7);
}

}  // namespace
