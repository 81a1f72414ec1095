// The hand-eye solver (calib/hand_eye.hpp) on synthetic stations built here: exact stations
// give the X they were made from, noise gives an X within the noise and residuals of its size,
// and stations that cannot determine X are refused. Against OpenCV: test_files.cpp.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "parallax/calib/hand_eye.hpp"
#include "test_util.hpp"

namespace {

using parallax::Mat3;
using parallax::Pose;
using parallax::Vec3;
using parallax::calib::HandEye;
using parallax::calib::solve_hand_eye;

Pose<double> pose(const Vec3<double>& rotvec, const Vec3<double>& t) {
  Pose<double> p = Pose<double>::Identity();
  if (rotvec.norm() > 0)
    p.linear() = Eigen::AngleAxisd(rotvec.norm(), rotvec.normalized()).matrix();
  p.translation() = t;
  return p;
}

struct Stations {
  std::vector<Pose<double>> flange, target;
};

/// `n` stations around a target fixed in the base, seen through X.
Stations make(const Pose<double>& x, int n, double tilt_rad, bool one_axis = false) {
  const Pose<double> base_T_target = pose(Vec3<double>(0, M_PI, 0), Vec3<double>(0.45, 0.05, 0));
  Stations s;
  for (int i = 0; i < n; ++i) {
    const Vec3<double> tilt = one_axis ? Vec3<double>(0, 0, ptest::uniform(-1, 1) * tilt_rad)
                                       : Vec3<double>(ptest::uniform(-1, 1), ptest::uniform(-1, 1),
                                                      ptest::uniform(-1, 1)) *
                                             tilt_rad;
    Pose<double> g =
        pose(Vec3<double>(M_PI, 0, 0), Vec3<double>::Zero()) * pose(tilt, Vec3<double>::Zero());
    g.translation() = Vec3<double>(0.45 + ptest::uniform(-0.1, 0.1),
                                   0.05 + ptest::uniform(-0.1, 0.1), ptest::uniform(0.3, 0.4));
    s.flange.push_back(g);
    s.target.push_back(x.inverse(Eigen::Isometry) * g.inverse(Eigen::Isometry) * base_T_target);
  }
  return s;
}

const Pose<double> kX = pose(Vec3<double>(0.17, -0.05, 0.09), Vec3<double>(0.03, -0.01, 0.08));

TEST(HandEye, ExactStationsGiveTheirX) {
  const Stations s = make(kX, 10, 0.45);
  const HandEye he = solve_hand_eye(s.flange, s.target);
  EXPECT_LT((he.flange_T_sensor.matrix() - kX.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(he.stations, 10);
  EXPECT_EQ(he.motions, 45);
  EXPECT_LT(he.rotation_rms_rad, 1e-12);
  EXPECT_LT(he.translation_rms_m, 1e-12);
  EXPECT_LT(he.target_spread_m, 1e-12);
  // Three stations (two independent motions) are enough; fewer motions, less rounding averaged.
  const Stations three = make(kX, 3, 0.45);
  EXPECT_LT((solve_hand_eye(three.flange, three.target).flange_T_sensor.matrix() - kX.matrix())
                .cwiseAbs()
                .maxCoeff(),
            1e-8);
}

TEST(HandEye, NoisyStationsGiveAnXWithinTheNoiseAndSayHowMuch) {
  Stations s = make(kX, 15, 0.45);
  for (Pose<double>& t : s.target) {  // 1 mm and ~0.1° on every measured target pose
    t = t *
        pose(Vec3<double>(ptest::gaussian(0.002), ptest::gaussian(0.002), ptest::gaussian(0.002)),
             Vec3<double>(ptest::gaussian(0.001), ptest::gaussian(0.001), ptest::gaussian(0.001)));
  }
  const HandEye he = solve_hand_eye(s.flange, s.target);
  const double angle =
      Eigen::AngleAxisd(he.flange_T_sensor.linear().transpose() * kX.linear()).angle();
  EXPECT_LT(angle, 0.005);                                                         // rad
  EXPECT_LT((he.flange_T_sensor.translation() - kX.translation()).norm(), 0.004);  // m
  EXPECT_GT(he.translation_rms_m, 1e-4);  // the residuals see the noise...
  EXPECT_LT(he.translation_rms_m, 0.01);  // ...and are of its size
  EXPECT_GT(he.target_spread_m, 1e-4);
}

TEST(HandEye, StationsThatCannotDetermineXAreRefused) {
  const Stations one_axis = make(kX, 8, 0.45, true);  // every rotation about the flange's z
  EXPECT_THROW(solve_hand_eye(one_axis.flange, one_axis.target), std::invalid_argument);
  const Stations two = make(kX, 2, 0.45);
  EXPECT_THROW(solve_hand_eye(two.flange, two.target), std::invalid_argument);
  Stations s = make(kX, 5, 0.45);
  s.target.pop_back();
  EXPECT_THROW(solve_hand_eye(s.flange, s.target), std::invalid_argument);
  s = make(kX, 5, 0.45);
  s.flange[2].linear() *= 1.1;  // not a rotation
  EXPECT_THROW(solve_hand_eye(s.flange, s.target), std::invalid_argument);
  s = make(kX, 5, 0.45);
  s.target[4].translation().x() = NAN;
  try {
    solve_hand_eye(s.flange, s.target);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sensor_T_target[4]"), std::string::npos) << e.what();
  }
}

}  // namespace
