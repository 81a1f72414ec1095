// The pose checks: the sensor's pose against its goal from the two views of the points (stereo)
// or from one camera's view and the goal's depths (mono), against the poses the views were made
// from (goal_T_sensor = goal_T_target · target_T_sensor), for exact views, a hidden point, an
// orbit the images hardly see, and the inputs they refuse.
#include <gtest/gtest.h>

#include "parallax/servo/pose_check.hpp"
#include "test_util.hpp"

namespace {

using namespace parallax;
using Meas = Eigen::Matrix<double, 16, 1>;
using Seen = std::array<bool, 8>;
using Points4 = Eigen::Matrix<double, 3, 4>;

// The 3.76 cm square of the catch scenes, and the same square with one corner 1 cm out of its
// plane.
Points4 square(double bump = 0) {
  Points4 p;
  const double h = 0.0188;
  p << -h, h, h, -h, -h, -h, h, h, 0, 0, bump, 0;
  return p;
}

Pose<double> random_pose(double z) {
  Pose<double> p = Pose<double>::Identity();
  p.linear() = (Eigen::AngleAxisd(ptest::uniform(-0.3, 0.3), Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(ptest::uniform(-0.3, 0.3), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(ptest::uniform(-0.8, 0.8), Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  p.translation() << ptest::uniform(-0.03, 0.03), ptest::uniform(-0.03, 0.03), z;
  return p;
}

Meas view(const StereoRig<double>& rig, const Pose<double>& sensor_T_target,
          const Points4& target) {
  Points4 p;
  for (int i = 0; i < 4; ++i) p.col(i) = sensor_T_target * Eigen::Vector3d(target.col(i));
  Meas m;
  EXPECT_EQ(rig.project(p, m), Status::ok);
  return m;
}

Seen all_seen() {
  Seen s;
  s.fill(true);
  return s;
}

TEST(StereoPoseOffset, RecoversTheSensorPoseInTheGoalFrameFromExactViews) {
  for (const StereoRig<double>& rig :
       {StereoRig<double>::parallel(0.08), StereoRig<double>::verged(0.08, 10 * M_PI / 180)}) {
    for (int trial = 0; trial < 100; ++trial) {
      const Points4 target = square(trial % 2 ? 0.01 : 0);
      const Pose<double> goal_T_target = random_pose(0.26), now_T_target = random_pose(0.4);
      const Pose<double> expected = goal_T_target * now_T_target.inverse(Eigen::Isometry);
      const servo::PoseOffset<double> o = servo::stereo_pose_offset<double, 4>(
          rig, view(rig, now_T_target, target), view(rig, goal_T_target, target), all_seen());
      ASSERT_EQ(o.status, Status::ok);
      EXPECT_EQ(o.points, 4);
      EXPECT_LT((o.goal_T_sensor.matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_NEAR(o.distance, expected.translation().norm(), 1e-9);
      EXPECT_NEAR(o.angle, Eigen::AngleAxisd(expected.linear()).angle(), 1e-8);
    }
  }
}

TEST(StereoPoseOffset, AHiddenPointLeavesThreeThatStillGiveThePose) {
  const StereoRig<double> rig = StereoRig<double>::parallel(0.08);
  const Pose<double> goal_T_target = random_pose(0.26), now_T_target = random_pose(0.3);
  Meas now = view(rig, now_T_target, square());
  Seen seen = all_seen();
  seen[5] = false;  // point 2's right image; its numbers are garbage
  now.segment<2>(10) << 7.0, -3.0;
  const servo::PoseOffset<double> o =
      servo::stereo_pose_offset<double, 4>(rig, now, view(rig, goal_T_target, square()), seen);
  ASSERT_EQ(o.status, Status::ok);
  EXPECT_EQ(o.points, 3);
  EXPECT_NEAR(o.distance,
              (goal_T_target * now_T_target.inverse(Eigen::Isometry)).translation().norm(), 1e-9);
}

// An orbit about the target by 6° at 0.26 m moves the sensor 27 mm while no image point moves
// by more than a pixel or two (f = 408.7 px); the pose check reads the 27 mm.
TEST(StereoPoseOffset, AnOrbitTheImagePointsHardlySeeIsSeenInFull) {
  const StereoRig<double> rig = StereoRig<double>::verged(0.08, 10 * M_PI / 180);
  Pose<double> goal_T_target = Pose<double>::Identity();
  goal_T_target.translation() << 0, 0, 0.26;
  Pose<double> orbit = Pose<double>::Identity();  // about the target's centre, its y axis
  orbit.linear() = Eigen::AngleAxisd(6 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Pose<double> now_T_target = goal_T_target * orbit;
  const Meas goal = view(rig, goal_T_target, square()), now = view(rig, now_T_target, square());
  const double moved_px = 408.7 * (now - goal).cwiseAbs().maxCoeff();
  const double moved_mm = (now_T_target.inverse(Eigen::Isometry).translation() -
                           goal_T_target.inverse(Eigen::Isometry).translation())
                              .norm() *
                          1000;
  EXPECT_LT(moved_px, 2.5);
  EXPECT_NEAR(moved_mm, 27.2, 0.1);
  const servo::PoseOffset<double> o =
      servo::stereo_pose_offset<double, 4>(rig, now, goal, all_seen());
  ASSERT_EQ(o.status, Status::ok);
  EXPECT_NEAR(o.distance * 1000, moved_mm, 1e-6);
  EXPECT_NEAR(o.angle * 180 / M_PI, 6.0, 1e-6);
}

TEST(StereoPoseOffset, RefusesTooFewPointsALineAndBadInputWithAFiniteAnswer) {
  const StereoRig<double> rig = StereoRig<double>::parallel(0.08);
  Pose<double> at = Pose<double>::Identity();
  at.translation() << 0, 0, 0.3;
  const Meas goal = view(rig, at, square());
  const auto finite_and_zero = [](const servo::PoseOffset<double>& o) {
    return o.goal_T_sensor.matrix().allFinite() && o.distance == 0 && o.angle == 0 &&
           o.points == 0 && o.translation_covariance.isZero(0) && o.residual_sq == 0 &&
           o.residual_dof == 0;
  };
  Seen two = all_seen();
  two[0] = two[3] = false;  // point 0's left and point 1's right
  servo::PoseOffset<double> o = servo::stereo_pose_offset<double, 4>(rig, goal, goal, two);
  EXPECT_EQ(o.status, Status::degenerate);
  EXPECT_TRUE(finite_and_zero(o));
  Points4 line;  // four points on one line: the turn about it is free
  line << -0.02, 0, 0.01, 0.02, 0, 0, 0, 0, 0, 0, 0, 0;
  o = servo::stereo_pose_offset<double, 4>(rig, view(rig, at, line), view(rig, at, line),
                                           all_seen());
  EXPECT_EQ(o.status, Status::degenerate);
  EXPECT_TRUE(finite_and_zero(o));
  Meas bad = goal;
  bad(6) = std::numeric_limits<double>::quiet_NaN();
  o = servo::stereo_pose_offset<double, 4>(rig, bad, goal, all_seen());
  EXPECT_EQ(o.status, Status::non_finite_input);
  EXPECT_TRUE(finite_and_zero(o));
  o = servo::stereo_pose_offset<double, 4>(rig, goal, bad, all_seen());  // in s* too
  EXPECT_EQ(o.status, Status::non_finite_input);
  Pose<double> behind = at;
  behind.translation().z() = -0.3;
  Meas back;  // a point behind both cameras projects with the signs of one in front
  Points4 p;
  for (int i = 0; i < 4; ++i) p.col(i) = behind * Eigen::Vector3d(square().col(i));
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d l = rig.left_T_sensor * Eigen::Vector3d(p.col(i));
    const Eigen::Vector3d r = rig.right_T_sensor * Eigen::Vector3d(p.col(i));
    back.segment<4>(4 * i) << l.x() / l.z(), l.y() / l.z(), r.x() / r.z(), r.y() / r.z();
  }
  o = servo::stereo_pose_offset<double, 4>(rig, back, goal, all_seen());
  EXPECT_NE(o.status, Status::ok);
  EXPECT_TRUE(finite_and_zero(o));
}

// A float fit's uncertainty against the double one's: the covariance within 1 % of its size
// (it is (JᵀJ)⁻¹ of a well-posed view), the same degrees of freedom, and for an exact view a
// residual near zero in both.
void expect_same_uncertainty(const servo::PoseOffset<float>& f,
                             const servo::PoseOffset<double>& d) {
  const double size = d.translation_covariance.norm();
  ASSERT_GT(size, 0.0);
  EXPECT_LT((f.translation_covariance.cast<double>() - d.translation_covariance).norm(),
            0.01 * size);
  EXPECT_EQ(f.residual_dof, d.residual_dof);
  EXPECT_GT(d.residual_dof, 0);
  EXPECT_LT(d.residual_sq, 1e-20);
  EXPECT_LT(f.residual_sq, 1e-9f);
}

TEST(StereoPoseOffset, FloatGivesTheSamePose) {
  const StereoRig<double> rig = StereoRig<double>::verged(0.08, 10 * M_PI / 180);
  const Pose<double> goal_T_target = random_pose(0.26), now_T_target = random_pose(0.3);
  const Meas now = view(rig, now_T_target, square(0.01)),
             goal = view(rig, goal_T_target, square(0.01));
  const servo::PoseOffset<double> d =
      servo::stereo_pose_offset<double, 4>(rig, now, goal, all_seen());
  StereoRig<float> rf;
  rf.left_T_sensor = rig.left_T_sensor.cast<float>();
  rf.right_T_sensor = rig.right_T_sensor.cast<float>();
  const servo::PoseOffset<float> f = servo::stereo_pose_offset<float, 4>(
      rf, Eigen::Matrix<float, 16, 1>(now.cast<float>()),
      Eigen::Matrix<float, 16, 1>(goal.cast<float>()), all_seen());
  ASSERT_EQ(f.status, Status::ok);
  EXPECT_NEAR(f.distance, d.distance, 2e-4);  // 0.2 mm
  EXPECT_NEAR(f.angle, d.angle, 2e-3);
  expect_same_uncertainty(f, d);
}

using Mono = Eigen::Matrix<double, 8, 1>;
using MonoSeen = std::array<bool, 4>;

// One camera at the sensor: the normalized view of the target and, for the goal, the depths.
Mono mono_view(const Pose<double>& sensor_T_target, const Points4& target,
               Eigen::Vector4d* depths = nullptr) {
  Mono m;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = sensor_T_target * Eigen::Vector3d(target.col(i));
    m.segment<2>(2 * i) << p.x() / p.z(), p.y() / p.z();
    if (depths) (*depths)(i) = p.z();
  }
  return m;
}

MonoSeen mono_all() { return {true, true, true, true}; }

// The sensor near its goal, as at the end of a servo: up to 3 cm and 0.15 rad about each axis
// from it (the fit starts at the goal and finds the pose near it).
Pose<double> near(const Pose<double>& goal_T_target) {
  Pose<double> d = Pose<double>::Identity();
  d.linear() = (Eigen::AngleAxisd(ptest::uniform(-0.15, 0.15), Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(ptest::uniform(-0.15, 0.15), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(ptest::uniform(-0.15, 0.15), Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  d.translation() << ptest::uniform(-0.03, 0.03), ptest::uniform(-0.03, 0.03),
      ptest::uniform(-0.03, 0.03);
  return d * goal_T_target;
}

TEST(MonoPoseOffset, RecoversTheSensorPoseInTheGoalFrameFromExactViews) {
  for (int trial = 0; trial < 100; ++trial) {
    const Points4 target = square(trial % 2 ? 0.01 : 0);
    const Pose<double> goal_T_target = random_pose(0.26), now_T_target = near(goal_T_target);
    const Pose<double> expected = goal_T_target * now_T_target.inverse(Eigen::Isometry);
    Eigen::Vector4d z;
    const Mono goal = mono_view(goal_T_target, target, &z);
    const servo::PoseOffset<double> o =
        servo::mono_pose_offset<double, 4>(mono_view(now_T_target, target), goal, z, mono_all());
    ASSERT_EQ(o.status, Status::ok) << "trial " << trial;
    EXPECT_EQ(o.points, 4);
    EXPECT_LT((o.goal_T_sensor.matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_NEAR(o.distance, expected.translation().norm(), 1e-9);
    EXPECT_NEAR(o.angle, Eigen::AngleAxisd(expected.linear()).angle(), 1e-8);
  }
}

// The orbit of the stereo case, to one camera: 27 mm that the points show by about a third of
// a pixel (f = 408.7 px), read in full from exact points.
TEST(MonoPoseOffset, AnOrbitOfAThirdOfAPixelIsReadInFullFromExactPoints) {
  Pose<double> goal_T_target = Pose<double>::Identity();
  goal_T_target.translation() << 0, 0, 0.26;
  Pose<double> orbit = Pose<double>::Identity();
  orbit.linear() = Eigen::AngleAxisd(6 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Pose<double> now_T_target = goal_T_target * orbit;
  const Mono goal = mono_view(goal_T_target, square()), now = mono_view(now_T_target, square());
  EXPECT_LT(408.7 * (now - goal).cwiseAbs().maxCoeff(), 0.6);
  const servo::PoseOffset<double> o =
      servo::mono_pose_offset<double, 4>(now, goal, Eigen::Vector4d::Constant(0.26), mono_all());
  ASSERT_EQ(o.status, Status::ok);
  EXPECT_NEAR(o.distance * 1000, 27.2, 0.1);
  EXPECT_NEAR(o.angle * 180 / M_PI, 6.0, 1e-6);
}

TEST(MonoPoseOffset, RefusesTooFewPointsALineBadDepthAndBadInputWithAFiniteAnswer) {
  Pose<double> at = Pose<double>::Identity();
  at.translation() << 0, 0, 0.3;
  const Mono goal = mono_view(at, square());
  const Eigen::Vector4d z = Eigen::Vector4d::Constant(0.3);
  const auto finite_and_zero = [](const servo::PoseOffset<double>& o) {
    return o.goal_T_sensor.matrix().allFinite() && o.distance == 0 && o.angle == 0 &&
           o.points == 0 && o.translation_covariance.isZero(0) && o.residual_sq == 0 &&
           o.residual_dof == 0;
  };
  MonoSeen three = mono_all();
  three[2] = false;
  servo::PoseOffset<double> o = servo::mono_pose_offset<double, 4>(goal, goal, z, three);
  EXPECT_EQ(o.status, Status::degenerate);
  EXPECT_TRUE(finite_and_zero(o));
  Points4 line;
  line << -0.02, 0, 0.01, 0.02, 0, 0, 0, 0, 0, 0, 0, 0;
  o = servo::mono_pose_offset<double, 4>(mono_view(at, line), mono_view(at, line), z, mono_all());
  EXPECT_EQ(o.status, Status::degenerate);
  EXPECT_TRUE(finite_and_zero(o));
  Mono bad = goal;
  bad(3) = std::numeric_limits<double>::infinity();
  o = servo::mono_pose_offset<double, 4>(bad, goal, z, mono_all());
  EXPECT_EQ(o.status, Status::non_finite_input);
  EXPECT_TRUE(finite_and_zero(o));
  o = servo::mono_pose_offset<double, 4>(goal, bad, z, mono_all());
  EXPECT_EQ(o.status, Status::non_finite_input);
  Eigen::Vector4d bad_z = z;
  bad_z(1) = 0;
  o = servo::mono_pose_offset<double, 4>(goal, goal, bad_z, mono_all());
  EXPECT_EQ(o.status, Status::invalid_depth);
  EXPECT_TRUE(finite_and_zero(o));
  bad_z(1) = std::numeric_limits<double>::quiet_NaN();
  o = servo::mono_pose_offset<double, 4>(goal, goal, bad_z, mono_all());
  EXPECT_EQ(o.status, Status::non_finite_input);
  // A view no pose near the goal explains within the iterations: far points, one step.
  Pose<double> far = at;
  far.linear() = Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  o = servo::mono_pose_offset<double, 4>(mono_view(far, square()), goal, z, mono_all(), 1);
  EXPECT_EQ(o.status, Status::not_converged);
  EXPECT_TRUE(finite_and_zero(o));
}

TEST(MonoPoseOffset, FloatGivesTheSamePose) {
  const Pose<double> goal_T_target = random_pose(0.26), now_T_target = near(goal_T_target);
  Eigen::Vector4d z;
  const Mono goal = mono_view(goal_T_target, square(0.01), &z),
             now = mono_view(now_T_target, square(0.01));
  const servo::PoseOffset<double> d = servo::mono_pose_offset<double, 4>(now, goal, z, mono_all());
  const servo::PoseOffset<float> f = servo::mono_pose_offset<float, 4>(
      Eigen::Matrix<float, 8, 1>(now.cast<float>()), Eigen::Matrix<float, 8, 1>(goal.cast<float>()),
      Eigen::Vector4f(z.cast<float>()), mono_all());
  ASSERT_EQ(d.status, Status::ok);
  ASSERT_EQ(f.status, Status::ok);
  EXPECT_NEAR(f.distance, d.distance, 2e-4);
  EXPECT_NEAR(f.angle, d.angle, 2e-3);
  expect_same_uncertainty(f, d);
}

}  // namespace

// The fits' translation covariance against the spread of their answers over noisy views:
// 4000 views of one pose (at most 1 in 1000 of which may not settle), each coordinate with
// Gaussian noise σ (0.3 px at f = 408.7 px; for one camera 0.05 and 0.1 px, where its flat
// valley is still linear: at 0.2–0.5 px its fits spread by 1.1–1.4 times the bound), the
// empirical covariance of the fitted translations against σ² · translation_covariance of the
// exact view, along its least certain direction and in total; the residuals' mean square per
// degree of freedom against σ².
template <class Fit>
void expect_covariance_matches_spread(const Fit& fit, int coordinates, double tolerance,
                                      double noise_px = 0.3) {
  const double sigma = noise_px / 408.7;
  const servo::PoseOffset<double> exact = fit(0.0);
  ASSERT_EQ(exact.status, Status::ok);
  EXPECT_EQ(exact.residual_dof, coordinates - 6);
  EXPECT_LT(exact.residual_sq, 1e-20);
  const int trials = 4000;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  double residual = 0;
  int used = 0, unsettled = 0;
  for (int k = 0; k < trials; ++k) {
    const servo::PoseOffset<double> o = fit(sigma);
    if (o.status == Status::not_converged) {  // a valley Gauss–Newton crawls along
      ++unsettled;
      continue;
    }
    ASSERT_EQ(o.status, Status::ok) << "view " << k << ": " << to_string(o.status);
    ++used;
    const Eigen::Vector3d d = o.goal_T_sensor.translation() - exact.goal_T_sensor.translation();
    mean += d;
    second += d * d.transpose();
    residual += o.residual_sq / o.residual_dof;
  }
  EXPECT_LE(unsettled, trials / 1000);
  mean /= used;
  const Eigen::Matrix3d spread = second / used - mean * mean.transpose();
  const Eigen::Matrix3d predicted = sigma * sigma * exact.translation_covariance;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(predicted);
  const Eigen::Vector3d worst = eig.eigenvectors().col(2);
  EXPECT_NEAR(worst.dot(spread * worst) / eig.eigenvalues()(2), 1.0, tolerance);
  EXPECT_NEAR(spread.trace() / predicted.trace(), 1.0, tolerance);
  EXPECT_NEAR(residual / used / (sigma * sigma), 1.0, 0.1);
}

TEST(MonoPoseOffset, TheTranslationCovarianceIsTheSpreadOfFitsToNoisyViews) {
  Pose<double> goal_T_target = Pose<double>::Identity();
  goal_T_target.translation() << 0.01, -0.005, 0.26;
  const Pose<double> now_T_target = near(goal_T_target);
  Eigen::Vector4d z;
  const Mono goal = mono_view(goal_T_target, square(), &z), now = mono_view(now_T_target, square());
  for (double px : {0.05, 0.1})
    expect_covariance_matches_spread(
        [&](double sigma) {
          Mono noisy = now;
          for (int i = 0; i < 8; ++i) noisy(i) += ptest::gaussian(sigma);
          return servo::mono_pose_offset<double, 4>(noisy, goal, z, mono_all());
        },
        8, 0.15, px);
}

TEST(StereoPoseOffset, TheTranslationCovarianceIsTheSpreadOfFitsToNoisyViews) {
  for (const StereoRig<double>& rig :
       {StereoRig<double>::parallel(0.08), StereoRig<double>::verged(0.08, 10 * M_PI / 180)}) {
    Pose<double> goal_T_target = Pose<double>::Identity();
    goal_T_target.translation() << 0.04, 0, 0.26;
    const Pose<double> now_T_target = near(goal_T_target);
    const Meas goal = view(rig, goal_T_target, square()), now = view(rig, now_T_target, square());
    expect_covariance_matches_spread(
        [&](double sigma) {
          Meas noisy = now;
          for (int i = 0; i < 16; ++i) noisy(i) += ptest::gaussian(sigma);
          return servo::stereo_pose_offset<double, 4>(rig, noisy, goal, all_seen());
        },
        16, 0.15);
  }
}
