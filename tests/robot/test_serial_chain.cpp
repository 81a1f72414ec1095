#include "parallax/robot/denso_vp6242.hpp"

#include "test_util.hpp"

namespace {

using parallax::robot::denso_vp6242;
using Joints = Eigen::Matrix<double, 6, 1>;

// The VP-6242 URDF written out independently: each joint origin from its parent link, rpy 0,
// then a rotation about the joint axis by q.
ptest::Iso3d urdf_forward(const Joints& q) {
  const Eigen::Vector3d origin[6] = {{0, 0, 0.155}, {0, 0, 0.125}, {0, 0, 0.210},
                                     {-0.075, 0, 0}, {0, 0, 0.210}, {0, 0, 0.070}};
  const Eigen::Vector3d axis[6] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(),
                                   Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                                   Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  ptest::Iso3d t = ptest::Iso3d::Identity();
  for (int i = 0; i < 6; ++i) {
    ptest::Iso3d joint = ptest::Iso3d::Identity();
    joint.translation() = origin[i];
    joint.linear() = Eigen::AngleAxisd(q(i), axis[i]).toRotationMatrix();
    t = t * joint;
  }
  return t;
}

Joints random_q(const parallax::robot::SerialChain<double, 6>& r) {
  Joints q;
  for (int i = 0; i < 6; ++i) q(i) = ptest::uniform(r.lower()(i), r.upper()(i));
  return q;
}

TEST(DensoVp6242, ForwardEqualsTheUrdfJointProduct) {
  const auto robot = denso_vp6242<double>();
  EXPECT_LT((robot.forward(Joints::Zero()).matrix() - urdf_forward(Joints::Zero()).matrix()).cwiseAbs().maxCoeff(), 1e-12);
  for (int i = 0; i < 2000; ++i) {
    Joints q;
    for (int k = 0; k < 6; ++k) q(k) = ptest::uniform(-M_PI, M_PI);
    const double err = (robot.forward(q).matrix() - urdf_forward(q).matrix()).cwiseAbs().maxCoeff();
    ASSERT_LT(err, 1e-12) << q.transpose();
  }
}

TEST(DensoVp6242, JacobiansEqualFiniteDifferencesOfForward) {
  const auto robot = denso_vp6242<double>();
  for (int i = 0; i < 1000; ++i) {
    const Joints q = random_q(robot);
    const parallax::Pose<double> t = robot.forward(q);
    Eigen::Matrix<double, 6, 6> fd_base, fd_flange;
    const double h = 1e-6;
    for (int k = 0; k < 6; ++k) {
      Joints dq = Joints::Zero();
      dq(k) = h;
      const parallax::Pose<double> tp = robot.forward(q + dq), tm = robot.forward(q - dq);
      // Base frame: v = ṗ; ω from Ṙ Rᵀ = [ω]×.
      fd_base.block<3, 1>(0, k) = (tp.translation() - tm.translation()) / (2 * h);
      const Eigen::Matrix3d w = (tp.linear() - tm.linear()) / (2 * h) * t.linear().transpose();
      fd_base.block<3, 1>(3, k) << w(2, 1), w(0, 2), w(1, 0);
      // Flange frame: the body twist, from T⁻¹ Ṫ.
      const Eigen::Matrix4d body = t.matrix().inverse() * (tp.matrix() - tm.matrix()) / (2 * h);
      fd_flange.block<3, 1>(0, k) = body.block<3, 1>(0, 3);
      fd_flange.block<3, 1>(3, k) << body(2, 1), body(0, 2), body(1, 0);
    }
    // Central differences, h = 1e-6 on a ~0.5 m arm: O(h²) + O(ε/h) ≈ 1e-10.
    EXPECT_LT((robot.jacobian_base(q) - fd_base).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT((robot.jacobian_flange(q) - fd_flange).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(DensoVp6242, LimitsAndHandEye) {
  const auto robot = denso_vp6242<double>();
  const double deg = M_PI / 180;
  EXPECT_NEAR(robot.lower()(2), 20 * deg, 1e-15);  // erratum 14: the narrower J3 range
  EXPECT_NEAR(robot.upper()(2), 160 * deg, 1e-15);
  EXPECT_NEAR(robot.upper()(5), 360 * deg, 1e-15);
  EXPECT_NEAR(robot.lower()(1), -120 * deg, 1e-15);
  EXPECT_EQ(robot.max_velocity()(0), parallax::robot::kDensoDefaultMaxVelocity);
  Joints q = Joints::Zero();
  EXPECT_FALSE(robot.within_limits(q));  // J3 = 0 is below its 20° limit
  q(2) = M_PI / 2;
  EXPECT_TRUE(robot.within_limits(q));
  q(0) = std::nan("");
  EXPECT_FALSE(robot.within_limits(q));
  const auto he = parallax::robot::thesis_flange_T_sensor<double>();
  EXPECT_NEAR(he.linear().determinant(), 1.0, 1e-15);
  EXPECT_EQ(he.linear()(0, 1), -1.0);
  EXPECT_EQ(he.linear()(2, 2), -1.0);
}

TEST(SerialChain, ValidationNamesTheJoint) {
  auto robot = denso_vp6242<double>();
  try {
    robot.set_max_velocity(2, -1.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joint 3"), std::string::npos) << e.what();
  }
  std::array<parallax::robot::DhRow<double>, 2> dh = {{{0, 0, 0.1, 0}, {0, 0, 0.1, 0}}};
  EXPECT_THROW((parallax::robot::SerialChain<double, 2>(dh, Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1),
                                                         Eigen::Vector2d(1, 1))),
               std::invalid_argument);
}

TEST(SerialChain, FloatForwardAgreesWithDouble) {
  const auto rd = denso_vp6242<double>();
  const auto rf = denso_vp6242<float>();
  for (int i = 0; i < 100; ++i) {
    const Joints q = random_q(rd);
    const Eigen::Matrix4d md = rd.forward(q).matrix();
    const Eigen::Matrix4f mf = rf.forward(q.cast<float>()).matrix();
    EXPECT_LT((mf.cast<double>() - md).cwiseAbs().maxCoeff(), 1e-5);
  }
}

}  // namespace
