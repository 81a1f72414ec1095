// Hostile inputs against geometry and numerics (cases 11-15: camera/, depth/,
// interaction/, core/pinv) and a randomized property test per module (fixed seed, >= 1e5
// hostile inputs: no non-finite output, statuses that match the output).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "hostile/hostile_util.hpp"
#include "parallax/camera/features.hpp"
#include "parallax/camera/pinhole.hpp"
#include "parallax/camera/stereo_rig.hpp"
#include "parallax/core/pinv.hpp"
#include "parallax/depth/triangulation.hpp"
#include "parallax/interaction/point.hpp"
#include "parallax/interaction/stereo.hpp"
#include "parallax/servo/servo.hpp"

namespace {

using namespace parallax;
using V2 = Vec2<double>;
using V3 = Vec3<double>;
constexpr double kDenorm = std::numeric_limits<double>::denorm_min();

// ---- case 11: a projection beyond the distortion's fold ----------------------------------

TEST(HostileCase11, ProjectionBeyondTheFoldIsRefused) {
  PinholeCamera<double> cam = PinholeCamera<double>::thesis_simulation();
  BrownConrady<double> d;
  d.k1 = -1;  // r·(1 − r²) turns back at r = 1/√3
  cam.distortion = d;
  cam.validate();
  const Projection<double> p = cam.project(V3(1.2, 0, 1));
  EXPECT_EQ(p.status, Status::degenerate);
  EXPECT_EQ(p.uv, V2::Zero());
  // Inside the monotonic range it projects and round-trips:
  const Projection<double> q = cam.project(V3(0.5, 0.1, 1));
  ASSERT_TRUE(q.status == Status::ok || q.status == Status::outside_image);
  V2 back;
  ASSERT_EQ(cam.to_normalized(q.uv, back), Status::ok);
  EXPECT_LT((back - V2(0.5, 0.1)).norm(), 1e-9);
  // The bound itself: 1/√3 for k1 = −1 (g(u) = 1 − 3u).
  EXPECT_TRUE(d.physical(V2(0.57, 0)));
  EXPECT_FALSE(d.physical(V2(0.58, 0)));
}

TEST(HostileCase11, HigherOrderFoldIsFoundBetweenMonotonicEnds) {
  // g(u) = 1 − 2.7u + 1.5u²: with k1 = −0.9, k2 = 0.3 the radial map dips and recovers, so
  // a point far out can have a positive local Jacobian and still lie beyond the fold.
  BrownConrady<double> d;
  d.k1 = -0.9;
  d.k2 = 0.3;
  const auto g = [&](double u) { return 1 + 3 * d.k1 * u + 5 * d.k2 * u * u; };
  ASSERT_LT(g(0.9), 0.0);  // a fold inside
  ASSERT_GT(g(2.0), 0.0);  // and increasing again far out
  EXPECT_FALSE(d.physical(V2(std::sqrt(2.0), 0)));
  EXPECT_TRUE(d.physical(V2(0.3, 0)));
}

// ---- case 12: a camera never validated -------------------------------------------------------

TEST(HostileCase12, AnUnvalidatedCameraGivesInvalidArgumentNeverInfinity) {
  for (double f : {0.0, std::nan(""), -800.0, kDenorm}) {
    PinholeCamera<double> cam;
    cam.fx = cam.fy = f;
    V2 xy(7, 7);
    EXPECT_EQ(cam.to_normalized(V2(10, 10), xy), Status::invalid_argument) << f;
    EXPECT_EQ(xy, V2::Zero());
    const Projection<double> p = cam.project(V3(0.1, 0.1, 1));
    EXPECT_EQ(p.status, Status::invalid_argument) << f;
    EXPECT_TRUE(all_finite(p.uv));
    PixelPoints<double, 2> uv;
    uv << 10, 20, 10, 20;
    MonoFeatures<double, 2> s;
    std::array<bool, 2> valid{};
    EXPECT_EQ(mono_features(cam, uv, s, valid), Status::invalid_argument);
    EXPECT_TRUE(all_finite(s));
    EXPECT_FALSE(valid[0] || valid[1]);
    EXPECT_THROW(cam.validate(), std::invalid_argument);
  }
}

TEST(HostileCase12, TheServoValidatesTheRigItStores) {
  using ServoT = servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated>;
  ServoT::Config c;
  c.features.rig.left_T_sensor.matrix()(0, 0) = std::nan("");
  EXPECT_THROW(ServoT s(c), std::invalid_argument);
  c.features.rig = StereoRig<double>{};  // both cameras at the same place
  EXPECT_THROW(ServoT s(c), std::invalid_argument);
}

// ---- case 13: a pair off the epipolar line ---------------------------------------------------

TEST(HostileCase13, TriangulationReportsItsResidualAndRefusesBeyondTheThreshold) {
  const StereoRig<double> rig = StereoRig<double>::parallel(0.1);
  Vec4<double> s;
  ASSERT_EQ(rig.project(V3(0.02, 0.01, 0.6), s), Status::ok);
  const Triangulation<double> exact = triangulate(rig, V2(s.head<2>()), V2(s.tail<2>()));
  ASSERT_TRUE(exact.valid);
  EXPECT_LT(exact.residual, 1e-12);
  // A small offset δ off the epipolar line gives a residual ≈ δ:
  const Triangulation<double> small = triangulate(rig, V2(s.head<2>()), V2(s(2), s(3) + 0.003));
  EXPECT_TRUE(small.valid);
  EXPECT_NEAR(small.residual, 0.003, 0.0003);
  const V2 off(s(2), s(3) + 0.3);  // 240 px at f = 800 px off the epipolar line
  const Triangulation<double> loose = triangulate(rig, V2(s.head<2>()), off);
  EXPECT_TRUE(loose.valid);  // without a threshold: valid, but the residual says it
  EXPECT_GT(loose.residual, 0.1);
  const Triangulation<double> t = triangulate(rig, V2(s.head<2>()), off, 1e-6, 0.05);
  EXPECT_FALSE(t.valid);
  EXPECT_EQ(t.status, Status::outlier);
  EXPECT_EQ(t.point, V3::Zero());
  EXPECT_EQ(t.residual, loose.residual);
}

TEST(HostileCase13, TheStereoServoRefusesAPairOffTheEpipolarLine) {
  using ServoT = servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated>;
  ServoT::Config c;
  c.features.rig = StereoRig<double>::parallel(0.1);
  Eigen::Matrix<double, 3, 4> p;
  p << -0.05, 0.05, 0.05, -0.05, -0.05, -0.05, 0.05, 0.05, 0.5, 0.5, 0.5, 0.5;
  ASSERT_EQ(c.features.rig.project<4>(p, c.desired), Status::ok);
  ServoT servo(c);
  ServoT::FeatureVector s = c.desired * 1.1;
  s(3) += 0.3;  // point 1, right image, 240 px down
  ASSERT_EQ(servo.observe(0.0, s), Status::ok);
  Twist<double> v;
  EXPECT_EQ(servo.update(0.01, v), Status::outlier);
  EXPECT_EQ(v, Twist<double>::Zero());
}

// ---- case 14: pseudo-inverses at any scale ---------------------------------------------------

template <class P>
void scale_invariance(const P& policy, const char* name, double sigma_tolerance = 1e-9) {
  Eigen::Matrix<double, 8, 6> l;
  std::mt19937_64 gen(1514);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < l.size(); ++i) l.data()[i] = u(gen);
  l += Eigen::Matrix<double, 8, 6>::Identity() * 3;  // well conditioned
  Eigen::Matrix<double, 6, 8> ref;
  const pinv::Info<double> ri = pinv::Svd(1e-9).compute(l, ref);
  ASSERT_EQ(ri.status, Status::ok);
  Eigen::Matrix<double, 6, 8> own;
  const pinv::Info<double> oi = policy.compute(l, own);  // the policy at scale 1
  ASSERT_EQ(oi.status, Status::ok);
  for (double k : {1e160, 1e200, 1e-200, 1e300, 1e-300, 1e-310}) {
    const Eigen::Matrix<double, 8, 6> a = l * k;
    Eigen::Matrix<double, 6, 8> x;
    const pinv::Info<double> info = policy.compute(a, x);
    SCOPED_TRACE(std::string(name) + " at scale " + std::to_string(k));
    EXPECT_FALSE(std::isnan(info.sigma_max));
    EXPECT_FALSE(std::isnan(info.sigma_min));
    ASSERT_TRUE(all_finite(x));
    // What the policy reports at scale 1 (exact, or its documented bound or estimate), times
    // k; Guarded's fast-path bound is within √6 of the exact value its fallback reports.
    const double ratio = info.sigma_max / (oi.sigma_max * k);
    EXPECT_TRUE(ratio >= 1 / (1 + sigma_tolerance) && ratio <= 1 + sigma_tolerance) << ratio;
    if (info.status == Status::ok && info.damping == 0) {
      EXPECT_EQ(info.rank, 6);
      // A⁺ of k·L is L⁺/k: compare relative to the reference's size.
      EXPECT_LT((x * k - ref).norm() / ref.norm(), 1e-8);
    } else {
      // The only admissible reasons: the absolute damping acts at this (tiny) scale, or the
      // undamped A⁺ overflows (degenerate, zero).
      EXPECT_TRUE(k < 1e-100) << to_string(info.status);
      if (info.status == Status::degenerate && info.damping == 0) {
        EXPECT_TRUE(x.isZero(0));
      }
    }
  }
}

TEST(HostileCase14, PseudoInversesAreScaleInvariantOverTheFiniteRange) {
  scale_invariance(pinv::Svd(), "Svd");
  scale_invariance(pinv::NormalEquations(), "NormalEquations");
  // The damped policies have an absolute damping μ: at k = 1e-200 σ ≪ μ, so their result is
  // damped (degenerate, bounded) — the true reason — and above it exact.
  scale_invariance(pinv::DampedLeastSquares(1e-2, 2e-2), "DampedLeastSquares");
  scale_invariance(pinv::Guarded(), "Guarded", 1.45);
}

TEST(HostileCase14, GuardedFloatAt1e20) {
  Eigen::Matrix<float, 8, 6> l = Eigen::Matrix<float, 8, 6>::Identity() * 2.0f;
  l(6, 0) = 0.5f;
  l(7, 3) = -0.5f;
  Eigen::Matrix<float, 6, 8> x, ref;
  ASSERT_EQ(pinv::Guarded().compute(l, ref).status, Status::ok);
  const pinv::Info<float> info = pinv::Guarded().compute(Eigen::Matrix<float, 8, 6>(l * 1e20f), x);
  EXPECT_EQ(info.status, Status::ok);
  EXPECT_EQ(info.rank, 6);
  EXPECT_LT((x * 1e20f - ref).norm() / ref.norm(), 1e-4f);
}

TEST(HostileCase14, ServoWithAHugeFeatureSaysWhyItDoesNotMove) {
  using ServoT = servo::Servo<servo::MonoPoints<double, 4>, depth::Fixed>;
  ServoT::Config c;
  c.desired << -0.1, -0.1, 0.1, -0.1, 0.1, 0.1, -0.1, 0.1;
  ServoT servo(c);
  ServoT::FeatureVector s = c.desired;
  s(0) = 1e100;
  ASSERT_EQ(servo.observe(0.0, s), Status::ok);
  Twist<double> v;
  EXPECT_EQ(servo.update(0.01, v), Status::outside_image);  // beyond Config::max_feature
  EXPECT_EQ(v, Twist<double>::Zero());
}

// ---- case 15: exact statuses of the geometry ---------------------------------------------------

TEST(HostileCase15, PointInteractionNamesTheCause) {
  Eigen::Matrix<double, 2, 6> l;
  EXPECT_EQ(point_interaction(1e200, 0.0, 1.0, l), Status::non_finite_input);
  EXPECT_EQ(l, (Eigen::Matrix<double, 2, 6>::Zero()));
  EXPECT_EQ(point_interaction(0.1, 0.1, kDenorm, l), Status::invalid_depth);
  EXPECT_EQ(point_interaction(0.1, 0.1, -1.0, l), Status::invalid_depth);
  EXPECT_EQ(point_interaction(0.1, 0.1, std::nan(""), l), Status::non_finite_input);
  EXPECT_EQ(point_interaction(0.1, 0.1, 1.0, l), Status::ok);
}

TEST(HostileCase15, DisparityDepthOverflowAndNegativeThresholds) {
  Status st = Status::ok;
  EXPECT_EQ(disparity_depth(1e308, -1e308, 0.1, 800.0, &st), 0.0);
  EXPECT_EQ(st, Status::non_finite_input);
  EXPECT_EQ(disparity_depth(10.0, 20.0, 0.1, 800.0, &st, -100.0), 0.0);  // negative min
  EXPECT_EQ(st, Status::invalid_argument);
  EXPECT_EQ(disparity_depth(20.0, 10.0, 1e-300, 1e-300, &st), 0.0);  // z underflows to 0
  EXPECT_EQ(st, Status::invalid_depth);
  EXPECT_NEAR(disparity_depth(20.0, 10.0, 0.1, 800.0, &st), 8.0, 1e-12);
  EXPECT_EQ(st, Status::ok);
  const Triangulation<double> t = triangulate_disparity(V2(-0.1, 0), V2(0.1, 0), 0.1, -1.0);
  EXPECT_FALSE(t.valid);  // a negative disparity (behind the rig) must not pass a negative min
  EXPECT_EQ(t.status, Status::invalid_argument);
  const Triangulation<double> o = triangulate_disparity(V2(1e308, 0), V2(-1e308, 0), 0.1);
  EXPECT_EQ(o.status, Status::non_finite_input);
}

TEST(HostileCase15, RigBaselineMustBePhysical) {
  EXPECT_THROW(StereoRig<double>::parallel(4.9e-324), std::invalid_argument);
  EXPECT_THROW(StereoRig<double>::verged(1e-9, 0.1), std::invalid_argument);
  EXPECT_NO_THROW(StereoRig<double>::parallel(1e-6));
  Pose<double> l = Pose<double>::Identity(), r = Pose<double>::Identity();
  r.translation() << -1e-300, 0, 0;
  EXPECT_THROW(StereoRig<double>::from_extrinsics(l, r), std::invalid_argument);
}

// ---- case 16: the last wrong statuses of the public API ----------------------------------

TEST(HostileCase16, ANegativeMinDepthIsRefusedNotAPassForPointsBehind) {
  const PinholeCamera<double> cam = PinholeCamera<double>::thesis_simulation();
  EXPECT_EQ(cam.project(V3(0, 0, -1), -2.0).status, Status::invalid_argument);
  EXPECT_EQ(cam.project(V3(0, 0, 1), std::nan("")).status, Status::invalid_argument);
  EXPECT_EQ(cam.project(V3(0, 0, -1)).status, Status::behind_camera);
}

TEST(HostileCase16, ADefaultRigHasNoBaselineAndSaysSo) {
  const StereoRig<double> rig;  // both cameras at the sensor's origin
  const Triangulation<double> t = triangulate(rig, V2(0.1, 0), V2(0.05, 0));
  EXPECT_EQ(t.status, Status::invalid_argument);
  EXPECT_FALSE(t.valid);
  EXPECT_EQ(t.point, V3::Zero());
}

TEST(HostileCase16, ATinyOrDenormalDepthIsAnInvalidDepth) {
  Eigen::Matrix<double, 2, 6> l;
  for (double z : {1e-300, 1e-200, 1e-7, kDenorm}) {
    EXPECT_EQ(point_interaction(0.1, 0.1, z, l), Status::invalid_depth) << z;
    EXPECT_EQ(l, (Eigen::Matrix<double, 2, 6>::Zero()));
    EXPECT_EQ(point_interaction(1e10, 0.1, z, l), Status::invalid_depth) << z;  // x·(1/Z) overflows
  }
  EXPECT_EQ(point_interaction(0.1, 0.1, 1e-6, l), Status::ok);  // the floor itself: 1 µm
  // Through the stereo matrix: a point 1e-300 m in front of a camera.
  const StereoRig<double> rig = StereoRig<double>::parallel(0.1);
  Eigen::Matrix<double, 4, 6> ls;
  EXPECT_EQ(stereo_point_interaction(rig, V3(-0.05, 0, 1e-300), ls), Status::invalid_depth);
}

TEST(HostileCase16, SvdAndNormalEquationsKeepAScaledMatrixUntilItsInverseOverflows) {
  Eigen::Matrix<double, 8, 6> l = Eigen::Matrix<double, 8, 6>::Zero();
  l.topRows<6>() = Eigen::Matrix<double, 6, 6>::Identity() * 2;
  l(6, 0) = 0.5;
  l(7, 3) = -0.25;
  for (double k : {1e-300, 1e-307}) {  // A⁺ ~ 1/k representable: ok
    Eigen::Matrix<double, 6, 8> x;
    EXPECT_EQ(pinv::Svd().compute(Eigen::Matrix<double, 8, 6>(l * k), x).status, Status::ok) << k;
    EXPECT_EQ(pinv::NormalEquations().compute(Eigen::Matrix<double, 8, 6>(l * k), x).status,
              Status::ok)
        << k;
  }
  // Denormal entries: A⁺ would be ~1e310, beyond double: zero and degenerate (the floor).
  Eigen::Matrix<double, 6, 8> x;
  const pinv::Info<double> si = pinv::Svd().compute(Eigen::Matrix<double, 8, 6>(l * 1e-310), x);
  EXPECT_EQ(si.status, Status::degenerate);
  EXPECT_TRUE(x.isZero(0));
  const pinv::Info<double> ni =
      pinv::NormalEquations().compute(Eigen::Matrix<double, 8, 6>(l * 1e-310), x);
  EXPECT_EQ(ni.status, Status::degenerate);
  EXPECT_TRUE(x.isZero(0));
}

// ---- property tests ---------------------------------------------------------------------

TEST(HostileProperty, CameraUnderRandomPointsPixelsAndIntrinsics) {
  std::mt19937_64 gen(15201);
  long tried = 0, violations = 0;
  PinholeCamera<double> c270 = PinholeCamera<double>::logitech_c270();
  PinholeCamera<double> folded = PinholeCamera<double>::thesis_simulation();
  BrownConrady<double> d;
  d.k1 = -0.8;
  d.k2 = 0.3;
  folded.distortion = d;
  for (int k = 0; k < 100000; ++k) {
    PinholeCamera<double> cam = k % 3 == 0 ? c270 : k % 3 == 1 ? folded : PinholeCamera<double>{};
    if (k % 3 == 2) {
      const auto f = hostile::vector<4>(gen, 1000.0, 0.5);
      cam.fx = f(0), cam.fy = f(1), cam.cx = f(2), cam.cy = f(3);
    }
    const Projection<double> p = cam.project(hostile::vector<3>(gen, 2.0, 0.7));
    V2 xy;
    const Status st = cam.to_normalized(hostile::vector<2>(gen, 1000.0, 0.7), xy);
    ++tried;
    bool ok = all_finite(p.uv) && all_finite(p.xy) && all_finite(xy);
    if (st != Status::ok) ok = ok && xy == V2::Zero();
    if (p.status == Status::ok && cam.distortion) {  // what it projects, it undistorts back
      V2 back;
      ok = ok && cam.to_normalized(p.uv, back) == Status::ok &&
           (back - p.xy).norm() <= 1e-6 * (1 + p.xy.norm());
    }
    if (!ok && ++violations <= 3)
      ADD_FAILURE() << "step " << k << " fx " << cam.fx << " project " << to_string(p.status)
                    << " uv " << p.uv.transpose() << " xy " << p.xy.transpose() << " to_normalized "
                    << to_string(st) << " " << xy.transpose();
  }
  EXPECT_EQ(tried, 100000);
  EXPECT_EQ(violations, 0);
}

TEST(HostileProperty, TriangulationAndInteractionUnderRandomInput) {
  std::mt19937_64 gen(15202);
  const StereoRig<double> rigs[2] = {StereoRig<double>::parallel(0.08),
                                     StereoRig<double>::verged(0.11, 0.5236)};
  long tried = 0, violations = 0;
  for (int k = 0; k < 100000; ++k) {
    const StereoRig<double>& rig = rigs[k % 2];
    const V2 l = hostile::vector<2>(gen, 0.5, 0.7), r = hostile::vector<2>(gen, 0.5, 0.7);
    const Triangulation<double> t = triangulate(rig, l, r, 1e-6, 0.01);
    bool ok =
        all_finite(t.point) && std::isfinite(t.residual) && t.valid == (t.status == Status::ok);
    if (t.valid)
      ok = ok && t.residual <= 0.01;
    else
      ok = ok && t.point == V3::Zero();
    Eigen::Matrix<double, 4, 6> ls;
    const Status ss = stereo_point_interaction(rig, hostile::vector<3>(gen, 1.0, 0.7), ls);
    ok = ok && all_finite(ls) && (ss == Status::ok || ls.isZero(0));
    Eigen::Matrix<double, 2, 6> lp;
    const auto xyz = hostile::vector<3>(gen, 1.0, 0.6);
    const Status ps = point_interaction(xyz(0), xyz(1), xyz(2), lp);
    ok = ok && all_finite(lp) && (ps == Status::ok || lp.isZero(0));
    Status ds = Status::ok;
    const auto u = hostile::vector<4>(gen, 500.0, 0.6);
    const double z =
        disparity_depth(u(0), u(1), std::abs(u(2)), std::abs(u(3)), &ds, hostile::scalar(gen));
    ok = ok && std::isfinite(z) && (ds == Status::ok ? z > 0 : z == 0);
    ++tried;
    violations += ok ? 0 : 1;
  }
  EXPECT_EQ(tried, 100000);
  EXPECT_EQ(violations, 0);
}

template <class P>
void pinv_property(const P& policy, std::uint64_t seed, long* tried, long* violations) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 25000; ++k) {
    Eigen::Matrix<double, 8, 6> a;
    const int kind = static_cast<int>(gen() % 4);
    const double scale = std::ldexp(1.0, static_cast<int>(gen() % 2000) - 1000);
    for (int i = 0; i < a.size(); ++i)
      a.data()[i] = kind == 0 ? hostile::scalar(gen) : u(gen) * scale;
    if (kind == 2) a.col(static_cast<int>(gen() % 6)).setZero();  // rank deficient
    Eigen::Matrix<double, 6, 8> x;
    const pinv::Info<double> info = policy.compute(a, x);
    ++*tried;
    bool ok = all_finite(x) && !std::isnan(info.sigma_max) && !std::isnan(info.sigma_min) &&
              !std::isnan(info.condition) && info.rank >= 0 && info.rank <= 6;
    if (!all_finite(a)) ok = ok && info.status == Status::non_finite_input && x.isZero(0);
    if (info.status == Status::ok && info.damping == 0 && all_finite(a)) {  // A A⁺ A = A
      const double m = a.cwiseAbs().maxCoeff();
      const Eigen::Matrix<double, 8, 6> an = a / m, xn = x.transpose() * m;
      ok = ok && ((an * xn.transpose() * an) - an).norm() <= 1e-6 * (1 + info.condition * 1e-6);
    }
    if (!ok && ++*violations <= 3)
      ADD_FAILURE() << "seed " << seed << " step " << k << " kind " << kind << " "
                    << to_string(info.status) << " rank " << info.rank << " cond " << info.condition
                    << " smax " << info.sigma_max << " damping " << info.damping << "\nA\n"
                    << a << "\nX\n"
                    << x;
  }
}

TEST(HostileProperty, PseudoInversesUnderRandomMatrices) {
  long tried = 0, violations = 0;
  pinv_property(pinv::Svd(), 15203, &tried, &violations);
  pinv_property(pinv::DampedLeastSquares(1e-2, 2e-2), 15204, &tried, &violations);
  pinv_property(pinv::NormalEquations(), 15205, &tried, &violations);
  pinv_property(pinv::Guarded(), 15206, &tried, &violations);
  EXPECT_EQ(tried, 100000);
  EXPECT_EQ(violations, 0);
}

}  // namespace
