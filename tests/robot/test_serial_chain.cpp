#include "parallax/robot/denso_vp6242.hpp"
#include "test_util.hpp"

namespace {

using parallax::robot::denso_vp6242;
using Joints = Eigen::Matrix<double, 6, 1>;

// The VP-6242 URDF written out independently: each joint origin from its parent link, rpy 0,
// then a rotation about the joint axis by q.
ptest::Iso3d urdf_forward(const Joints& q) {
  const Eigen::Vector3d origin[6] = {{0, 0, 0.155},  {0, 0, 0.125}, {0, 0, 0.210},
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
  EXPECT_LT((robot.forward(Joints::Zero()).matrix() - urdf_forward(Joints::Zero()).matrix())
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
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
  EXPECT_THROW((parallax::robot::SerialChain<double, 2>(
                   dh, Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 1))),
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

#include "parallax/robot/puma_260.hpp"

namespace {

// Thesis eq B.1 with erratum 16 (its third row is `S23, 0, −C23, a2 S2`), written out here
// from the thesis, against the first three rows of puma_260()'s Table B.2 chain, at random
// joint angles; and the whole chain's wrist position against ⁰T₃ · (0, 0, d4) (eq B.2's last
// column at d6 = 0 is (0, 0, d4): the wrist centre).
TEST(Puma260, TheCorrectedEqB1IsTheTableB2Chain) {
  const auto puma = parallax::robot::puma_260<double>();
  std::array<parallax::robot::DhRow<double>, 3> first;
  for (int i = 0; i < 3; ++i) first[i] = puma.dh()[i];
  const parallax::robot::SerialChain<double, 3> arm(
      first, Eigen::Vector3d::Constant(-7), Eigen::Vector3d::Constant(7), Eigen::Vector3d::Ones());
  const double a2 = parallax::robot::kPuma260A2, d3 = parallax::robot::kPuma260D3,
               d4 = parallax::robot::kPuma260D4;
  for (int k = 0; k < 200; ++k) {
    const Joints q = random_q(puma);
    const double c1 = std::cos(q(0)), s1 = std::sin(q(0)), c2 = std::cos(q(1)), s2 = std::sin(q(1));
    const double c3 = std::cos(q(2)), s3 = std::sin(q(2));
    Eigen::Matrix4d b1;
    b1 << c1 * c2 * c3 - c1 * s2 * s3, s1, c1 * s2 * c3 + c1 * c2 * s3, a2 * c1 * c2 - d3 * s1,
        c2 * c3 * s1 - s1 * s2 * s3, -c1, s1 * s2 * c3 + s1 * c2 * s3, d3 * c1 + a2 * s1 * c2,
        s2 * c3 + c2 * s3, 0, s2 * s3 - c2 * c3, a2 * s2,  // erratum 16
        0, 0, 0, 1;
    const Eigen::Matrix4d t3 = arm.forward(q.head<3>()).matrix();
    EXPECT_LT((t3 - b1).cwiseAbs().maxCoeff(), 1e-14);
    // The printed third row (before erratum 16) is not the chain.
    EXPECT_GT(std::abs(t3(2, 0) - (s2 * c3 - c2 * s3)) + std::abs(t3(2, 2) - (s2 * s3 - c2 * s3)),
              1e-6);
    Joints q_wrist = q;
    const Eigen::Vector3d wrist = (b1 * Eigen::Vector4d(0, 0, d4, 1)).head<3>();
    // The wrist centre does not move with q4…q6 (a spherical wrist) and is where d6 starts.
    q_wrist.tail<3>().setRandom();
    const parallax::Pose<double> tip = puma.forward(q_wrist);
    EXPECT_LT(
        (tip.translation() - tip.linear().col(2) * parallax::robot::kPuma260D6 - wrist).norm(),
        1e-14);
  }
}

}  // namespace

namespace {

// The PUMA 260 preset in float agrees with double (its template parameter is used, not only
// double): positions within 1e-5 m at random joint angles.
TEST(Puma260, FloatForwardAgreesWithDouble) {
  const auto pd = parallax::robot::puma_260<double>();
  const auto pf = parallax::robot::puma_260<float>();
  for (int k = 0; k < 100; ++k) {
    const Joints q = random_q(pd);
    const Eigen::Vector3d a = pd.forward(q).translation();
    const Eigen::Vector3f b = pf.forward(q.cast<float>()).translation();
    EXPECT_LT((a - b.cast<double>()).norm(), 1e-5);
  }
}

}  // namespace
