// The triangulated 3-D point feature: its interaction matrix and both velocity maps against
// finite differences of the geometry (written here from p' = exp(ξh)⁻¹ p and x = X/Z), its
// measurement ↔ feature round trip, and a servo on it, for float and double.
#include "parallax/servo/servo.hpp"
#include "parallax/servo/stereo_point_3d.hpp"
#include "servo_util.hpp"

namespace {

using namespace parallax;

StereoRig<double> rig_of(int k) {
  return k == 0 ? StereoRig<double>::parallel(0.08)
                : StereoRig<double>::verged(0.11, 20 * M_PI / 180);
}

Eigen::Matrix<double, 6, 1> random_twist() {
  Eigen::Matrix<double, 6, 1> xi;
  for (int i = 0; i < 6; ++i) xi(i) = ptest::uniform(-0.5, 0.5);
  return xi;
}

TEST(StereoPoints3D, InteractionMatchesFiniteDifferencesOfTheSensorMotion) {
  using F = servo::StereoPoints3D<double, 2>;
  for (int k = 0; k < 2; ++k) {
    F f;
    f.rig = rig_of(k);
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::Matrix<double, 6, 1> s;
      for (int i = 0; i < 2; ++i)
        s.segment<3>(3 * i) << ptest::uniform(-0.1, 0.1), ptest::uniform(-0.1, 0.1),
            ptest::uniform(0.2, 1.0);
      Eigen::Matrix<double, 6, 6> l;
      ASSERT_EQ(f.interaction(depth::Triangulated{}, s, {true, true}, l), Status::ok);
      const Eigen::Matrix<double, 6, 1> xi = random_twist();
      const double h = 1e-6;
      Eigen::Matrix<double, 6, 1> fd;
      for (int i = 0; i < 2; ++i) {
        const Eigen::Vector3d p = s.segment<3>(3 * i);
        const Eigen::Vector3d plus = ptest::reference_twist_exp(xi, h).inverse() * p;
        const Eigen::Vector3d minus = ptest::reference_twist_exp(xi, -h).inverse() * p;
        fd.segment<3>(3 * i) = (plus - minus) / (2 * h);
      }
      EXPECT_LT((l * xi - fd).cwiseAbs().maxCoeff(), 1e-8) << "rig " << k << " trial " << trial;
    }
  }
}

TEST(StereoPoints3D, MeasurementAndFeaturesRoundTrip) {
  using F = servo::StereoPoints3D<double, 3>;
  for (int k = 0; k < 2; ++k) {
    F f;
    f.rig = rig_of(k);
    Eigen::Matrix<double, 9, 1> s;
    s << 0.02, -0.03, 0.4, -0.05, 0.01, 0.5, 0.0, 0.04, 0.3;
    Eigen::Matrix<double, 12, 1> m;
    ASSERT_EQ(f.measurement(s, m), Status::ok);
    // The measurement is each camera's x = X/Z of the point in that camera (written here).
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d pl = f.rig.left_T_sensor * Eigen::Vector3d(s.segment<3>(3 * i));
      const Eigen::Vector3d pr = f.rig.right_T_sensor * Eigen::Vector3d(s.segment<3>(3 * i));
      EXPECT_NEAR(m(4 * i), pl.x() / pl.z(), 1e-15);
      EXPECT_NEAR(m(4 * i + 1), pl.y() / pl.z(), 1e-15);
      EXPECT_NEAR(m(4 * i + 2), pr.x() / pr.z(), 1e-15);
      EXPECT_NEAR(m(4 * i + 3), pr.y() / pr.z(), 1e-15);
    }
    Eigen::Matrix<double, 9, 1> back = Eigen::Matrix<double, 9, 1>::Constant(7.0);
    ASSERT_EQ(f.features(depth::Triangulated{}, m, {true, false, true}, back), Status::ok);
    EXPECT_LT((back.segment<3>(0) - s.segment<3>(0)).norm(), 1e-12);
    EXPECT_EQ(back.segment<3>(3), Eigen::Vector3d::Constant(7.0));  // unused: left as it was
    EXPECT_LT((back.segment<3>(6) - s.segment<3>(6)).norm(), 1e-12);
  }
}

TEST(StereoPoints3D, VelocityMapsMatchFiniteDifferences) {
  using F = servo::StereoPoints3D<double, 2>;
  for (int k = 0; k < 2; ++k) {
    F f;
    f.rig = rig_of(k);
    Eigen::Matrix<double, 6, 1> s;
    s << 0.03, -0.02, 0.45, -0.04, 0.05, 0.6;
    const depth::Triangulated d;
    const Eigen::Matrix<double, 6, 1> xi = random_twist();
    const double h = 1e-6;
    // Ego-motion: the image motion of the points at rest while the sensor moves by xi.
    Eigen::Matrix<double, 8, 1> m_dot, fd;
    f.measurement_rate(d, s, {true, true}, Eigen::Matrix<double, 6, 6>::Zero(), xi, m_dot);
    Eigen::Matrix<double, 6, 1> sp, sm;
    for (int i = 0; i < 2; ++i) {
      sp.segment<3>(3 * i) =
          ptest::reference_twist_exp(xi, h).inverse() * Eigen::Vector3d(s.segment<3>(3 * i));
      sm.segment<3>(3 * i) =
          ptest::reference_twist_exp(xi, -h).inverse() * Eigen::Vector3d(s.segment<3>(3 * i));
    }
    Eigen::Matrix<double, 8, 1> mp, mm;
    ASSERT_EQ(f.measurement(sp, mp), Status::ok);
    ASSERT_EQ(f.measurement(sm, mm), Status::ok);
    fd = (mp - mm) / (2 * h);
    EXPECT_LT((m_dot - fd).cwiseAbs().maxCoeff(), 1e-7) << "rig " << k;
    // The target's own motion: a point moving by p_dot shows as m_dot; feature_rate gives it back.
    const Eigen::Matrix<double, 6, 1> p_dot = random_twist();
    Eigen::Matrix<double, 8, 1> mp2, mm2;
    ASSERT_EQ(f.measurement(Eigen::Matrix<double, 6, 1>(s + h * p_dot), mp2), Status::ok);
    ASSERT_EQ(f.measurement(Eigen::Matrix<double, 6, 1>(s - h * p_dot), mm2), Status::ok);
    Eigen::Matrix<double, 6, 1> s_dot;
    f.feature_rate(d, s, {true, true}, Eigen::Matrix<double, 8, 1>((mp2 - mm2) / (2 * h)), s_dot);
    EXPECT_LT((s_dot - p_dot).cwiseAbs().maxCoeff(), 1e-6) << "rig " << k;
    f.feature_rate(d, s, {true, false}, Eigen::Matrix<double, 8, 1>((mp2 - mm2) / (2 * h)), s_dot);
    EXPECT_EQ(s_dot.segment<3>(3), Eigen::Vector3d::Zero());
  }
}

TEST(StereoPoints3D, BadPointsGiveAStatusAndAZeroMatrix) {
  using F = servo::StereoPoints3D<double, 2>;
  F f;
  f.rig = rig_of(1);
  Eigen::Matrix<double, 6, 6> l;
  Eigen::Matrix<double, 6, 1> s;
  s << 0, 0, 0.5, 0, 0, -0.2;  // the second point behind the rig
  EXPECT_EQ(f.interaction(depth::Triangulated{}, s, {true, true}, l), Status::invalid_depth);
  EXPECT_TRUE(l.isZero());
  EXPECT_EQ(f.interaction(depth::Triangulated{}, s, {true, false}, l), Status::ok);  // unused
  Eigen::Matrix<double, 8, 1> m;
  EXPECT_EQ(f.measurement(s, m), Status::behind_camera);
  s(0) = NAN;
  EXPECT_EQ(f.interaction(depth::Triangulated{}, s, {true, true}, l), Status::non_finite_input);
  EXPECT_TRUE(l.isZero());
  // A pair whose rays miss by far more than max_residual: an outlier, not a point.
  Eigen::Matrix<double, 8, 1> bad;
  bad << 0.0, 0.0, -0.05, 0.4, 0.01, 0.01, -0.04, 0.01;
  Eigen::Matrix<double, 6, 1> out;
  EXPECT_EQ(f.features(depth::Triangulated{}, bad, {true, true}, out), Status::outlier);
}

template <class S>
class StereoPoints3DServo : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(StereoPoints3DServo, Scalars);

// The host runs the 3-D point feature with no edit: from a displaced, yawed and tilted view the
// sensor reaches the goal pose.
TYPED_TEST(StereoPoints3DServo, ConvergesToTheGoalPose) {
  using S = TypeParam;
  using ServoT = servo::Servo<servo::StereoPoints3D<S, 4>, depth::Triangulated>;
  const auto target = ptest::square_target();
  const auto goal = ptest::view(0.35, 0.0, 0.0, 0.0);
  const auto start = ptest::view(0.6, 0.5, 0.08, -0.05, 0.1);
  typename ServoT::Config c;
  c.features.rig = StereoRig<S>::verged(S(0.11), S(20 * M_PI / 180));
  c.law = control::Proportional{control::Gain::constant(0.5)};
  const Points<double, 4> at_goal = goal.inverse() * target;
  for (int i = 0; i < 4; ++i) c.desired.template segment<3>(3 * i) = at_goal.col(i).cast<S>();
  ServoT servo(c);
  const StereoRig<double> rig = StereoRig<double>::verged(0.11, 20 * M_PI / 180);
  Pose<double> pose = start;
  double t = 0;
  for (; t < 40; t += 0.01) {
    Eigen::Matrix<double, 16, 1> m = ptest::stereo_features(rig, pose, target);
    ASSERT_EQ(servo.observe(S(t), m.cast<S>()), Status::ok);
    Twist<S> v;
    ASSERT_EQ(servo.update(S(t), v), Status::ok) << t;
    ASSERT_TRUE(all_finite(v));
    if (servo.state().error.cwiseAbs().maxCoeff() < S(1e-4)) break;  // 0.1 mm
    pose = pose * twist_exp(Twist<double>(v.template cast<double>()), 0.01);
  }
  EXPECT_LT(t, 40.0);
  EXPECT_LT((pose.translation() - goal.translation()).norm(), 1e-3);
  // The measurement the servo formed s from is what the rig sees, to the scalar's precision.
  const double tol = std::is_same_v<S, float> ? 1e-5 : 1e-12;
  EXPECT_LT((servo.state().measurement.template cast<double>() -
             ptest::stereo_features(rig, pose, target))
                .cwiseAbs()
                .maxCoeff(),
            tol);
}

TEST(StereoPoints3DServo, RefusesADesiredPointBehindTheRig) {
  using ServoT = servo::Servo<servo::StereoPoints3D<double, 4>, depth::Triangulated>;
  ServoT::Config c;
  c.desired.setZero();  // every point at the sensor origin: no view
  EXPECT_THROW(ServoT{c}, std::invalid_argument);
  for (int i = 0; i < 4; ++i) c.desired.segment<3>(3 * i) << 0.01 * i, 0, 0.4;
  ServoT servo(c);
  Eigen::Matrix<double, 12, 1> bad = c.desired;
  bad(2) = -0.4;
  EXPECT_EQ(servo.set_desired(bad), Status::behind_camera);  // no view
  EXPECT_EQ(servo.config().desired, c.desired);
}

}  // namespace
