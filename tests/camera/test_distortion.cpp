#include "parallax/camera/distortion.hpp"
#include "parallax/camera/pinhole.hpp"
#include "test_util.hpp"

namespace {

using parallax::BrownConrady;
using parallax::Status;
using parallax::Vec2;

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
  const BrownConrady<double>& d = *cam.distortion;
  for (int i = 0; i < 1000; ++i) {
    const Vec2<double> x(ptest::uniform(-0.5, 0.5), ptest::uniform(-0.4, 0.4));
    Eigen::Matrix2d fd;
    const double h = 1e-6;
    for (int k = 0; k < 2; ++k) {
      Vec2<double> e = Vec2<double>::Zero();
      e(k) = h;
      fd.col(k) = (d.distort(x + e) - d.distort(x - e)) / (2 * h);
    }
    EXPECT_LT((d.jacobian(x) - fd).norm(), 1e-8);  // central difference: O(h²) + ε/h
  }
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

}  // namespace
