#include "parallax/camera/distortion.hpp"
#include "parallax/camera/pinhole.hpp"
#include "test_util.hpp"

namespace {

using parallax::BrownConrady;
using parallax::Status;
using parallax::Vec2;

/// The largest ‖J − J_fd‖ over 500 points in [−range, range]², J_fd by central differences
/// (h = 1e-6: error O(h²) + ε/h).
template <class Model>
double worst_jacobian_error(const Model& d, double range) {
  double worst = 0;
  for (int i = 0; i < 500; ++i) {
    const Vec2<double> x(ptest::uniform(-range, range), ptest::uniform(-range, range));
    Eigen::Matrix2d fd;
    const double h = 1e-6;
    for (int k = 0; k < 2; ++k) {
      Vec2<double> e = Vec2<double>::Zero();
      e(k) = h;
      fd.col(k) = (d.distort(x + e) - d.distort(x - e)) / (2 * h);
    }
    worst = std::max(worst, (d.jacobian(x) - fd).norm());
  }
  return worst;
}

// Values derived by hand from the Brown–Conrady definitions (OpenCV / Bouguet order):
// x = 0.2, y = −0.1, k1 = 0.1, k2 = 0.01, p1 = 0.001, p2 = 0.002, k3 = 0.0001.
// r² = 0.05, r⁴ = 0.0025, r⁶ = 0.000125; κ = 1 + 0.005 + 0.000025 + 0.0000000125 = 1.0050250125
// x_d = 0.2 κ + 2·0.001·0.2·(−0.1) + 0.002·(0.05 + 2·0.04)
//     = 0.2010050025 − 0.00004 + 0.00026 = 0.2012250025
// y_d = −0.1 κ + 0.001·(0.05 + 2·0.01) + 2·0.002·0.2·(−0.1)
//     = −0.10050250125 + 0.00007 − 0.00008 = −0.10051250125
TEST(BrownConrady, DistortMatchesHandDerivedValues) {
  BrownConrady<double> d;
  d.k1 = 0.1;
  d.k2 = 0.01;
  d.p1 = 0.001;
  d.p2 = 0.002;
  d.k3 = 0.0001;
  const Vec2<double> xd = d.distort(Vec2<double>(0.2, -0.1));
  EXPECT_NEAR(xd.x(), 0.2012250025, 1e-15);
  EXPECT_NEAR(xd.y(), -0.10051250125, 1e-15);
  // Radial only, on the axis: x_d = x (1 + k1 x²): 0.5 (1 + 0.1·0.25) = 0.5125 with k2 = k3 = 0.
  BrownConrady<double> r;
  r.k1 = 0.1;
  EXPECT_NEAR(r.distort(Vec2<double>(0.5, 0.0)).x(), 0.5125, 1e-15);
  // Tangential only: x_d = x + 2 p1 x y + p2 (r² + 2x²), y_d = y + p1 (r² + 2y²) + 2 p2 x y.
  BrownConrady<double> t;
  t.p1 = 0.01;
  t.p2 = -0.02;
  const Vec2<double> tt = t.distort(Vec2<double>(0.3, 0.4));  // r² = 0.25
  EXPECT_NEAR(tt.x(), 0.3 + 2 * 0.01 * 0.12 - 0.02 * (0.25 + 0.18), 1e-15);
  EXPECT_NEAR(tt.y(), 0.4 + 0.01 * (0.25 + 0.32) - 2 * 0.02 * 0.12, 1e-15);
}

TEST(BrownConrady, JacobianEqualsFiniteDifferences) {
  const auto cam = parallax::PinholeCamera<double>::logitech_c270();
  EXPECT_LT(worst_jacobian_error(*cam.distortion, 0.5), 1e-8);
}

// undistort(distort(x)) = x over the whole C270 image (a dense pixel grid, corners included).
TEST(BrownConrady, UndistortInvertsDistortOverTheC270Image) {
  const auto cam = parallax::PinholeCamera<double>::logitech_c270();
  const BrownConrady<double>& d = *cam.distortion;
  double worst = 0;
  for (int u = 0; u <= cam.width; u += 4) {
    for (int v = 0; v <= cam.height; v += 4) {
      // The ideal point whose distorted pixel is near (u, v).
      const Vec2<double> x((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy);
      const parallax::Undistorted<double> back = d.undistort(d.distort(x));
      ASSERT_EQ(back.status, Status::ok) << u << "," << v;
      worst = std::max(worst, (back.xy - x).norm());
    }
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(BrownConrady, FloatRoundTrip) {
  const auto cam = parallax::PinholeCamera<float>::logitech_c270();
  for (int i = 0; i < 1000; ++i) {
    const Vec2<float> x(static_cast<float>(ptest::uniform(-0.4, 0.4)),
                        static_cast<float>(ptest::uniform(-0.3, 0.3)));
    const auto back = cam.distortion->undistort(cam.distortion->distort(x));
    ASSERT_EQ(back.status, Status::ok);
    EXPECT_LT((back.xy - x).norm(), 1e-5f);  // tolerance 1e-6 on the residual, ~κ⁻¹ amplified
  }
}

TEST(BrownConrady, NonConvergenceIsAStatusNotAWrongAnswer) {
  // A strongly barrel-distorting model folds back beyond r ≈ 0.58 (x_d has a maximum there):
  // distorted points beyond that maximum have no preimage.
  BrownConrady<double> d;
  d.k1 = -1.0;
  const parallax::Undistorted<double> out = d.undistort(Vec2<double>(1.0, 0.0));
  EXPECT_EQ(out.status, Status::not_converged);
  EXPECT_TRUE(out.xy.isZero());
  // NaN input.
  EXPECT_EQ(d.undistort(Vec2<double>(std::nan(""), 0.0)).status, Status::non_finite_input);
  EXPECT_EQ(parallax::NoDistortion<double>{}.undistort(Vec2<double>(INFINITY, 0)).status,
            Status::non_finite_input);
}

// The full OpenCV model (rational, thin prism, tilt) and the fisheye: Jacobian against central
// differences, undistort(distort(x)) = x, and the hand-derived value of each extra term alone.
BrownConrady<double> full_model() {
  const double c[14] = {-0.31, 0.12,   0.001,   -0.0006, -0.02,  0.05,  0.01,
                        0.004, 0.0021, -0.0004, -0.0017, 0.0003, 0.012, -0.008};
  return BrownConrady<double>::from_opencv(c, 14);
}

TEST(BrownConradyFull, EachExtraTermAloneIsItsDefinition) {
  const Vec2<double> x(0.3, -0.2);  // r² = 0.13
  BrownConrady<double> r;           // rational: κ = (1 + k1 r²) / (1 + k4 r²)
  r.k1 = 0.1;
  r.k4 = 0.2;
  EXPECT_NEAR(r.distort(x).x(), 0.3 * (1 + 0.013) / (1 + 0.026), 1e-15);
  EXPECT_NEAR(r.distort(x).y(), -0.2 * (1 + 0.013) / (1 + 0.026), 1e-15);
  BrownConrady<double> p;  // prism: x + s1 r² + s2 r⁴, y + s3 r² + s4 r⁴
  p.s1 = 0.01;
  p.s2 = 0.02;
  p.s3 = -0.03;
  p.s4 = 0.04;
  EXPECT_NEAR(p.distort(x).x(), 0.3 + 0.01 * 0.13 + 0.02 * 0.0169, 1e-15);
  EXPECT_NEAR(p.distort(x).y(), -0.2 - 0.03 * 0.13 + 0.04 * 0.0169, 1e-15);
  // Tilt about x alone, against the matrix product of the definition (M = P_z(R)·R_x(τ)).
  BrownConrady<double> t;
  t.tau_x = 0.05;
  const double c = std::cos(0.05), s = std::sin(0.05);
  Eigen::Matrix3d rx;
  rx << 1, 0, 0, 0, c, s, 0, -s, c;
  Eigen::Matrix3d proj;
  proj << rx(2, 2), 0, -rx(0, 2), 0, rx(2, 2), -rx(1, 2), 0, 0, 1;
  const Eigen::Vector3d v = proj * rx * Eigen::Vector3d(0.3, -0.2, 1);
  EXPECT_NEAR(t.distort(x).x(), v.x() / v.z(), 1e-15);
  EXPECT_NEAR(t.distort(x).y(), v.y() / v.z(), 1e-15);
  EXPECT_TRUE(t.extended());
  EXPECT_FALSE(BrownConrady<double>().extended());
}

TEST(BrownConradyFull, JacobianEqualsFiniteDifferences) {
  EXPECT_LT(worst_jacobian_error(full_model(), 0.6), 1e-8);
  BrownConrady<double> rational_only;  // a real stereo_calib.cpp result's shape
  rational_only.k1 = 0.0371;
  rational_only.k2 = -0.4591;
  rational_only.k6 = -0.9257;
  EXPECT_LT(worst_jacobian_error(rational_only, 0.6), 1e-8);
}

TEST(BrownConradyFull, UndistortInvertsDistort) {
  const BrownConrady<double> d = full_model();
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec2<double> x(ptest::uniform(-0.55, 0.55), ptest::uniform(-0.42, 0.42));
    ASSERT_TRUE(d.physical(x));
    const parallax::Undistorted<double> back = d.undistort(d.distort(x));
    ASSERT_EQ(back.status, Status::ok);
    worst = std::max(worst, (back.xy - x).norm());
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(BrownConradyFull, OpenCvOrderRoundTripsAndTheShortestVectorIsChosen) {
  const BrownConrady<double> d = full_model();
  EXPECT_EQ(d.opencv_size(), 14);
  EXPECT_EQ(d.opencv(12), 0.012);
  EXPECT_EQ(d.opencv(7), 0.004);
  const double five[5] = {0.1, 0.2, 0.3, 0.4, 0.5};
  const BrownConrady<double> p = BrownConrady<double>::from_opencv(five, 5);
  EXPECT_EQ(p.opencv_size(), 5);
  EXPECT_EQ(p.k3, 0.5);
  EXPECT_FALSE(p.extended());
  BrownConrady<double> r = p;
  r.k5 = 0.01;
  EXPECT_EQ(r.opencv_size(), 8);
  r.s3 = 0.01;
  EXPECT_EQ(r.opencv_size(), 12);
}

TEST(BrownConradyFull, ARationalFoldIsNotPhysical) {
  // κ = 1 / (1 − r²): the denominator reaches 0 at r = 1, so points at r ≥ 1 are refused.
  BrownConrady<double> d;
  d.k4 = -1.0;
  EXPECT_TRUE(d.physical(Vec2<double>(0.5, 0.0)));
  EXPECT_FALSE(d.physical(Vec2<double>(1.2, 0.0)));
  auto cam = parallax::PinholeCamera<double>::thesis_simulation();
  cam.distortion = d;
  EXPECT_EQ(cam.project(Eigen::Vector3d(1.2, 0, 1)).status, Status::degenerate);
}

TEST(Equidistant, DistortIsThetaDOverR) {
  parallax::Equidistant<double> f;
  f.k1 = 0.03;
  f.k2 = -0.01;
  const Vec2<double> x(0.4, 0.3);  // r = 0.5
  const double t = std::atan(0.5);
  const double td = t * (1 + 0.03 * t * t - 0.01 * std::pow(t, 4));
  EXPECT_NEAR(f.distort(x).x(), 0.4 * td / 0.5, 1e-15);
  EXPECT_NEAR(f.distort(x).y(), 0.3 * td / 0.5, 1e-15);
  EXPECT_EQ(f.distort(Vec2<double>::Zero()), Vec2<double>::Zero());
}

TEST(Equidistant, JacobianEqualsFiniteDifferencesAndUndistortInverts) {
  parallax::Equidistant<double> f;
  f.k1 = 0.031;
  f.k2 = -0.012;
  f.k3 = 0.0043;
  f.k4 = -0.0011;
  EXPECT_LT(worst_jacobian_error(f, 1.5), 1e-8);
  // Near the axis the series branch (r < 1e-4) against differences too.
  EXPECT_LT(worst_jacobian_error(f, 5e-5), 1e-8);
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec2<double> x(ptest::uniform(-2, 2), ptest::uniform(-2, 2));
    const parallax::Undistorted<double> back = f.undistort(f.distort(x));
    ASSERT_EQ(back.status, Status::ok);
    worst = std::max(worst, (back.xy - x).norm() / (1 + x.squaredNorm()));
  }
  EXPECT_LT(worst, 1e-10);
  EXPECT_EQ(f.undistort(Vec2<double>(NAN, 0)).status, Status::non_finite_input);
  // θ_d beyond the model's range (θ_d(π/2) ≈ 1.62 here): no preimage.
  EXPECT_EQ(f.undistort(Vec2<double>(3.0, 0)).status, Status::not_converged);
}

TEST(Equidistant, FloatRoundTrip) {
  parallax::Equidistant<float> f;
  f.k1 = 0.031f;
  f.k2 = -0.012f;
  for (int i = 0; i < 1000; ++i) {
    const Vec2<float> x(static_cast<float>(ptest::uniform(-1, 1)),
                        static_cast<float>(ptest::uniform(-1, 1)));
    const auto back = f.undistort(f.distort(x));
    ASSERT_EQ(back.status, Status::ok);
    EXPECT_LT((back.xy - x).norm(), 1e-5f);
  }
}

TEST(LensModels, TheCameraRefusesTwoModelsNonFiniteTermsAndANegativeMinDepth) {
  auto cam = parallax::PinholeCamera<double>::logitech_c270();
  cam.fisheye = parallax::Equidistant<double>{};
  EXPECT_THROW(cam.validate(), std::invalid_argument);
  cam.distortion.reset();
  EXPECT_NO_THROW(cam.validate());
  cam.fisheye->k3 = NAN;
  EXPECT_THROW(cam.validate(), std::invalid_argument);
  cam = parallax::PinholeCamera<double>::logitech_c270();
  cam.distortion->tau_y = INFINITY;
  EXPECT_THROW(cam.validate(), std::invalid_argument);
  // A point behind the camera with a negative min_depth: refused, not ok.
  cam = parallax::PinholeCamera<double>::thesis_simulation();
  EXPECT_EQ(cam.project(Eigen::Vector3d(0, 0, -1), -2.0).status, Status::invalid_argument);
  EXPECT_EQ(cam.project(Eigen::Vector3d(0, 0, 1), NAN).status, Status::invalid_argument);
  EXPECT_EQ(cam.project(Eigen::Vector3d(0, 0, 1), 0.0).status, Status::ok);
}

}  // namespace
