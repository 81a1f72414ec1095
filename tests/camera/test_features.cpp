// camera/features.hpp: pixels → the servo's feature vector. The reference is X/Z, Y/Z of the
// 3-D points themselves, whose pixels come from PinholeCamera::project (with distortion).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "parallax/camera/features.hpp"
#include "parallax/camera/stereo_rig.hpp"

namespace {

using parallax::PinholeCamera;
using parallax::PixelPoints;
using parallax::Status;
using parallax::Vec3;

template <class S>
class Features : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(Features, Scalars);

template <class S>
PinholeCamera<S> distorted_camera() {
  PinholeCamera<S> cam;
  cam.fx = S(800);
  cam.fy = S(790);
  cam.cx = S(322);
  cam.cy = S(241);
  cam.width = 640;
  cam.height = 480;
  cam.distortion = parallax::BrownConrady<S>{S(-0.12), S(0.02), S(1e-3), S(-5e-4), S(0)};
  cam.validate();
  return cam;
}

template <class S>
Eigen::Matrix<S, 3, 4> points() {
  Eigen::Matrix<S, 3, 4> p;
  p << S(-0.05), S(0.04), S(0.06), S(-0.03),  //
      S(-0.04), S(-0.05), S(0.03), S(0.05),   //
      S(0.5), S(0.55), S(0.6), S(0.45);
  return p;
}

template <class S>
S tolerance() {
  return std::is_same_v<S, float> ? S(2e-5) : S(1e-9);
}

TYPED_TEST(Features, MonoFeaturesAreXOverZThroughTheDistortedCamera) {
  using S = TypeParam;
  const auto cam = distorted_camera<S>();
  const auto p = points<S>();
  PixelPoints<S, 4> uv;
  for (int i = 0; i < 4; ++i) {
    const auto pr = cam.project(Vec3<S>(p.col(i)));
    ASSERT_EQ(pr.status, Status::ok);
    uv.col(i) = pr.uv;
  }
  Eigen::Matrix<S, 8, 1> s;
  std::array<bool, 4> valid{};
  ASSERT_EQ(parallax::mono_features(cam, uv, s, valid), Status::ok);
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(valid[static_cast<std::size_t>(i)]);
    EXPECT_NEAR(s(2 * i), p(0, i) / p(2, i), tolerance<S>()) << i;
    EXPECT_NEAR(s(2 * i + 1), p(1, i) / p(2, i), tolerance<S>()) << i;
  }
}

TYPED_TEST(Features, StereoFeaturesFollowTheServosLayoutAndMask) {
  using S = TypeParam;
  const auto left = distorted_camera<S>();
  PinholeCamera<S> right = left;
  right.fx = S(805);  // a different camera: each side must use its own model
  right.cx = S(318);
  right.validate();
  const auto rig = parallax::StereoRig<S>::verged(S(0.11), S(0.3));
  const auto p = points<S>();
  PixelPoints<S, 4> l, r;
  Eigen::Matrix<S, 16, 1> want;
  for (int i = 0; i < 4; ++i) {
    const Vec3<S> pl = rig.left_T_sensor * Vec3<S>(p.col(i));
    const Vec3<S> pr = rig.right_T_sensor * Vec3<S>(p.col(i));
    l.col(i) = left.project(pl).uv;
    r.col(i) = right.project(pr).uv;
    want.template segment<4>(4 * i) << pl.x() / pl.z(), pl.y() / pl.z(), pr.x() / pr.z(),
        pr.y() / pr.z();
  }
  r(0, 1) = std::numeric_limits<S>::quiet_NaN();  // point 1, right image: lost
  Eigen::Matrix<S, 16, 1> s;
  std::array<bool, 8> valid{};
  EXPECT_EQ(parallax::stereo_features(left, right, l, r, s, valid), Status::non_finite_input);
  EXPECT_TRUE(s.allFinite());
  for (int i = 0; i < 8; ++i) EXPECT_EQ(valid[static_cast<std::size_t>(i)], i != 3) << i;
  for (int k = 0; k < 16; ++k) {
    if (k == 6 || k == 7) {
      EXPECT_EQ(s(k), S(0)) << "the lost image point is written as zero";
    } else {
      EXPECT_NEAR(s(k), want(k), tolerance<S>()) << k;
    }
  }
}

TYPED_TEST(Features, BadPixelsAreFlaggedNeverNonFinite) {
  using S = TypeParam;
  const auto cam = distorted_camera<S>();
  PixelPoints<S, 4> uv;
  uv << S(100), std::numeric_limits<S>::infinity(), S(300), S(1e30),  //
      S(120), S(200), std::numeric_limits<S>::quiet_NaN(), S(1e30);
  Eigen::Matrix<S, 8, 1> s;
  std::array<bool, 4> valid{};
  const Status st = parallax::mono_features(cam, uv, s, valid);
  EXPECT_EQ(st, Status::non_finite_input);  // the first failing point's reason
  EXPECT_TRUE(s.allFinite());
  EXPECT_TRUE(valid[0]);
  EXPECT_FALSE(valid[1]);
  EXPECT_FALSE(valid[2]);
  EXPECT_EQ(s(2), S(0));
  EXPECT_EQ(s(5), S(0));
  // 1e30 px is finite but far beyond the distortion model: refused (not_converged) or kept
  // finite; never a non-finite feature and never flagged valid with a non-finite value.
  EXPECT_TRUE(std::isfinite(s(6)) && std::isfinite(s(7)));
}

}  // namespace
