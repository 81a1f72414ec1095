#include "parallax/camera/stereo_rig.hpp"
#include "test_util.hpp"

namespace {

using parallax::StereoRig;
using parallax::Vec3;

TEST(StereoRig, ParallelCamerasSitAtMinusPlusHalfBaseline) {
  const auto rig = StereoRig<double>::parallel(0.08);
  EXPECT_TRUE(rig.left_center().isApprox(Vec3<double>(-0.04, 0, 0)));
  EXPECT_TRUE(rig.right_center().isApprox(Vec3<double>(0.04, 0, 0)));
  EXPECT_TRUE(rig.left_T_sensor.linear().isIdentity());
  EXPECT_NEAR(rig.baseline(), 0.08, 1e-15);
  // Eq 2.26: x_l = (X + b/2)/Z.
  parallax::Vec4<double> s;
  ASSERT_EQ(rig.project(Vec3<double>(0.1, 0.05, 0.5), s), parallax::Status::ok);
  EXPECT_NEAR(s(0), (0.1 + 0.04) / 0.5, 1e-15);
  EXPECT_NEAR(s(2), (0.1 - 0.04) / 0.5, 1e-15);
  EXPECT_NEAR(s(1), 0.1, 1e-15);
}

TEST(StereoRig, VergedCamerasToeIn) {
  const double th = 30 * M_PI / 180;
  const auto rig = StereoRig<double>::verged(0.11, th);
  // The left optical axis is (sin θ, 0, cos θ) in {S} (eq 2.59), the right (−sin θ, 0, cos θ).
  const Vec3<double> left_axis = rig.left_T_sensor.linear().transpose() * Vec3<double>::UnitZ();
  const Vec3<double> right_axis = rig.right_T_sensor.linear().transpose() * Vec3<double>::UnitZ();
  EXPECT_TRUE(left_axis.isApprox(Vec3<double>(std::sin(th), 0, std::cos(th))));
  EXPECT_TRUE(right_axis.isApprox(Vec3<double>(-std::sin(th), 0, std::cos(th))));
  EXPECT_TRUE(rig.left_center().isApprox(Vec3<double>(-0.055, 0, 0)));
  // Eqs 2.62–2.63: X = X_l cos θ + Z_l sin θ − b/2, Z = −X_l sin θ + Z_l cos θ.
  const Vec3<double> p(0.03, -0.02, 0.4);
  const Vec3<double> pl = rig.left_T_sensor * p;
  EXPECT_NEAR(p.x(), pl.x() * std::cos(th) + pl.z() * std::sin(th) - 0.055, 1e-15);
  EXPECT_NEAR(p.z(), -pl.x() * std::sin(th) + pl.z() * std::cos(th), 1e-15);
  // And the independent hand-written rig of the tests agrees.
  const auto hand = ptest::hand_rig(0.11, th);
  EXPECT_TRUE(hand.l_T_s.matrix().isApprox(rig.left_T_sensor.matrix(), 1e-14));
  EXPECT_TRUE(hand.r_T_s.matrix().isApprox(rig.right_T_sensor.matrix(), 1e-14));
}

TEST(StereoRig, ValidationThrowsWithAClearMessage) {
  ptest::expect_invalid_argument([] { StereoRig<double>::parallel(0.0); }, "baseline");
  ptest::expect_invalid_argument([] { StereoRig<double>::parallel(-0.1); }, "baseline");
  ptest::expect_invalid_argument([] { StereoRig<double>::parallel(std::nan("")); }, "baseline");
  ptest::expect_invalid_argument([] { StereoRig<double>::verged(0.1, M_PI / 2); }, "theta");
  ptest::expect_invalid_argument([] { StereoRig<double>::verged(0.1, -2.0); }, "theta");
  ptest::expect_invalid_argument([] { StereoRig<float>::verged(0.1f, INFINITY); }, "theta");
  parallax::Pose<double> bad = parallax::Pose<double>::Identity();
  bad.linear()(0, 0) = 2.0;
  ptest::expect_invalid_argument(
      [&] { StereoRig<double>::from_extrinsics(bad, parallax::Pose<double>::Identity()); },
      "orthonormal");
  ptest::expect_invalid_argument(
      [] {
        StereoRig<double>::from_extrinsics(parallax::Pose<double>::Identity(),
                                           parallax::Pose<double>::Identity());
      },
      "baseline");
  parallax::Pose<double> nan_pose = parallax::Pose<double>::Identity();
  nan_pose.translation().x() = std::nan("");
  ptest::expect_invalid_argument(
      [&] { StereoRig<double>::from_extrinsics(nan_pose, parallax::Pose<double>::Identity()); },
      "finite");
}

TEST(StereoRig, FromExtrinsicsKeepsAnyValidPair) {
  parallax::Pose<double> l = parallax::Pose<double>::Identity();
  l.linear() = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
  l.translation() = Vec3<double>(0.1, 0.2, 0.3);
  const auto rig = StereoRig<double>::from_extrinsics(l, parallax::Pose<double>::Identity());
  EXPECT_TRUE(rig.left_T_sensor.isApprox(l));
  EXPECT_GT(rig.baseline(), 0.0);
}

TEST(StereoRig, ProjectRejectsPointsBehindEitherCamera) {
  const auto rig = StereoRig<double>::verged(0.11, 0.5);
  parallax::Vec4<double> s;
  EXPECT_EQ(rig.project(Vec3<double>(0, 0, -0.5), s), parallax::Status::behind_camera);
  EXPECT_TRUE(s.isZero());
  // Far to the right and close: in front of the toed-in left camera, behind the right one.
  EXPECT_EQ(rig.project(Vec3<double>(1.0, 0, 0.05), s), parallax::Status::behind_camera);
  EXPECT_EQ(rig.project(Vec3<double>(std::nan(""), 0, 0.5), s), parallax::Status::non_finite_input);
  // The N-point overload stacks the same features, and one bad point zeroes them all.
  Eigen::Matrix<double, 3, 2> two;
  two << 0.01, 0.02, -0.03, 0.01, 0.5, 0.6;
  Eigen::Matrix<double, 8, 1> stacked;
  ASSERT_EQ(rig.project(two, stacked), parallax::Status::ok);
  ASSERT_EQ(rig.project(Vec3<double>(two.col(1)), s), parallax::Status::ok);
  EXPECT_EQ(stacked.tail<4>(), s);
  two(2, 1) = -0.5;
  EXPECT_EQ(rig.project(two, stacked), parallax::Status::behind_camera);
  EXPECT_TRUE(stacked.isZero());
}

}  // namespace
