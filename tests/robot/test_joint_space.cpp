#include "parallax/interaction/stereo.hpp"
#include "parallax/robot/denso_vp6242.hpp"
#include "parallax/robot/joint_space.hpp"
#include "test_util.hpp"

namespace {

using namespace parallax;
using J6 = Eigen::Matrix<double, 6, 1>;

// Stereo features of world points seen by the rig on the arm at joints q.
Eigen::Matrix<double, 16, 1> features(const robot::SerialChain<double, 6>& arm, const J6& q,
                                      const Pose<double>& f_T_s, const StereoRig<double>& rig,
                                      const Points<double, 4>& world) {
  const Pose<double> w_T_s = arm.forward(q) * f_T_s;
  const Points<double, 4> p_s = w_T_s.inverse() * world;
  Eigen::Matrix<double, 16, 1> s;
  rig.project(p_s, s);
  return s;
}

struct Scene {
  robot::SerialChain<double, 6> arm = robot::denso_vp6242<double>();
  Pose<double> f_T_s = robot::thesis_flange_T_sensor<double>();
  StereoRig<double> rig = StereoRig<double>::verged(0.11, 30 * M_PI / 180);
  J6 q = (J6() << 0.1, 0.3, 1.6, 0.05, 1.1, 0.2).finished();
  Points<double, 4> world;
  Scene() {
    // A target 0.4 m below the sensor.
    const Pose<double> w_T_s = arm.forward(q) * f_T_s;
    Points<double, 4> local;
    local << -0.04, 0.04, 0.04, -0.04, -0.04, -0.04, 0.04, 0.04, 0.4, 0.4, 0.42, 0.42;
    for (int i = 0; i < 4; ++i) world.col(i) = w_T_s * Eigen::Vector3d(local.col(i));
  }
};

TEST(JointSpace, TotalJacobianEqualsFiniteDifferencesOfTheFeatures) {
  Scene sc;
  for (int trial = 0; trial < 50; ++trial) {
    J6 q = sc.q;
    for (int k = 0; k < 6; ++k) q(k) += ptest::uniform(-0.05, 0.05);
    const Pose<double> w_T_s = sc.arm.forward(q) * sc.f_T_s;
    Points<double, 4> p_s;
    for (int i = 0; i < 4; ++i) p_s.col(i) = w_T_s.inverse() * Eigen::Vector3d(sc.world.col(i));
    Eigen::Matrix<double, 16, 6> l;
    ASSERT_EQ((stereo_point_interaction<double, 4>(sc.rig, p_s, l)), Status::ok);
    const Eigen::Matrix<double, 16, 6> jt = robot::total_jacobian(l, sc.arm, q, sc.f_T_s);
    Eigen::Matrix<double, 16, 6> fd;
    for (int k = 0; k < 6; ++k) {
      J6 dq = J6::Zero();
      dq(k) = 1e-6;
      fd.col(k) = (features(sc.arm, q + dq, sc.f_T_s, sc.rig, sc.world) -
                   features(sc.arm, q - dq, sc.f_T_s, sc.rig, sc.world)) /
                  2e-6;
    }
    EXPECT_LT(ptest::rel_err(jt, fd), 1e-6);  // central differences, h = 1e-6 rad
  }
}

TEST(JointSpace, TheJointLawReducesTheErrorAndTheTwistMapIsConsistent) {
  Scene sc;
  const Eigen::Matrix<double, 16, 1> desired = features(sc.arm, sc.q, sc.f_T_s, sc.rig, sc.world);
  J6 q = sc.q + (J6() << 0.05, -0.04, 0.03, 0.05, -0.05, 0.04).finished();
  const double e0 = (features(sc.arm, q, sc.f_T_s, sc.rig, sc.world) - desired).norm();
  const pinv::DampedLeastSquares dls(1e-3, 1e-3);
  for (int k = 0; k < 400; ++k) {
    const Pose<double> w_T_s = sc.arm.forward(q) * sc.f_T_s;
    Points<double, 4> p_s;
    for (int i = 0; i < 4; ++i) p_s.col(i) = w_T_s.inverse() * Eigen::Vector3d(sc.world.col(i));
    Eigen::Matrix<double, 16, 6> l;
    stereo_point_interaction<double, 4>(sc.rig, p_s, l);
    const Eigen::Matrix<double, 16, 1> e =
        features(sc.arm, q, sc.f_T_s, sc.rig, sc.world) - desired;
    J6 qd;
    ASSERT_EQ(robot::joint_space_law(l, e, sc.arm, q, sc.f_T_s, 1.0, dls, qd), Status::ok);
    q += qd * 0.01;
  }
  const double e1 = (features(sc.arm, q, sc.f_T_s, sc.rig, sc.world) - desired).norm();
  EXPECT_LT(e1, 0.05 * e0);  // exp(−κ t) over 4 s: 0.018
  // twist_to_joints: J_flange q̇ equals the flange twist of the commanded sensor twist.
  Twist<double> v;
  v << 0.02, -0.01, 0.03, 0.1, -0.05, 0.2;
  J6 qd;
  ASSERT_EQ(robot::twist_to_joints(sc.arm, sc.q, sc.f_T_s, v, dls, qd), Status::ok);
  const Twist<double> vf = velocity_twist(sc.f_T_s) * v;
  EXPECT_LT((sc.arm.jacobian_flange(sc.q) * qd - vf).norm(), 1e-9);
  Twist<double> bad = v;
  bad(2) = std::nan("");
  EXPECT_EQ(robot::twist_to_joints(sc.arm, sc.q, sc.f_T_s, bad, dls, qd), Status::non_finite_input);
  EXPECT_TRUE(qd.isZero());
}

}  // namespace
