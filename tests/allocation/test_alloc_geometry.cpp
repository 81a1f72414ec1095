// No heap allocation: pixels to features, geometry, interaction, triangulation, pseudo-inverses.
#include <gtest/gtest.h>

#include "allocation/counter.hpp"
#include "parallax/parallax.hpp"

namespace {

using ptest_alloc::allocations_in;
template <class S>
class NoAllocationGeometry : public ptest_alloc::NoAllocation<S> {};
TYPED_TEST_SUITE(NoAllocationGeometry, ptest_alloc::Scalars);

TYPED_TEST(NoAllocationGeometry, PixelsToFeatures) {
  using S = TypeParam;
  using namespace parallax;
  const auto cam = PinholeCamera<S>::thesis_simulation();
  PixelPoints<S, 4> l, r;
  l << S(100), S(200), S(300), S(400), S(110), S(120), S(130), S(140);
  r = l;
  r(0, 2) = std::numeric_limits<S>::quiet_NaN();  // a bad pixel takes the failure path too
  Eigen::Matrix<S, 8, 1> mono;
  Eigen::Matrix<S, 16, 1> stereo;
  std::array<bool, 4> mv{};
  std::array<bool, 8> sv{};
  const long n = allocations_in([&] {
    for (int k = 0; k < 1000; ++k) {
      (void)mono_features(cam, l, mono, mv);
      (void)stereo_features(cam, cam, l, r, stereo, sv);
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(mono.allFinite() && stereo.allFinite());
}

// OpenCV's full model (rational, thin prism, tilt) and the fisheye: projection and
// undistortion of every frame stay allocation-free.
TYPED_TEST(NoAllocationGeometry, FullDistortionAndFisheyeModels) {
  using S = TypeParam;
  using namespace parallax;
  const S c[14] = {S(-0.31), S(0.12),   S(0.001),   S(-0.0006), S(-0.02),  S(0.05),  S(0.01),
                   S(0.004), S(0.0021), S(-0.0004), S(-0.0017), S(0.0003), S(0.012), S(-0.008)};
  PinholeCamera<S> full = PinholeCamera<S>::thesis_simulation();
  full.distortion = BrownConrady<S>::from_opencv(c, 14);
  PinholeCamera<S> fish = PinholeCamera<S>::thesis_simulation();
  fish.fisheye = Equidistant<S>{S(0.031), S(-0.012), S(0.0043), S(-0.0011)};
  S sink = 0;
  const long n = allocations_in([&] {
    for (int k = 0; k < 1000; ++k) {
      const Vec3<S> p(S(0.001) * S(k % 100), S(-0.05), S(0.5));
      for (const PinholeCamera<S>* cam : {&full, &fish}) {
        const Projection<S> pr = cam->project(p);
        Vec2<S> xy;
        (void)cam->to_normalized(pr.uv, xy);
        sink += xy.x();
      }
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(std::isfinite(static_cast<double>(sink)));
}

TYPED_TEST(NoAllocationGeometry, GeometryInteractionTriangulationAndPinv) {
  using S = TypeParam;
  using namespace parallax;
  // Everything constructed before the check (construction may validate and throw).
  const StereoRig<S> rig = StereoRig<S>::verged(S(0.11), S(0.5));
  const PinholeCamera<S> cam = PinholeCamera<S>::logitech_c270();
  const pinv::Svd svd;
  const pinv::DampedLeastSquares dls(S(0.05), S(0.01));
  const pinv::NormalEquations ne;
  const pinv::Guarded guarded;  // the servo's default: both its fast path and its fallback run
  Points<S, 4> pts;
  pts << S(-0.05), S(0.05), S(0.05), S(-0.05), S(-0.05), S(-0.05), S(0.05), S(0.05), S(0.5), S(0.5),
      S(0.55), S(0.55);
  MonoFeatures<S, 4> mono;
  mono << S(0.1), S(0.1), S(-0.1), S(0.1), S(0.1), S(-0.1), S(-0.1), S(-0.1);
  Eigen::Matrix<S, 4, 1> depths = Eigen::Matrix<S, 4, 1>::Constant(S(1));
  Eigen::Matrix<S, 16, 6> l16;
  Eigen::Matrix<S, 6, 16> p16;
  Eigen::Matrix<S, 8, 6> l8;
  Eigen::Matrix<S, 6, 8> p8;
  S sink = S(0);

  const long n = allocations_in([&] {
    for (int rep = 0; rep < 3; ++rep) {
      sink += velocity_twist(rig.left_T_sensor)(0, 0);
      sink += twist_exp(Twist<S>(Twist<S>::Constant(S(0.1))), S(0.01)).translation().x();
      Vec4<S> s;
      (void)rig.project(Vec3<S>(pts.col(0)), s);
      Eigen::Matrix<S, 16, 1> s_all;
      (void)rig.project(pts, s_all);
      sink += s_all(0);
      sink += point_interaction(S(0.1), S(0.2), S(1))(0, 0);
      (void)point_interaction<S, 4>(mono, depths, l8);
      (void)stereo_point_interaction<S, 4>(rig, pts, l16);
      sink += stereo_point_interaction(rig, Vec3<S>(pts.col(1)))(0, 0);
      sink += parallel_stereo_interaction(S(0.2), S(0.1), S(0.05), S(0.08))(0, 0);
      const auto t = triangulate(rig, Vec2<S>(s.template head<2>()), Vec2<S>(s.template tail<2>()));
      sink += t.point.z();
      sink += triangulation_covariance(rig, cam, cam, Vec2<S>(s.template head<2>()),
                                       Vec2<S>(s.template tail<2>()), S(0.5))
                  .covariance(2, 2);
      sink +=
          triangulate_disparity(Vec2<S>(S(0.2), S(0)), Vec2<S>(S(0.1), S(0)), S(0.08)).point.z();
      sink += triangulate_verged_closed_form(Vec2<S>(s.template head<2>()),
                                             Vec2<S>(s.template tail<2>()), S(0.11))
                  .result.point.z();
      sink += cam.project(Vec3<S>(S(0.01), S(0.02), S(0.5))).uv.x();
      sink += cam.to_normalized(Vec2<S>(S(100), S(100))).x();
      sink += static_cast<S>(svd.compute(l16, p16).rank);
      sink += static_cast<S>(dls.compute(l16, p16).rank);
      sink += static_cast<S>(ne.compute(l16, p16).rank);
      sink += static_cast<S>(svd.compute(l8, p8).rank);
      sink += static_cast<S>(dls.compute(l8, p8).rank);
      sink += static_cast<S>(ne.compute(l8, p8).rank);
      sink += static_cast<S>(guarded.compute(l16, p16).rank);
      sink += static_cast<S>(guarded.compute(l8, p8).rank);
      sink += static_cast<S>(
          guarded.compute(Eigen::Matrix<S, 8, 6>(Eigen::Matrix<S, 8, 6>::Zero()), p8).rank);
      // The failure paths too.
      l16(0, 0) = std::numeric_limits<S>::quiet_NaN();
      sink += static_cast<S>(svd.compute(l16, p16).rank);
      sink += static_cast<S>(guarded.compute(l16, p16).rank);
      (void)stereo_point_interaction<S, 4>(rig, pts, l16);
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(std::isfinite(static_cast<double>(sink)));
}

}  // namespace
