#include "parallax/depth/triangulation.hpp"
#include "test_util.hpp"

namespace {

using parallax::Status;
using parallax::StereoRig;
using parallax::Vec2;
using parallax::Vec4;

Vec2<double> left_of(const Eigen::Vector4d& s) { return s.head<2>(); }
Vec2<double> right_of(const Eigen::Vector4d& s) { return s.tail<2>(); }

struct RigCase {
  double b, theta;
};
const RigCase kRigs[] = {
    {0.08, 0.0}, {0.11, 30 * M_PI / 180}, {0.11, 45 * M_PI / 180}, {0.11, 10 * M_PI / 180}};

TEST(Triangulate, RecoversGroundTruthWithoutNoise) {
  for (const RigCase& rc : kRigs) {
    const auto rig = StereoRig<double>::verged(rc.b, rc.theta);
    const auto hand = ptest::hand_rig(rc.b, rc.theta);
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d p = ptest::random_visible_point(hand, 0.1, 3.0);
      const Eigen::Vector4d s = ptest::stereo_features(hand.l_T_s, hand.r_T_s, p);
      const parallax::Triangulation<double> t = parallax::triangulate(rig, left_of(s), right_of(s));
      ASSERT_TRUE(t.valid);
      ASSERT_EQ(t.status, Status::ok);
      // Exact up to rounding, amplified by 1/disparity (Z/b up to ~40): 1e-9 relative.
      EXPECT_LT((t.point - p).norm() / p.norm(), 1e-9)
          << "theta=" << rc.theta << " p=" << p.transpose();
    }
  }
}

TEST(Triangulate, FloatRecoversGroundTruth) {
  const auto rig = StereoRig<float>::verged(0.11f, 0.5f);
  const auto hand = ptest::hand_rig(0.11f, 0.5f);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d p = ptest::random_visible_point(hand, 0.1, 3.0);
    const Eigen::Vector4f s = ptest::stereo_features(hand.l_T_s, hand.r_T_s, p).cast<float>();
    const auto t = parallax::triangulate(rig, Vec2<float>(s.head<2>()), Vec2<float>(s.tail<2>()));
    ASSERT_TRUE(t.valid);
    // float: the ray-closest-point solve divides by sin² of the ray angle (∝ (b/Z)²), so
    // ε_f ≈ 1.2e-7 grows by up to (Z/b)² ≈ 750 at 3 m: ~1e-4 observed, 1e-3 bound.
    EXPECT_LT((t.point.cast<double>() - p).norm() / p.norm(), 1e-3);
  }
}

// With 0.5 px noise on all four pixel coordinates (f = 800 px), the mean squared depth error
// over 10⁴ samples agrees with the first-order prediction J Σ Jᵀ to 20 %.
TEST(Triangulate, NoiseMatchesTheFirstOrderCovariance) {
  const double f = 800, sigma_px = 0.5;
  const Vec4<double> sigma = Vec4<double>::Constant(sigma_px / f);
  for (const RigCase& rc : kRigs) {
    const auto rig = StereoRig<double>::verged(rc.b, rc.theta);
    const auto hand = ptest::hand_rig(rc.b, rc.theta);
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d p = ptest::random_visible_point(hand, 0.3, 3.0);
      const Eigen::Vector4d s = ptest::stereo_features(hand.l_T_s, hand.r_T_s, p);
      const auto cov = parallax::triangulation_covariance(rig, left_of(s), right_of(s), sigma);
      ASSERT_EQ(cov.status, Status::ok);
      const double predicted = cov.covariance(2, 2);
      double mse = 0;
      const int n = 10000;
      for (int i = 0; i < n; ++i) {
        Eigen::Vector4d noisy = s;
        for (int j = 0; j < 4; ++j) noisy(j) += ptest::gaussian(sigma_px / f);
        const auto t = parallax::triangulate(rig, left_of(noisy), right_of(noisy));
        ASSERT_TRUE(t.valid);
        mse += (t.point.z() - p.z()) * (t.point.z() - p.z()) / n;
      }
      // Sampling error of a mean of 10⁴ squared Gaussians: ~1.4 %; second-order bias at the
      // smallest disparity here (~2 % relative depth noise): < 1 %. 20 % is the bound.
      EXPECT_NEAR(mse / predicted, 1.0, 0.2) << "theta=" << rc.theta << " Z=" << p.z();
    }
  }
}

// The docs claim the midpoint's depth noise is within a few per cent of the optimal (maximum-
// likelihood, reprojection-error) triangulation on these rigs. Check it against a Gauss–Newton
// ML estimate written here: their mean squared depth errors agree to 10 %.
TEST(Triangulate, MidpointNoiseIsCloseToTheOptimalEstimate) {
  const double sigma = 0.5 / 800;
  for (const RigCase& rc : kRigs) {
    const auto rig = StereoRig<double>::verged(rc.b, rc.theta);
    const auto hand = ptest::hand_rig(rc.b, rc.theta);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = ptest::random_visible_point(hand, 0.3, 2.0);
      const Eigen::Vector4d s = ptest::stereo_features(hand.l_T_s, hand.r_T_s, p);
      double mse_mid = 0, mse_ml = 0;
      const int n = 4000;
      for (int i = 0; i < n; ++i) {
        Eigen::Vector4d noisy = s;
        for (int j = 0; j < 4; ++j) noisy(j) += ptest::gaussian(sigma);
        const auto t = parallax::triangulate(rig, left_of(noisy), right_of(noisy));
        ASSERT_TRUE(t.valid);
        Eigen::Vector3d q = t.point;
        for (int it = 0; it < 10; ++it) {  // Gauss–Newton on the 4 reprojection residuals
          Eigen::Vector4d r = ptest::stereo_features(hand.l_T_s, hand.r_T_s, q) - noisy;
          Eigen::Matrix<double, 4, 3> j;
          for (int c = 0; c < 3; ++c) {
            Eigen::Vector3d dq = Eigen::Vector3d::Zero();
            dq(c) = 1e-7;
            j.col(c) = (ptest::stereo_features(hand.l_T_s, hand.r_T_s, q + dq) -
                        ptest::stereo_features(hand.l_T_s, hand.r_T_s, q - dq)) /
                       2e-7;
          }
          q -= (j.transpose() * j).ldlt().solve(j.transpose() * r);
        }
        mse_mid += (t.point.z() - p.z()) * (t.point.z() - p.z()) / n;
        mse_ml += (q.z() - p.z()) * (q.z() - p.z()) / n;
      }
      EXPECT_LT(mse_mid / mse_ml, 1.10) << "theta=" << rc.theta << " p=" << p.transpose();
      RecordProperty("midpoint_over_ml", std::to_string(mse_mid / mse_ml));
    }
  }
}

TEST(Triangulate, CovarianceJacobianEqualsFiniteDifferences) {
  const auto rig = StereoRig<double>::verged(0.11, 0.4);
  const auto hand = ptest::hand_rig(0.11, 0.4);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p = ptest::random_visible_point(hand, 0.2, 2.0);
    const Eigen::Vector4d s = ptest::stereo_features(hand.l_T_s, hand.r_T_s, p);
    const auto cov = parallax::triangulation_covariance(rig, left_of(s), right_of(s),
                                                        Vec4<double>(Vec4<double>::Constant(1e-3)));
    Eigen::Matrix<double, 3, 4> fd;
    const double h = 1e-7;
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector4d sp = s, sm = s;
      sp(k) += h;
      sm(k) -= h;
      fd.col(k) = (parallax::triangulate(rig, left_of(sp), right_of(sp)).point -
                   parallax::triangulate(rig, left_of(sm), right_of(sm)).point) /
                  (2 * h);
    }
    EXPECT_LT(ptest::rel_err(cov.jacobian, fd), 1e-6);
  }
}

TEST(Triangulate, InvalidInputsNeverGiveNonFiniteOutput) {
  const auto par = StereoRig<double>::parallel(0.08);
  const auto ver = StereoRig<double>::verged(0.11, 0.5);
  const double nan = std::nan("");
  struct Case {
    const StereoRig<double>* rig;
    Vec2<double> l, r;
    Status expected;
  };
  const Case cases[] = {
      {&par, {0.1, 0.0}, {0.1, 0.0}, Status::degenerate},     // zero disparity: parallel rays
      {&par, {0.1, 0.0}, {0.2, 0.0}, Status::behind_camera},  // negative disparity
      {&par, {nan, 0.0}, {0.1, 0.0}, Status::non_finite_input},
      {&par, {0.1, INFINITY}, {0.1, 0.0}, Status::non_finite_input},
      {&ver,
       {-std::tan(0.5), 0.0},
       {std::tan(0.5), 0.0},
       Status::degenerate},                                    // both rays straight ahead
      {&ver, {-0.9, 0.0}, {0.9, 0.0}, Status::behind_camera},  // rays meet behind the rig
  };
  for (const Case& c : cases) {
    const auto t = parallax::triangulate(*c.rig, c.l, c.r);
    EXPECT_FALSE(t.valid);
    EXPECT_EQ(t.status, c.expected) << c.l.transpose() << " | " << c.r.transpose();
    EXPECT_TRUE(t.point.allFinite());
    EXPECT_TRUE(t.point.isZero());
    const auto cov = parallax::triangulation_covariance(*c.rig, c.l, c.r,
                                                        Vec4<double>(Vec4<double>::Constant(1e-3)));
    EXPECT_NE(cov.status, Status::ok);
    EXPECT_TRUE(cov.covariance.allFinite());
  }
}

TEST(TriangulateDisparity, IsEquations242To244) {
  const double b = 0.08;
  const auto hand = ptest::hand_rig(b, 0.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d p = ptest::random_visible_point(hand, 0.1, 3.0);
    const Eigen::Vector4d s = ptest::stereo_features(hand.l_T_s, hand.r_T_s, p);
    const auto t = parallax::triangulate_disparity(left_of(s), right_of(s), b);
    ASSERT_TRUE(t.valid);
    EXPECT_LT((t.point - p).norm() / p.norm(), 1e-9);
  }
  // Zero and negative disparity, non-finite, bad baseline.
  EXPECT_EQ(parallax::triangulate_disparity(Vec2<double>(0.1, 0), Vec2<double>(0.1, 0), b).status,
            Status::invalid_depth);
  EXPECT_EQ(parallax::triangulate_disparity(Vec2<double>(0.1, 0), Vec2<double>(0.2, 0), b).status,
            Status::invalid_depth);
  EXPECT_EQ(parallax::triangulate_disparity(Vec2<double>(std::nan(""), 0), Vec2<double>(0.2, 0), b)
                .status,
            Status::non_finite_input);
  EXPECT_EQ(parallax::triangulate_disparity(Vec2<double>(0.2, 0), Vec2<double>(0.1, 0), 0.0).status,
            Status::invalid_argument);
  // Eq 2.51 in pixels: Z = b f / (u_l − u_r): 0.08 · 800 / 32 = 2 m.
  Status st;
  EXPECT_DOUBLE_EQ(parallax::disparity_depth(544.0, 512.0, 0.08, 800.0, &st), 2.0);
  EXPECT_EQ(st, Status::ok);
  EXPECT_EQ(parallax::disparity_depth(512.0, 512.0, 0.08, 800.0, &st), 0.0);
  EXPECT_EQ(st, Status::invalid_depth);
  EXPECT_EQ(parallax::disparity_depth(500.0, 512.0, 0.08, 800.0, &st), 0.0);
  EXPECT_EQ(st, Status::invalid_depth);
  EXPECT_EQ(parallax::disparity_depth(std::nan(""), 512.0, 0.08, 800.0, &st), 0.0);
  EXPECT_EQ(st, Status::non_finite_input);
}

TEST(VergedClosedForm, MatchesGroundTruthOffThePlaneYZero) {
  for (const double deg : {10.0, 30.0, 45.0}) {
    const double th = deg * M_PI / 180, b = 0.11;
    const auto hand = ptest::hand_rig(b, th);
    int checked = 0;
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d p = ptest::random_visible_point(hand, 0.1, 3.0);
      const Eigen::Vector4d s = ptest::stereo_features(hand.l_T_s, hand.r_T_s, p);
      if (std::abs(s(1)) < 0.02 || std::abs(s(3)) < 0.02) continue;  // well off Y = 0
      const auto v = parallax::triangulate_verged_closed_form(left_of(s), right_of(s), b);
      ASSERT_TRUE(v.result.valid) << p.transpose();
      EXPECT_NEAR(v.theta, th, 1e-9);
      // The closed form divides by y_r − y_l (small when Y is small): 1e-7 relative.
      EXPECT_LT((v.result.point - p).norm() / p.norm(), 1e-7) << p.transpose();
      ++checked;
    }
    EXPECT_GT(checked, 1000);
  }
}

TEST(VergedClosedForm, Equation274XIsWrongAndTheErratumIsRight) {
  // Erratum 7's own check: b = 0.11 m, θ = 30°; eq 2.74's X is far off, ours is exact.
  const double b = 0.11, th = 30 * M_PI / 180;
  const auto hand = ptest::hand_rig(b, th);
  const Eigen::Vector3d p(-0.073, 0.05, 0.6);
  const Eigen::Vector4d s = ptest::stereo_features(hand.l_T_s, hand.r_T_s, p);
  const double xl = s(0), yl = s(1), xr = s(2), yr = s(3);
  const double a = (yr * yr - yl * yl) - ((xr * yl) * (xr * yl) - (xl * yr) * (xl * yr));
  const double x_eq274 =
      b / (2 * a) * ((xr * yl - xl * yr) * (xr * yl - xl * yr) + (yr - yl) * (yr - yl));
  EXPECT_GT(std::abs(x_eq274 - p.x()), 0.1);
  const auto v = parallax::triangulate_verged_closed_form(left_of(s), right_of(s), b);
  ASSERT_TRUE(v.result.valid);
  EXPECT_NEAR(v.result.point.x(), p.x(), 1e-12);
}

TEST(VergedClosedForm, IsInvalidOnThePlaneYZero) {
  const double b = 0.11, th = 30 * M_PI / 180;
  const auto hand = ptest::hand_rig(b, th);
  for (int i = 0; i < 500; ++i) {
    Eigen::Vector3d p = ptest::random_visible_point(hand, 0.1, 3.0);
    p.y() = (i % 2 == 0) ? 0.0 : 1e-5 * p.z();  // on the plane, or within 1e-5 of it
    const Eigen::Vector4d s = ptest::stereo_features(hand.l_T_s, hand.r_T_s, p);
    const auto v = parallax::triangulate_verged_closed_form(left_of(s), right_of(s), b);
    EXPECT_FALSE(v.result.valid);
    EXPECT_EQ(v.result.status, Status::degenerate);
    EXPECT_TRUE(v.result.point.isZero());
    // The calibrated triangulation has no such singularity.
    EXPECT_TRUE(
        parallax::triangulate(StereoRig<double>::verged(b, th), left_of(s), right_of(s)).valid);
  }
  EXPECT_FALSE(parallax::triangulate_verged_closed_form(Vec2<double>(std::nan(""), 0.1),
                                                        Vec2<double>(0.1, 0.1), b)
                   .result.valid);
  // A parallel rig (θ = 0) is outside the closed form's domain (it divides by sin θ).
  const auto par = ptest::hand_rig(0.08, 0.0);
  const Eigen::Vector4d s =
      ptest::stereo_features(par.l_T_s, par.r_T_s, Eigen::Vector3d(0.01, 0.1, 0.5));
  EXPECT_FALSE(
      parallax::triangulate_verged_closed_form(left_of(s), right_of(s), 0.08).result.valid);
}

}  // namespace
