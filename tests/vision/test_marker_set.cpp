// Detected markers → servo features (vision/marker_set.hpp): the centroids go
// through the camera model to the same normalized features a projection gives, a marker not
// found flags its point, and a stereo pair whose rays do not meet (markers swapped between the
// images, another object of the colour) is refused by the rig check while the others are used.
#include <gtest/gtest.h>

#include "parallax/depth/marker_pairs.hpp"
#include "parallax/vision/marker_set.hpp"

namespace {

using namespace parallax;
using namespace parallax::vision;

/// Blobs at the projections of `pts` (in the camera frame of `cam` placed at `c_T_s`).
std::vector<Blob> blobs_of(const PinholeCamera<double>& cam, const Pose<double>& c_T_s,
                           const Eigen::Matrix<double, 3, 4>& pts) {
  std::vector<Blob> b(4);
  for (int i = 0; i < 4; ++i) {
    const Projection<double> p = cam.project(c_T_s * Vec3<double>(pts.col(i)));
    b[static_cast<std::size_t>(i)].found = p.status == Status::ok;
    b[static_cast<std::size_t>(i)].u_weighted = b[static_cast<std::size_t>(i)].u = p.uv.x();
    b[static_cast<std::size_t>(i)].v_weighted = b[static_cast<std::size_t>(i)].v = p.uv.y();
  }
  return b;
}

Eigen::Matrix<double, 3, 4> target() {
  Eigen::Matrix<double, 3, 4> p;  // a 5 cm square 0.2 m ahead, points at different heights
  p << -0.025, 0.025, -0.02, 0.03, -0.025, -0.02, 0.025, 0.03, 0.2, 0.21, 0.2, 0.19;
  return p;
}

TEST(MarkerSet, MonoFeaturesAreTheCameraModelsAndAMissingMarkerIsFlagged) {
  const PinholeCamera<double> cam = PinholeCamera<double>::thesis_simulation();
  std::vector<Blob> b = blobs_of(cam, Pose<double>::Identity(), target());
  Eigen::Matrix<double, 8, 1> s;
  std::array<bool, 4> valid{};
  ASSERT_EQ(mono_marker_features<4>(b, cam, s, valid), Status::ok);
  for (int i = 0; i < 4; ++i) {
    const Vec3<double> p = target().col(i);
    EXPECT_NEAR(s(2 * i), p.x() / p.z(), 1e-12);
    EXPECT_NEAR(s(2 * i + 1), p.y() / p.z(), 1e-12);
    EXPECT_TRUE(valid[static_cast<std::size_t>(i)]);
  }
  b[2] = Blob();  // not found
  EXPECT_EQ(mono_marker_features<4>(b, cam, s, valid), Status::stale_input);
  EXPECT_FALSE(valid[2]);
  EXPECT_TRUE(valid[0] && valid[1] && valid[3]);
  EXPECT_TRUE(s.allFinite());
}

TEST(MarkerSet, StereoPairsAreCheckedAgainstTheRig) {
  const PinholeCamera<double> cam = PinholeCamera<double>::thesis_simulation();
  const StereoRig<double> rig = StereoRig<double>::verged(0.11, 30 * M_PI / 180);
  const std::vector<Blob> l = blobs_of(cam, rig.left_T_sensor, target());
  std::vector<Blob> r = blobs_of(cam, rig.right_T_sensor, target());
  Eigen::Matrix<double, 16, 1> s, truth;
  std::array<bool, 8> valid{};
  depth::PairStatus<4> pairs{};
  ASSERT_EQ(rig.project(target(), truth), Status::ok);
  ASSERT_EQ(depth::stereo_marker_features<4>(l, r, cam, cam, rig, s, valid, pairs), Status::ok);
  EXPECT_LT((s - truth).cwiseAbs().maxCoeff(), 1e-12);
  for (bool v : valid) EXPECT_TRUE(v);
  // Markers 0 and 3 swapped in the right image: neither pair meets; 1 and 2 are still used.
  std::swap(r[0], r[3]);
  EXPECT_NE(depth::stereo_marker_features<4>(l, r, cam, cam, rig, s, valid, pairs), Status::ok);
  for (int i : {0, 3}) {
    EXPECT_NE(pairs[static_cast<std::size_t>(i)], Status::ok) << i;
    EXPECT_FALSE(valid[static_cast<std::size_t>(2 * i)] ||
                 valid[static_cast<std::size_t>(2 * i + 1)])
        << i;
    EXPECT_EQ(s.segment<4>(4 * i), Eigen::Vector4d::Zero());
  }
  for (int i : {1, 2}) {
    EXPECT_EQ(pairs[static_cast<std::size_t>(i)], Status::ok) << i;
    EXPECT_LT((s.segment<4>(4 * i) - truth.segment<4>(4 * i)).cwiseAbs().maxCoeff(), 1e-12);
  }
  // A right marker off the epipolar line (another object of its colour): 60 px is beyond the
  // default max_residual 0.05 (the servo's: ≈ 40 px at f = 800 px); 4 px is within it, and
  // beyond a tighter 0.002 (≈ 1.6 px).
  std::swap(r[0], r[3]);
  r[1].v_weighted += 60;
  EXPECT_EQ(depth::stereo_marker_features<4>(l, r, cam, cam, rig, s, valid, pairs),
            Status::outlier);
  EXPECT_EQ(pairs[1], Status::outlier);
  EXPECT_EQ(pairs[0], Status::ok);
  r[1].v_weighted -= 56;
  EXPECT_EQ(depth::stereo_marker_features<4>(l, r, cam, cam, rig, s, valid, pairs), Status::ok);
  EXPECT_EQ(depth::stereo_marker_features<4>(l, r, cam, cam, rig, s, valid, pairs, 0.002),
            Status::outlier);
  EXPECT_EQ(pairs[1], Status::outlier);
  // Not found on one side.
  r[1] = Blob();
  EXPECT_EQ(depth::stereo_marker_features<4>(l, r, cam, cam, rig, s, valid, pairs),
            Status::stale_input);
  EXPECT_EQ(pairs[1], Status::stale_input);
  EXPECT_FALSE(valid[2] || valid[3]);
  EXPECT_TRUE(s.allFinite());
}

}  // namespace
