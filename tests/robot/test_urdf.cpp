// Robots from URDF (<parallax/robot/urdf.hpp>):
// - the project's DENSO VP-6242 URDF (robots/denso_vp6242.urdf) agrees with the DH preset
//   denso_vp6242() to 1e-12 over random q, limits and Jacobian included;
// - a 7-joint arm and a gantry with prismatic and continuous joints agree with forward
//   kinematics computed independently with numpy from the XML (tests/robot/urdf_fk.py);
// - every Jacobian agrees with central finite differences of `forward`;
// - a mimic or floating joint, a missing link, a tip not below the base, a file that is not
//   there or not URDF give UrdfError naming the file and the joint or link.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "parallax/robot/denso_vp6242.hpp"
#include "parallax/robot/urdf.hpp"

namespace {

using namespace parallax;
using namespace parallax::robot;

const std::string kRobots = PARALLAX_ROBOTS_DIR;
const std::string kFk = PARALLAX_URDF_FK_DIR;

Eigen::VectorXd random_q(const UrdfChain& c, std::mt19937_64& gen) {
  Eigen::VectorXd q(c.joints());
  for (int i = 0; i < c.joints(); ++i) {
    const double lo = std::isfinite(c.joint(i).lower) ? c.joint(i).lower : -M_PI;
    const double hi = std::isfinite(c.joint(i).upper) ? c.joint(i).upper : M_PI;
    q(i) = std::uniform_real_distribution<double>(lo, hi)(gen);
  }
  return q;
}

TEST(Urdf, TheDensoUrdfAgreesWithTheDhPresetTo1e12) {
  const UrdfChain u = load_urdf(kRobots + "/denso_vp6242.urdf", "base_link", "link6");
  const SerialChain<double, 6> dh = denso_vp6242<double>();
  ASSERT_EQ(u.joints(), 6);  // the six fixed joints folded in
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(u.joint(i).lower, dh.lower()(i), 1e-15) << i;
    EXPECT_NEAR(u.joint(i).upper, dh.upper()(i), 1e-15) << i;
    EXPECT_EQ(u.joint(i).max_velocity, dh.max_velocity()(i)) << i;
    EXPECT_EQ(u.joint(i).name, "joint" + std::to_string(i + 1));
  }
  std::mt19937_64 gen(3);
  double worst_p = 0, worst_r = 0, worst_j = 0;
  for (int k = 0; k < 1000; ++k) {
    const Eigen::VectorXd q = random_q(u, gen);
    const Eigen::Matrix<double, 6, 1> q6 = q;
    const Pose<double> a = u.forward(q), b = dh.forward(q6);
    worst_p = std::max(worst_p, (a.translation() - b.translation()).norm());
    worst_r = std::max(worst_r, (a.linear() - b.linear()).cwiseAbs().maxCoeff());
    worst_j = std::max(worst_j, (u.jacobian_base(q) - dh.jacobian_base(q6)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_p, 1e-12);
  EXPECT_LT(worst_r, 1e-12);
  EXPECT_LT(worst_j, 1e-12);
  RecordProperty("worst_position_m", std::to_string(worst_p));
}

/// Compares `forward` with urdf_fk.py's poses in `file` (q then R row-major then t).
void expect_numpy_fk(const std::string& urdf, const std::string& base, const std::string& tip,
                     const std::string& file, int joints) {
  const std::string path = kFk + "/" + file;
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << path << " not written (python3-numpy missing?)";
  const UrdfChain c = load_urdf(kRobots + "/" + urdf, base, tip);
  ASSERT_EQ(c.joints(), joints);
  std::ifstream in(path);
  std::string line;
  int rows = 0;
  double worst = 0;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    Eigen::VectorXd q(joints);
    for (int i = 0; i < joints; ++i) ss >> q(i);
    Mat3<double> r;
    Vec3<double> t;
    for (int i = 0; i < 9; ++i) ss >> r(i / 3, i % 3);
    for (int i = 0; i < 3; ++i) ss >> t(i);
    ASSERT_FALSE(ss.fail()) << line;
    const Pose<double> p = c.forward(q);
    worst = std::max({worst, (p.linear() - r).cwiseAbs().maxCoeff(),
                      (p.translation() - t).cwiseAbs().maxCoeff()});
    EXPECT_EQ(c.check(q), Status::ok);
    ++rows;
  }
  EXPECT_EQ(rows, 50);
  EXPECT_LT(worst, 1e-12);
}

TEST(Urdf, ASevenJointArmAgreesWithNumpy) {
  expect_numpy_fk("seven_dof_arm.urdf", "base_link", "tool0", "seven_dof_arm.fk", 7);
}

TEST(Urdf, APrismaticAndContinuousGantryAgreesWithNumpy) {
  expect_numpy_fk("prismatic_gantry.urdf", "world", "tip", "prismatic_gantry.fk", 4);
  const UrdfChain c = load_urdf(kRobots + "/prismatic_gantry.urdf", "world", "tip");
  EXPECT_EQ(c.joint(0).type, UrdfJoint::Type::prismatic);
  EXPECT_EQ(c.joint(1).type, UrdfJoint::Type::continuous);
  EXPECT_TRUE(std::isinf(c.joint(1).upper));
  EXPECT_TRUE(std::isinf(c.joint(1).max_velocity));  // no <limit>: no speed limit given
  EXPECT_NEAR(c.joint(3).axis.norm(), 1.0, 1e-15);   // (1 1 0) normalised
}

/// Central differences of `forward`: the tip's velocity and angular velocity (from
/// R(q + h e_i) R(q − h e_i)ᵀ) per joint, against `jacobian_base`, and `jacobian_tip`
/// against the base Jacobian rotated into the tip frame.
void expect_jacobian_matches_finite_differences(const UrdfChain& c, unsigned seed) {
  std::mt19937_64 gen(seed);
  const double h = 1e-6;
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd q = random_q(c, gen);
    for (int i = 0; i < c.joints(); ++i) {  // keep q ± h inside the limits
      q(i) = std::min(std::max(q(i), c.joint(i).lower + 2 * h), c.joint(i).upper - 2 * h);
    }
    const UrdfChain::Jacobian j = c.jacobian_base(q);
    for (int i = 0; i < c.joints(); ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp(i) += h;
      qm(i) -= h;
      const Pose<double> a = c.forward(qp), b = c.forward(qm);
      const Vec3<double> v = (a.translation() - b.translation()) / (2 * h);
      const Eigen::AngleAxisd d(a.linear() * b.linear().transpose());
      const Vec3<double> w = d.axis() * d.angle() / (2 * h);
      EXPECT_LT((Vec3<double>(j.block<3, 1>(0, i)) - v).norm(), 1e-7) << "joint " << i;
      EXPECT_LT((Vec3<double>(j.block<3, 1>(3, i)) - w).norm(), 1e-7) << "joint " << i;
    }
    const Mat3<double> rt = c.forward(q).linear().transpose();
    const UrdfChain::Jacobian jt = c.jacobian_tip(q);
    for (int i = 0; i < c.joints(); ++i)
      EXPECT_LT(
          (Vec3<double>(jt.block<3, 1>(3, i)) - rt * Vec3<double>(j.block<3, 1>(3, i))).norm(),
          1e-14);
  }
}

TEST(Urdf, JacobiansMatchFiniteDifferences) {
  expect_jacobian_matches_finite_differences(
      load_urdf(kRobots + "/seven_dof_arm.urdf", "base_link", "tool0"), 1);
  expect_jacobian_matches_finite_differences(
      load_urdf(kRobots + "/prismatic_gantry.urdf", "world", "tip"), 2);
  expect_jacobian_matches_finite_differences(
      load_urdf(kRobots + "/denso_vp6242.urdf", "base_link", "link6"), 3);
}

TEST(Urdf, ASubChainStartsAtAnyLink) {
  const UrdfChain full = load_urdf(kRobots + "/seven_dof_arm.urdf", "base_link", "tool0");
  const UrdfChain wrist = load_urdf(kRobots + "/seven_dof_arm.urdf", "l4", "tool0");
  EXPECT_EQ(wrist.joints(), 3);
  EXPECT_EQ(wrist.joint(0).name, "a5");
}

TEST(Urdf, CheckRefusesAWrongSizeANanAndAJointOutsideItsLimits) {
  const UrdfChain c = load_urdf(kRobots + "/seven_dof_arm.urdf", "base_link", "tool0");
  Pose<double> p;
  EXPECT_EQ(c.forward(Eigen::VectorXd::Zero(6), p), Status::invalid_argument);
  EXPECT_TRUE(p.matrix().isIdentity());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q(2) = NAN;
  EXPECT_EQ(c.forward(q, p), Status::non_finite_input);
  q(2) = 3.0;  // beyond 2.967
  EXPECT_EQ(c.forward(q, p), Status::invalid_argument);
  EXPECT_EQ(c.jacobian_base(Eigen::VectorXd::Zero(3)).cols(), 7);
  EXPECT_TRUE(c.jacobian_base(Eigen::VectorXd::Zero(3)).isZero());
}

std::string scratch_urdf(const std::string& name, const std::string& joints) {
  std::filesystem::create_directories(kFk + "/scratch");
  const std::string p = kFk + "/scratch/" + name;
  std::ofstream(p)
      << "<?xml version=\"1.0\"?>\n<robot name=\"t\">\n"
         "<link name=\"base\"/><link name=\"a\"/><link name=\"b\"/><link name=\"other\"/>\n"
         "<joint name=\"jo\" type=\"fixed\"><parent link=\"base\"/><child "
         "link=\"other\"/></joint>\n"
      << joints << "</robot>\n";
  return p;
}

template <class F>
void expect_urdf_error(F f, const std::string& path, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no UrdfError: " << what;
  } catch (const UrdfError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  }
}

const char* kJointA =
    "<joint name=\"ja\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/>"
    "<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n";

TEST(UrdfErrors, AMimicJointIsRefusedByName) {
  const std::string p = scratch_urdf(
      "mimic.urdf", std::string(kJointA) +
                        "<joint name=\"jb\" type=\"revolute\"><parent link=\"a\"/><child "
                        "link=\"b\"/><axis xyz=\"0 0 1\"/>"
                        "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/><mimic "
                        "joint=\"ja\" multiplier=\"2\"/></joint>\n");
  expect_urdf_error([&] { load_urdf(p, "base", "b"); }, p, "joint 'jb' mimics 'ja'");
  EXPECT_EQ(load_urdf(p, "base", "a").joints(), 1);  // the chain up to it is fine
}

TEST(UrdfErrors, AFloatingJointOnTheChain) {
  const std::string p = scratch_urdf(
      "floating.urdf",
      std::string(kJointA) +
          "<joint name=\"jf\" type=\"floating\"><parent link=\"a\"/><child link=\"b\"/></joint>\n");
  expect_urdf_error([&] { load_urdf(p, "base", "b"); }, p, "joint 'jf'");
}

TEST(UrdfErrors, MissingLinksATipNotBelowTheBaseAndNoFile) {
  const std::string p = scratch_urdf(
      "two.urdf",
      std::string(kJointA) +
          "<joint name=\"jb\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n");
  expect_urdf_error([&] { load_urdf(p, "base", "nowhere"); }, p, "no link named 'nowhere'");
  expect_urdf_error([&] { load_urdf(p, "nobase", "a"); }, p, "no link named 'nobase'");
  expect_urdf_error([&] { load_urdf(p, "other", "b"); }, p, "is not below link 'other'");
  const std::string none = kFk + "/scratch/none.urdf";
  expect_urdf_error([&] { load_urdf(none, "base", "a"); }, none, "no such file");
  std::ofstream(kFk + "/scratch/junk.urdf") << "<robot><joint";
  expect_urdf_error([&] { load_urdf(kFk + "/scratch/junk.urdf", "base", "a"); },
                    kFk + "/scratch/junk.urdf", "not a valid URDF");
}

}  // namespace

// Any number of joints through the simulator: the 7-joint arm loaded from
// its URDF, fixed at N = 7 (`fixed_size<7>`), carries a stereo rig (12 cm, parallel) at its
// tool and grasps: a fixed target (P law) to < 1 mm, and a target moving at 1 cm/s (PI law)
// to < 5 mm, within the URDF's joint limits, the seven joints' DLS redundancy resolution
// doing the rest.
#include "parallax/servo/servo.hpp"
#include "parallax/sim/closed_loop.hpp"

namespace {

sim::Scenario seven_dof_scenario(bool moving) {
  sim::Scenario sc;
  sc.target_points.resize(3, 4);
  sc.target_points << -0.03, 0.03, -0.03, 0.03, -0.03, -0.03, 0.03, 0.03, 0, 0, 0, 0;
  sc.sensor_T_target0 = Pose<double>::Identity();
  sc.sensor_T_target0.linear() = Eigen::AngleAxisd(0.25, Vec3<double>::UnitZ()).toRotationMatrix();
  sc.sensor_T_target0.translation() = Vec3<double>(0.02, -0.015, 0.45);
  sc.target_T_grasp = Pose<double>::Identity();
  sc.target_T_grasp.translation() = Vec3<double>(0, 0, -0.25);
  sc.duration = 12;
  if (moving)
    sc.motion =
        sim::TargetMotion::constant_velocity(Vec3<double>::Zero(), Vec3<double>(0.007, 0.007, 0));
  return sc;
}

template <class Law>
sim::Metrics seven_dof_run(const sim::Scenario& sc, const Law& law) {
  using ServoT = servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated,
                              interaction::Current, predict::None, Law>;
  sim::ArmModelOf<FixedUrdfChain<7>> arm{
      fixed_size<7>(load_urdf(kRobots + "/seven_dof_arm.urdf", "base_link", "tool0"))};
  arm.q0 << 0.0, 0.6, 0.0, -1.3, 0.0, 0.9, 0.0;
  typename ServoT::Config cfg;
  cfg.features.rig = StereoRig<double>::parallel(0.12);
  cfg.law = law;
  const sim::CameraModel cam;
  cfg.desired = sim::desired_features<ServoT>(cfg, cam, sc);
  ServoT servo(cfg);
  return sim::run_closed_loop(servo, cam, arm, sc);
}

TEST(UrdfArm, ASevenJointArmFromItsUrdfGraspsAFixedAndAMovingTarget) {
  control::Proportional p;
  p.gain = control::Gain::constant(1.0);
  const sim::Metrics fixed = seven_dof_run(seven_dof_scenario(false), p);
  EXPECT_LT(fixed.convergence_time_s, 8.0);
  EXPECT_LT(fixed.grasp_error_mm, 1.0);
  EXPECT_TRUE(fixed.limits_respected);
  EXPECT_EQ(fixed.stopped_cycles, 0);
  control::ProportionalIntegral pi;
  pi.gain = control::Gain::constant(2.0);
  pi.integral_gain = 2.0;
  const sim::Metrics moving = seven_dof_run(seven_dof_scenario(true), pi);
  EXPECT_TRUE(moving.grasped) << moving.grasp_error_mm << " mm";
  EXPECT_TRUE(moving.limits_respected);
  RecordProperty("fixed_grasp_mm", std::to_string(fixed.grasp_error_mm));
  RecordProperty("moving_grasp_mm", std::to_string(moving.grasp_error_mm));
}

// The fixed-size chain is the loaded chain: the same forward and Jacobian to the last bit.
TEST(UrdfArm, FixedSizeIsTheLoadedChainAndRefusesAWrongCountOrAContinuousJoint) {
  const UrdfChain c = load_urdf(kRobots + "/seven_dof_arm.urdf", "base_link", "tool0");
  const FixedUrdfChain<7> f = fixed_size<7>(c);
  std::mt19937_64 gen(5);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = random_q(c, gen);
    const Eigen::Matrix<double, 7, 1> q7 = q;
    EXPECT_EQ(f.forward(q7).matrix(), c.forward(q).matrix());
    EXPECT_EQ(Eigen::MatrixXd(f.jacobian_base(q7)), Eigen::MatrixXd(c.jacobian_base(q)));
    EXPECT_EQ(Eigen::MatrixXd(f.jacobian_flange(q7)), Eigen::MatrixXd(c.jacobian_tip(q)));
  }
  EXPECT_THROW(fixed_size<6>(c), std::invalid_argument);
  EXPECT_THROW(fixed_size<4>(load_urdf(kRobots + "/prismatic_gantry.urdf", "world", "tip")),
               std::invalid_argument);
}

}  // namespace
