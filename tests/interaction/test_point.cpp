#include <Eigen/QR>
#include <Eigen/SVD>
#include <cstdio>

#include "parallax/interaction/point.hpp"
#include "test_util.hpp"

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

using parallax::Status;

// Finite differences of the mono projection x = X/Z under a twist of the camera frame
// (the same harness as the stereo one, with the camera at the sensor origin).
Eigen::Matrix<double, 2, 6> mono_fd(const Eigen::Vector3d& p) {
  const ptest::Iso3d id = ptest::Iso3d::Identity();
  return ptest::stereo_fd(id, id, p).topRows<2>();
}

TEST(PointInteraction, EqualsFiniteDifferencesDouble) {
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const double z = ptest::uniform(0.1, 3.0);
    const Eigen::Vector3d p(ptest::uniform(-0.7, 0.7) * z, ptest::uniform(-0.7, 0.7) * z, z);
    const Eigen::Matrix<double, 2, 6> l = parallax::point_interaction(p.x() / z, p.y() / z, z);
    worst = std::max(worst, ptest::rel_err(l, mono_fd(p)));
  }
  // Central differences with h = 1e-6: truncation O(h²) and rounding O(ε/h) ≈ 1e-10.
  EXPECT_LT(worst, 1e-6);
}

TEST(PointInteraction, EqualsFiniteDifferencesFloat) {
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const double z = ptest::uniform(0.1, 3.0);
    const Eigen::Vector3d p(ptest::uniform(-0.7, 0.7) * z, ptest::uniform(-0.7, 0.7) * z, z);
    const Eigen::Vector3f pf = p.cast<float>();
    const Eigen::Matrix<float, 2, 6> l =
        parallax::point_interaction(pf.x() / pf.z(), pf.y() / pf.z(), pf.z());
    worst = std::max(worst, ptest::rel_err(l.cast<double>(), mono_fd(pf.cast<double>())));
  }
  // float: each entry carries a few ε_f ≈ 1.2e-7 of rounding; 1e-5 leaves a 10× margin.
  EXPECT_LT(worst, 1e-5);
}

TEST(PointInteraction, IsEquation221) {
  const double x = 0.3, y = -0.2, z = 2.0;
  const Eigen::Matrix<double, 2, 6> l = parallax::point_interaction(x, y, z);
  Eigen::Matrix<double, 2, 6> expected;
  expected << -0.5, 0, 0.15, -0.06, -1.09, -0.2,  //
      0, -0.5, -0.1, 1.04, 0.06, -0.3;
  EXPECT_LT((l - expected).norm(), 1e-15);
}

TEST(PointInteraction, StacksNPoints) {
  parallax::MonoFeatures<double, 4> s;
  s << 0.1, 0.2, -0.1, 0.2, 0.1, -0.2, -0.1, -0.2;
  Eigen::Vector4d z(1, 1.5, 2, 2.5);
  Eigen::Matrix<double, 8, 6> l;
  ASSERT_EQ((parallax::point_interaction<double, 4>(s, z, l)), Status::ok);
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(l.middleRows<2>(2 * i), parallax::point_interaction(s(2 * i), s(2 * i + 1), z(i)));
}

TEST(PointInteraction, BadDepthOrNonFiniteGivesZeroAndAStatus) {
  Eigen::Matrix<double, 2, 6> l;
  for (const double z : {0.0, -1.0, kInf, -kInf, 1e-320}) {
    l.setConstant(5);
    EXPECT_EQ(parallax::point_interaction(0.1, 0.1, z, l), Status::invalid_depth) << z;
    EXPECT_TRUE(l.isZero());
  }
  EXPECT_EQ(parallax::point_interaction(0.1, 0.1, std::nan(""), l), Status::non_finite_input);
  EXPECT_EQ(parallax::point_interaction(std::nan(""), 0.1, 1.0, l), Status::non_finite_input);
  EXPECT_EQ(parallax::point_interaction(0.1, kInf, 1.0, l), Status::non_finite_input);
  EXPECT_TRUE(parallax::point_interaction(0.1, 0.1, -2.0).isZero());
  parallax::MonoFeatures<float, 2> s;
  s << 0.1f, 0.1f, 0.2f, 0.2f;
  Eigen::Vector2f z(1.0f, 0.0f);
  Eigen::Matrix<float, 4, 6> lf = Eigen::Matrix<float, 4, 6>::Constant(3);
  EXPECT_EQ((parallax::point_interaction<float, 2>(s, z, lf)), Status::invalid_depth);
  EXPECT_TRUE(lf.isZero());
}

}  // namespace

// What one camera sees worst, beside the stereo rig's (test_stereo.cpp): the same 3.76 cm
// square at 0.26 m, the camera at the sensor's origin, f = 408.7 px. Orbiting the square's
// centre by 5° (the sensor moves 22.7 mm and turns 5°) changes the four points by 0.30 px,
// against the verged rig's 0.81 px; the same shift without the turn by 35.9 px. With the turn
// left free, the two weakest directions of translation cost 16.4 px per metre: 20 mm is a
// third of a pixel, under the exact feed's detection noise (σ up to 0.5 px). So a mono run can
// end 20 mm from its grasp with an image that matches s* to its noise, and the servo, which
// has only that image, says ok (docs/catching.md, failure class 5).
TEST(PointInteraction, TwentyMillimetresOfOrbitAreAThirdOfAPixelToOneCamera) {
  const double f = 408.7, z = ptest::OrbitProbe::z;
  const ptest::OrbitProbe probe([&](const Eigen::Matrix<double, 3, 4>& points) {
    Eigen::Matrix<double, 8, 1> s;
    for (int i = 0; i < 4; ++i) s.segment<2>(2 * i) = f * points.col(i).hnormalized();
    return s;
  });
  const auto& p = probe.square;
  const double orbit = probe.orbit, shift = probe.shift;
  EXPECT_NEAR(probe.t.norm(), 0.0227, 0.0001);
  EXPECT_LT(orbit, 0.35);
  EXPECT_GT(shift, 30.0);
  Eigen::Matrix<double, 8, 6> l;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d x = p.col(i).hnormalized();
    Eigen::Matrix<double, 2, 6> li;
    ASSERT_EQ(parallax::point_interaction(x.x(), x.y(), z, li), Status::ok);
    l.middleRows<2>(2 * i) = li;
  }
  l *= f;
  const Eigen::JacobiSVD<Eigen::Matrix<double, 8, 6>> svd(l);
  EXPECT_GT(svd.singularValues()(0) / svd.singularValues()(5), 600);
  // Translation with the turn free: project the translation columns off the rotation's span.
  const Eigen::Matrix<double, 8, 3> lw = l.rightCols<3>();
  const Eigen::Matrix<double, 8, 8> off = Eigen::Matrix<double, 8, 8>::Identity() -
                                          lw * lw.completeOrthogonalDecomposition().pseudoInverse();
  const Eigen::Vector3d per_m =
      Eigen::JacobiSVD<Eigen::Matrix<double, 8, 3>>(off * l.leftCols<3>()).singularValues();
  EXPECT_LT(per_m(2) * 0.020, 0.5);  // 20 mm, under the noise
  EXPECT_GT(per_m(0) * 0.020, 5.0);  // along the axis: the scale of the square, seen
  std::printf(
      "orbit 5 deg: %.2f px, the same shift: %.1f px; translation, turn free: %.1f %.1f "
      "%.1f px per m\n",
      orbit, shift, per_m(0), per_m(1), per_m(2));
}
