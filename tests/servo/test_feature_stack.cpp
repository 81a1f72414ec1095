// A stack of feature types in the unchanged host: its sizes and rows, that a stack of two
// halves is the whole to the last bit, that stereo image points beside triangulated points
// servo to the goal (kinematic loop and the closed-loop simulator with a moving target), and
// that bad input gives a status and a zero matrix.
#include "parallax/predict/kalman.hpp"
#include "parallax/servo/feature_stack.hpp"
#include "parallax/servo/servo.hpp"
#include "parallax/servo/stereo_point_3d.hpp"
#include "parallax/sim/closed_loop.hpp"
#include "servo_util.hpp"

namespace {

using namespace parallax;

using Mixed = servo::FeatureStack<servo::StereoPoints<double, 2>, servo::StereoPoints3D<double, 2>>;
using Halves = servo::FeatureStack<servo::StereoPoints<double, 2>, servo::StereoPoints<double, 2>>;
using Types = servo::FeatureTypes<Mixed>;

static_assert(servo::is_feature_v<Mixed>);
static_assert(Mixed::kGroups == 4 && Mixed::kCameras == 2 && Mixed::kRowsPerGroup == 0);
static_assert(Types::kDim == 2 * 4 + 2 * 3 && Types::kMeasurementDim == 16);
static_assert(Types::row_offset(0) == 0 && Types::row_offset(1) == 4 && Types::row_offset(2) == 8 &&
              Types::row_offset(3) == 11 && Types::row_offset(4) == 14);
static_assert(Halves::kRowsPerGroup == 4 && servo::FeatureTypes<Halves>::kUniformRows);
static_assert(Mixed::accepts_depth<depth::Triangulated> && !Mixed::accepts_depth<depth::Fixed>);
// A stack inside a stack is a feature type too.
static_assert(servo::is_feature_v<servo::FeatureStack<Mixed, servo::StereoPoints<double, 1>>>);
static_assert(
    servo::FeatureTypes<servo::FeatureStack<Mixed, servo::StereoPoints<double, 1>>>::row_offset(
        4) == 14);

const StereoRig<double> kRig = StereoRig<double>::verged(0.11, 20 * M_PI / 180);

template <class F>
void set_rig(F& f) {
  f.template part<0>().rig = kRig;
  f.template part<1>().rig = kRig;
}

// L of the stack is each part's L at its own rows, and a masked group zeroes exactly its rows.
TEST(FeatureStack, InteractionIsThePartsStackedAndMasked) {
  Mixed f;
  set_rig(f);
  f.validate();
  const auto target = ptest::square_target();
  const Eigen::Matrix<double, 16, 1> m =
      ptest::stereo_features(kRig, ptest::view(0.4, 0.2, 0.02, -0.01, 0.1), target);
  Types::Vector s;
  Types::GroupMask all;
  all.fill(true);
  ASSERT_EQ(f.features(depth::Triangulated{}, m, all, s), Status::ok);
  EXPECT_EQ(s.head<8>(), m.head<8>());  // image points: s is the measurement
  Types::Interaction l;
  ASSERT_EQ(f.interaction(depth::Triangulated{}, s, all, l), Status::ok);

  servo::StereoPoints<double, 2> a;
  a.rig = kRig;
  servo::StereoPoints3D<double, 2> b;
  b.rig = kRig;
  Eigen::Matrix<double, 6, 1> sb;
  ASSERT_EQ(b.features(depth::Triangulated{}, m.tail<8>(), {true, true}, sb), Status::ok);
  EXPECT_EQ(s.tail<6>(), sb);
  Eigen::Matrix<double, 8, 6> la;
  Eigen::Matrix<double, 6, 6> lb;
  ASSERT_EQ(a.interaction(depth::Triangulated{}, m.head<8>(), {true, true}, la), Status::ok);
  ASSERT_EQ(b.interaction(depth::Triangulated{}, sb, {true, true}, lb), Status::ok);
  EXPECT_EQ(l.topRows<8>(), la);
  EXPECT_EQ(l.bottomRows<6>(), lb);

  Types::GroupMask some = all;
  some[2] = false;  // the first triangulated point: rows 8–10
  Types::Interaction lm;
  ASSERT_EQ(f.interaction(depth::Triangulated{}, s, some, lm), Status::ok);
  EXPECT_TRUE(lm.middleRows<3>(8).isZero(0));
  EXPECT_EQ(lm.topRows<8>(), la);
  EXPECT_EQ(lm.bottomRows<3>(), lb.bottomRows<3>());

  // The ideal view of s is the measurement it came from.
  Types::Measurement back;
  ASSERT_EQ(f.measurement(s, back), Status::ok);
  EXPECT_LT((back - m).cwiseAbs().maxCoeff(), 1e-14);
}

// A part that cannot give L (a point behind the rig) makes the whole stack say so, with a zero
// matrix and a zero view; stereo parts on different rigs are refused.
TEST(FeatureStack, BadInputGivesAStatusAndZeros) {
  Mixed f;
  set_rig(f);
  Types::Vector s = Types::Vector::Zero();
  for (int i = 0; i < 2; ++i) s.segment<4>(4 * i) << 0.01 * i, 0, 0.2, 0;
  for (int i = 0; i < 2; ++i) s.segment<3>(8 + 3 * i) << 0.01 * i, 0, -0.4;  // behind
  Types::GroupMask all;
  all.fill(true);
  Types::Interaction l = Types::Interaction::Ones();
  EXPECT_NE(f.interaction(depth::Triangulated{}, s, all, l), Status::ok);
  EXPECT_TRUE(l.isZero(0));
  Types::Measurement m = Types::Measurement::Ones();
  EXPECT_EQ(f.measurement(s, m), Status::behind_camera);
  EXPECT_TRUE(m.isZero(0));

  Mixed g;
  g.part<0>().rig = kRig;
  g.part<1>().rig = StereoRig<double>::parallel(0.12);
  EXPECT_THROW(g.validate(), std::invalid_argument);
  using ServoT = servo::Servo<Mixed, depth::Triangulated>;
  ServoT::Config c;
  c.features = g;
  EXPECT_THROW(ServoT{c}, std::invalid_argument);
}

// A stack of two halves of the points gives the servo of all the points, bit for bit, over a
// tracking run with a KF bank and the predictor feed-forward law: the host's arithmetic does
// not see the stack.
TEST(FeatureStack, TwoHalvesAreTheWholeToTheLastBit) {
  using Kf = predict::Bank<predict::KalmanFilter<predict::ConstantVelocity<double>>>;
  using Law = control::PredictorFeedForward;
  using Whole = servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated,
                             interaction::Current, Kf, Law>;
  using Split = servo::Servo<Halves, depth::Triangulated, interaction::Current, Kf, Law>;
  const auto target = ptest::square_target();
  const auto goal = ptest::view(0.35, 0.0, 0.0, 0.0);
  Whole::Config cw;
  cw.features.rig = kRig;
  cw.law = Law{control::Gain::constant(1.0)};
  cw.desired = ptest::stereo_features(kRig, goal, target);
  Split::Config cs;
  set_rig(cs.features);
  cs.law = cw.law;
  cs.desired = cw.desired;
  Whole whole(cw);
  Split split(cs);
  Pose<double> pose = ptest::view(0.5, 0.3, 0.05, -0.03, 0.08);
  int steps = 0;
  for (double t = 0; t < 3; t += 0.01, ++steps) {
    Pose<double> moved = pose;
    moved.translation().x() -= 0.02 * t;  // the target drifts at 2 cm/s
    if (steps % 3 == 0) {
      const Eigen::Matrix<double, 16, 1> m = ptest::stereo_features(kRig, moved, target);
      ASSERT_EQ(whole.observe(t, m), split.observe(t, m));
    }
    Twist<double> vw, vs;
    const Status a = whole.update(t, vw), b = split.update(t, vs);
    ASSERT_EQ(a, b) << t;
    for (int i = 0; i < 6; ++i) ASSERT_EQ(vw(i), vs(i)) << "t " << t << " row " << i;
    ASSERT_EQ(whole.state().error, split.state().error);
    pose = pose * twist_exp(vw, 0.01);
  }
  EXPECT_EQ(whole.state().status, Status::ok);
  EXPECT_LT(whole.state().error.cwiseAbs().maxCoeff(), 0.05);  // it did servo
}

// Two stereo image points and two triangulated points, one servo: from a displaced, yawed and
// tilted view the sensor reaches the goal pose.
TEST(FeatureStack, MixedStereoFeaturesConverge) {
  using ServoT = servo::Servo<Mixed, depth::Triangulated>;
  const auto target = ptest::square_target();
  const auto goal = ptest::view(0.35, 0.0, 0.0, 0.0);
  ServoT::Config c;
  set_rig(c.features);
  c.law = control::Proportional{control::Gain::constant(0.5)};
  const Eigen::Matrix<double, 16, 1> m_goal = ptest::stereo_features(kRig, goal, target);
  ServoT::GroupMask all;
  all.fill(true);
  ASSERT_EQ(c.features.features(depth::Triangulated{}, m_goal, all, c.desired), Status::ok);
  ServoT servo(c);
  Pose<double> pose = ptest::view(0.6, 0.5, 0.08, -0.05, 0.1);
  double t = 0;
  for (; t < 40; t += 0.01) {
    ASSERT_EQ(servo.observe(t, ptest::stereo_features(kRig, pose, target)), Status::ok);
    Twist<double> v;
    ASSERT_EQ(servo.update(t, v), Status::ok) << t;
    ASSERT_TRUE(all_finite(v));
    if (servo.state().error.cwiseAbs().maxCoeff() < 1e-5) break;
    pose = pose * twist_exp(v, 0.01);
  }
  EXPECT_LT(t, 40.0);
  EXPECT_LT((pose.translation() - goal.translation()).norm(), 1e-3);
  EXPECT_LT(Eigen::AngleAxisd(pose.linear().transpose() * goal.linear()).angle(), 1e-3);
}

// The same stack in the closed-loop simulator on the DENSO arm, 30 Hz cameras with a frame of
// latency, following a target that moves at 2 cm/s with a KF bank and the feed-forward law.
TEST(FeatureStack, TheSimulatorCatchesAMovingTargetWithAStack) {
  using Bank = predict::Bank<predict::KalmanFilter<predict::ConstantVelocity<double>>>;
  using ServoT = servo::Servo<Mixed, depth::Triangulated, interaction::Current, Bank,
                              control::PredictorFeedForward>;
  sim::Scenario sc;
  sc.target_points.resize(3, 4);
  sc.target_points << -0.05, 0.05, 0.05, -0.05, -0.05, -0.05, 0.05, 0.05, 0, 0, 0, 0;
  sc.sensor_T_target0.linear() =
      Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  sc.sensor_T_target0.translation() = Eigen::Vector3d(0.01, -0.01, 0.4);
  sc.target_T_grasp.translation() = Eigen::Vector3d(0, 0, -0.25);
  sc.motion =
      sim::TargetMotion::constant_velocity(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.02, 0, 0));
  sc.duration = 12;
  const sim::CameraModel cam;
  ServoT::Config c;
  const StereoRig<double> rig = StereoRig<double>::parallel(0.1);
  c.features.part<0>().rig = rig;
  c.features.part<1>().rig = rig;
  const double f = cam.camera.fx;  // the bank works in normalized coordinates
  c.predictor.model = predict::ConstantVelocity<double>(100.0 / f);  // σ_a 100 px/s²
  c.predictor.config.measurement_sigma = 1.0 / f;
  c.predictor.config.initial_variance = 100.0 / (f * f);
  c.law = control::PredictorFeedForward{control::Gain::constant(1.0)};
  c.desired = sim::desired_features<ServoT>(c, cam, sc);
  ServoT servo(c);
  const sim::Metrics m = sim::run_closed_loop(servo, cam, sim::ArmModel(), sc);
  EXPECT_EQ(m.stopped_cycles, 0);
  EXPECT_TRUE(m.caught);  // within 5 mm and 2° for 0.3 s while the target moves
}

}  // namespace
