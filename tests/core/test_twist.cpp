#include "parallax/core/twist.hpp"
#include "test_util.hpp"

namespace {

using parallax::Pose;
using parallax::Twist;
using parallax::Vec3;

TEST(Skew, IsTheCrossProduct) {
  for (int i = 0; i < 100; ++i) {
    const Vec3<double> w(ptest::uniform(-2, 2), ptest::uniform(-2, 2), ptest::uniform(-2, 2));
    const Vec3<double> p(ptest::uniform(-2, 2), ptest::uniform(-2, 2), ptest::uniform(-2, 2));
    EXPECT_LT((parallax::skew(w) * p - w.cross(p)).norm(), 1e-14);
  }
}

// velocity_twist(a_T_b) must give the twist of the same rigid body expressed in a:
// ω_a = R ω_b and v_a = R v_b + t × (R ω_b) (the velocity of the point at a's origin).
// Checked independently by differentiating the motion of a point numerically.
TEST(VelocityTwist, MapsABodyTwistBetweenFrames) {
  for (int i = 0; i < 200; ++i) {
    Pose<double> a_T_b = Pose<double>::Identity();
    a_T_b.linear() = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    a_T_b.translation() =
        Vec3<double>(ptest::uniform(-1, 1), ptest::uniform(-1, 1), ptest::uniform(-1, 1));
    Twist<double> xi_b;
    for (int k = 0; k < 6; ++k) xi_b(k) = ptest::uniform(-1, 1);
    const Twist<double> xi_a = parallax::velocity_twist(a_T_b) * xi_b;
    // Body frame b moves by exp(h ξ_b) in its own frame: a_T_b(h) = a_T_b exp(h ξ_b).
    // The same motion seen from a is exp(h ξ_a) with ξ_a the twist in a: a_T_b(h) a_T_b⁻¹.
    const double h = 1e-6;
    const ptest::Iso3d moved = a_T_b * ptest::reference_twist_exp(xi_b, h);
    const ptest::Iso3d delta = moved * a_T_b.inverse();  // exp(h ξ_a)
    const Eigen::Matrix4d log_approx = (delta.matrix() - Eigen::Matrix4d::Identity()) / h;
    Twist<double> fd;
    fd << log_approx(0, 3), log_approx(1, 3), log_approx(2, 3), log_approx(2, 1), log_approx(0, 2),
        log_approx(1, 0);
    // First-order error of the log is O(h |ξ|²) ~ 1e-6.
    EXPECT_LT((fd - xi_a).norm(), 1e-5) << i;
  }
}

TEST(VelocityTwist, HasTheBlockStructureOfErratum5) {
  Pose<double> a_T_b = Pose<double>::Identity();
  a_T_b.linear() = Eigen::AngleAxisd(0.3, Vec3<double>(1, 2, 3).normalized()).toRotationMatrix();
  a_T_b.translation() = Vec3<double>(0.1, -0.2, 0.3);
  const auto v = parallax::velocity_twist(a_T_b);
  const Eigen::Matrix3d tl = v.topLeftCorner<3, 3>(), br = v.bottomRightCorner<3, 3>();
  const Eigen::Matrix3d bl = v.bottomLeftCorner<3, 3>(), tr = v.topRightCorner<3, 3>();
  EXPECT_TRUE(tl.isApprox(a_T_b.linear()));
  EXPECT_TRUE(br.isApprox(a_T_b.linear()));
  EXPECT_TRUE(bl.isZero());
  const Eigen::Matrix3d expected_tr =
      parallax::skew(Vec3<double>(a_T_b.translation())) * a_T_b.linear();
  EXPECT_TRUE(tr.isApprox(expected_tr));
}

template <class S>
class TwistExp : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(TwistExp, Scalars);

TYPED_TEST(TwistExp, EqualsTheMatrixExponential) {
  using S = TypeParam;
  // double: rounding only; float: ~10 ε of the entries of a pose of size ~3.
  const double tol = std::is_same_v<S, double> ? 1e-12 : 5e-6;
  for (int i = 0; i < 500; ++i) {
    Eigen::Matrix<double, 6, 1> xi;
    for (int k = 0; k < 6; ++k) xi(k) = ptest::uniform(-2, 2);
    const double dt = i % 5 == 0 ? 1e-7 : ptest::uniform(0.0, 1.0);  // tiny and large angles
    const ptest::Iso3d ref = ptest::reference_twist_exp(xi, dt);
    const Pose<S> got = parallax::twist_exp<S>(xi.cast<S>(), static_cast<S>(dt));
    EXPECT_LT((got.matrix().template cast<double>() - ref.matrix()).cwiseAbs().maxCoeff(), tol)
        << i;
  }
}

TYPED_TEST(TwistExp, IsExactNotFirstOrder) {
  using S = TypeParam;
  // A pure rotation of π/2 about z held for 1 s: first order would give a non-rotation.
  Twist<S> xi = Twist<S>::Zero();
  xi(5) = static_cast<S>(M_PI / 2);
  xi(0) = S(1);  // with v = (1, 0, 0): the origin moves on a circle arc of radius 2/π
  const Pose<S> p = parallax::twist_exp<S>(xi, S(1));
  const S tol = std::is_same_v<S, double> ? S(1e-12) : S(1e-5);
  EXPECT_NEAR(p.linear()(0, 0), S(0), tol);
  EXPECT_NEAR(p.linear()(1, 0), S(1), tol);
  EXPECT_NEAR(p.translation().x(), S(2 / M_PI), tol);
  EXPECT_NEAR(p.translation().y(), S(2 / M_PI), tol);
}

}  // namespace
