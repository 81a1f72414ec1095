#include <cstdio>

#include "parallax/interaction/stereo.hpp"
#include "test_util.hpp"

namespace {

using parallax::Status;
using parallax::StereoRig;

struct RigCase {
  const char* name;
  double b, theta;
};
const RigCase kRigs[] = {{"parallel 8 cm", 0.08, 0.0},
                         {"verged 11 cm 30 deg", 0.11, 30 * M_PI / 180},
                         {"verged 11 cm 45 deg", 0.11, 45 * M_PI / 180},
                         {"verged 20 cm -10 deg", 0.20, -10 * M_PI / 180}};

TEST(StereoInteraction, GeneralStackingEqualsFiniteDifferencesDouble) {
  for (const RigCase& rc : kRigs) {
    const auto rig = StereoRig<double>::verged(rc.b, rc.theta);
    const auto hand = ptest::hand_rig(rc.b, rc.theta);
    double worst = 0;
    for (int i = 0; i < 1000; ++i) {
      const Eigen::Vector3d p = ptest::random_visible_point(hand, 0.1, 3.0);
      const Eigen::Matrix<double, 4, 6> l = parallax::stereo_point_interaction(rig, p);
      worst = std::max(worst, ptest::rel_err(l, ptest::stereo_fd(hand.l_T_s, hand.r_T_s, p)));
    }
    // Central differences with h = 1e-6: O(h²) truncation, O(ε/h) ≈ 1e-10 rounding.
    EXPECT_LT(worst, 1e-6) << rc.name;
  }
}

// Erratum 15: the verged rig's twist matrices as the thesis prints them (eqs 2.78–2.79),
// stacked with eqs 2.80–2.82 (row 2, column 4 as 1 + y², erratum 2), are exact at θ = 0 and
// wrong otherwise; the library does not use them (docs/theory.md §2).
Eigen::Matrix<double, 4, 6> printed_2_78_to_2_82(double b, double th, const Eigen::Vector4d& s,
                                                 double zl, double zr) {
  const double c = std::cos(th), sn = std::sin(th), h = b / 2;
  Eigen::Matrix<double, 6, 6> mr, ml;
  mr << c, 0, -sn, 0, 0, 0, 0, 1, 0, h * sn, 0, h * c, sn, 0, c, 0, -h, 0,  //
      0, 0, 0, c, 0, -sn, 0, 0, 0, 0, 1, 0, 0, 0, 0, sn, 0, c;              // eq 2.78
  ml << c, 0, sn, 0, 0, 0, 0, 1, 0, h * sn, 0, -h * c, -sn, 0, c, 0, h, 0,  //
      0, 0, 0, c, 0, sn, 0, 0, 0, 0, 1, 0, 0, 0, 0, -sn, 0, c;              // eq 2.79
  auto rows = [](double x, double y, double z) {
    Eigen::Matrix<double, 2, 6> j;
    j << -1 / z, 0, x / z, x * y, -(1 + x * x), y, 0, -1 / z, y / z, 1 + y * y, -x * y, -x;
    return j;
  };
  Eigen::Matrix<double, 4, 6> l;
  l.topRows<2>() = rows(s(0), s(1), zl) * ml;
  l.bottomRows<2>() = rows(s(2), s(3), zr) * mr;
  return l;
}

TEST(StereoInteraction, Erratum15PrintedVergedTwistMatricesAreWrongOffZeroTheta) {
  for (const double th : {0.0, 30 * M_PI / 180}) {
    const auto hand = ptest::hand_rig(0.11, th);
    double worst = 0;
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d p = ptest::random_visible_point(hand, 0.1, 3.0);
      const Eigen::Vector4d s = ptest::stereo_features(hand.l_T_s, hand.r_T_s, p);
      const double zl = (hand.l_T_s * p).z(), zr = (hand.r_T_s * p).z();
      worst = std::max(worst, ptest::rel_err(printed_2_78_to_2_82(0.11, th, s, zl, zr),
                                             ptest::stereo_fd(hand.l_T_s, hand.r_T_s, p)));
    }
    RecordProperty(th == 0.0 ? "printed_rel_err_theta0" : "printed_rel_err_theta30",
                   std::to_string(worst));
    if (th == 0.0) {
      EXPECT_LT(worst, 1e-6);  // exact for a parallel rig
    } else {
      EXPECT_GT(worst, 0.3) << "eqs 2.78-2.79 as printed";  // erratum 15 reports 83 %
    }
  }
}

TEST(StereoInteraction, GeneralStackingEqualsFiniteDifferencesFloat) {
  for (const RigCase& rc : kRigs) {
    const auto rig =
        StereoRig<float>::verged(static_cast<float>(rc.b), static_cast<float>(rc.theta));
    const auto hand = ptest::hand_rig(rc.b, rc.theta);
    double worst = 0;
    for (int i = 0; i < 1000; ++i) {
      const Eigen::Vector3f p = ptest::random_visible_point(hand, 0.1, 3.0).cast<float>();
      const Eigen::Matrix<float, 4, 6> l = parallax::stereo_point_interaction(rig, p);
      worst = std::max(worst,
                       ptest::rel_err(l.cast<double>(),
                                      ptest::stereo_fd(hand.l_T_s, hand.r_T_s, p.cast<double>())));
    }
    // float: the rig's poses, the camera-frame point and the 2 × 6 · 6 × 6 product each add a
    // few ε_f ≈ 1.2e-7 (relative); 1e-4 leaves a wide margin over the ~1e-6 observed.
    EXPECT_LT(worst, 1e-4) << rc.name;
  }
}

TEST(StereoInteraction, ParallelClosedFormEqualsFiniteDifferences) {
  const double b = 0.08;
  const auto hand = ptest::hand_rig(b, 0.0);
  double worst = 0, worst_f = 0;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d p = ptest::random_visible_point(hand, 0.1, 3.0);
    const Eigen::Vector4d s = ptest::stereo_features(hand.l_T_s, hand.r_T_s, p);
    const Eigen::Matrix<double, 4, 6> fd = ptest::stereo_fd(hand.l_T_s, hand.r_T_s, p);
    worst = std::max(
        worst, ptest::rel_err(parallax::parallel_stereo_interaction(s(0), s(2), s(1), b), fd));
    const Eigen::Vector4f sf = s.cast<float>();
    worst_f = std::max(worst_f, ptest::rel_err(parallax::parallel_stereo_interaction(
                                                   sf(0), sf(2), sf(1), static_cast<float>(b))
                                                   .cast<double>(),
                                               fd));
  }
  EXPECT_LT(worst, 1e-6);
  // float: the disparity x_l − x_r cancels digits (down to 0.027 of x for Z = 3 m), so the
  // 1/Z column carries ~ε_f/0.027 ≈ 5e-6 relative error; 1e-4 is the stated float bound.
  EXPECT_LT(worst_f, 1e-4);
}

TEST(StereoInteraction, ParallelClosedFormEqualsGeneralStacking) {
  const double b = 0.08;
  const auto rig = StereoRig<double>::parallel(b);
  const auto hand = ptest::hand_rig(b, 0.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d p = ptest::random_visible_point(hand, 0.1, 3.0);
    parallax::Vec4<double> s;
    ASSERT_EQ(rig.project(p, s), Status::ok);
    const Eigen::Matrix<double, 4, 6> closed =
        parallax::parallel_stereo_interaction(s(0), s(2), s(1), b);
    const Eigen::Matrix<double, 4, 6> general = parallax::stereo_point_interaction(rig, p);
    EXPECT_LT((closed - general).norm() / general.norm(), 1e-12) << i;
  }
}

TEST(StereoInteraction, StacksNPoints) {
  const auto rig = StereoRig<double>::verged(0.11, 0.5);
  parallax::Points<double, 4> pts;
  pts << -0.05, 0.05, 0.05, -0.05, -0.05, -0.05, 0.05, 0.05, 0.5, 0.5, 0.55, 0.55;
  Eigen::Matrix<double, 16, 6> l;
  ASSERT_EQ((parallax::stereo_point_interaction<double, 4>(rig, pts, l)), Status::ok);
  for (int i = 0; i < 4; ++i)
    EXPECT_TRUE(l.middleRows<4>(4 * i).isApprox(
        parallax::stereo_point_interaction(rig, Eigen::Vector3d(pts.col(i)))));
}

TEST(StereoInteraction, BadPointsGiveZeroAndAStatus) {
  const auto rig = StereoRig<double>::verged(0.11, 0.5);
  Eigen::Matrix<double, 4, 6> l;
  l.setConstant(9);
  EXPECT_EQ(parallax::stereo_point_interaction(rig, Eigen::Vector3d(0, 0, -1), l),
            Status::behind_camera);
  EXPECT_TRUE(l.isZero());
  EXPECT_EQ(parallax::stereo_point_interaction(rig, Eigen::Vector3d(std::nan(""), 0, 1), l),
            Status::non_finite_input);
  EXPECT_EQ(parallax::stereo_point_interaction(rig, Eigen::Vector3d(0, 0, INFINITY), l),
            Status::non_finite_input);
  EXPECT_TRUE(parallax::stereo_point_interaction(rig, Eigen::Vector3d(1.0, 0, 0.05)).isZero());
  // One bad point in a stack zeroes the whole matrix.
  parallax::Points<double, 2> pts;
  pts << 0, 0, 0, 0, 0.5, -0.5;
  Eigen::Matrix<double, 8, 6> l8 = Eigen::Matrix<double, 8, 6>::Constant(1);
  EXPECT_EQ((parallax::stereo_point_interaction<double, 2>(rig, pts, l8)), Status::behind_camera);
  EXPECT_TRUE(l8.isZero());
  // Closed form: zero and negative disparity, zero baseline, NaN.
  EXPECT_TRUE(parallax::parallel_stereo_interaction(0.1, 0.1, 0.0, 0.08).isZero());
  EXPECT_TRUE(parallax::parallel_stereo_interaction(0.1, 0.2, 0.0, 0.08).isZero());
  EXPECT_TRUE(parallax::parallel_stereo_interaction(0.2, 0.1, 0.0, 0.0).isZero());
  EXPECT_TRUE(parallax::parallel_stereo_interaction(std::nan(""), 0.1, 0.0, 0.08).isZero());
  EXPECT_TRUE(parallax::parallel_stereo_interaction(0.2f, 0.1f, INFINITY, 0.08f).isZero());
}

}  // namespace

// What a stereo servo sees worst: orbiting the target. The verged rig (12 cm, 15°, the
// catch's), a 3.76 cm square at 0.26 m. Orbiting the square's centre by 5° about the sensor's
// y axis (the sensor moves 22.7 mm and turns 5°) changes the features by at most 0.81 px
// (f = 408.7 px, the C270's); the same shift without the turn by 35.8 px. The two orbit
// directions hold the two smallest singular values of L, about 240× below the largest (in
// px per m and per rad): a pixel of the wrong shape in s is centimetres of orbit in L⁺ e
// (docs/catching.md, failure class 10).
TEST(StereoInteraction, OrbitingTheTargetIsWhatTheRigSeesWorst) {
  const auto rig = StereoRig<double>::verged(0.12, 15 * M_PI / 180);
  const double f = 408.7, z = ptest::OrbitProbe::z;
  const ptest::OrbitProbe probe([&](const Eigen::Matrix<double, 3, 4>& points) {
    Eigen::Matrix<double, 16, 1> s;
    EXPECT_EQ(rig.project(points, s), Status::ok);
    return Eigen::Matrix<double, 16, 1>(f * s);
  });
  const auto& p = probe.square;
  const double orbit = probe.orbit, shift = probe.shift;
  EXPECT_NEAR(probe.t.norm(), 0.0227, 0.0001);
  EXPECT_LT(orbit, 1.0);
  EXPECT_GT(shift, 30.0);
  Eigen::Matrix<double, 16, 6> l;
  ASSERT_EQ(parallax::stereo_point_interaction(rig, p, l), Status::ok);
  const Eigen::JacobiSVD<Eigen::Matrix<double, 16, 6>> svd(f * l, Eigen::ComputeFullV);
  const auto sv = svd.singularValues();
  EXPECT_GT(sv(0) / sv(5), 200);
  EXPECT_GT(sv(3) / sv(4), 5);   // the two orbits stand apart from the other four
  for (int k = 4; k < 6; ++k) {  // each an orbit: |v| / |ω| ≈ z, v ⟂ the axis it turns about
    const Eigen::Vector3d v = svd.matrixV().col(k).head<3>(), w = svd.matrixV().col(k).tail<3>();
    EXPECT_NEAR(v.norm() / w.norm(), z, 0.02);
    EXPECT_LT(std::abs(w.z()), 0.01 * w.norm());
  }
  std::printf(
      "orbit 5 deg: %.2f px, the same shift: %.1f px; singular values of L [px per m or rad]: "
      "%.0f %.0f %.0f %.0f %.1f %.1f\n",
      orbit, shift, sv(0), sv(1), sv(2), sv(3), sv(4), sv(5));
}
