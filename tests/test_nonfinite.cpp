// Property test: inputs drawn from a pool that mixes ordinary values with NaN, ±inf, zero,
// negative and huge ones never make any geometry function return a non-finite number.
#include <gtest/gtest.h>

#include <limits>

#include "parallax/parallax.hpp"
#include "test_util.hpp"

namespace {

template <class S>
S nasty() {
  const S pool[] = {std::numeric_limits<S>::quiet_NaN(),
                    std::numeric_limits<S>::infinity(),
                    -std::numeric_limits<S>::infinity(),
                    S(0),
                    -S(0),
                    S(-1),
                    S(1e30),
                    S(-1e30),
                    std::numeric_limits<S>::denorm_min(),
                    std::numeric_limits<S>::max(),
                    S(1e-30)};
  const int pick = static_cast<int>(ptest::uniform(0, 22));
  if (pick < 11) return pool[pick];
  return static_cast<S>(ptest::uniform(-2, 2));  // half ordinary values
}

template <class S>
class NeverNonFinite : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(NeverNonFinite, Scalars);

TYPED_TEST(NeverNonFinite, AnyGeometryCall) {
  using S = TypeParam;
  using namespace parallax;
  const StereoRig<S> rigs[] = {StereoRig<S>::parallel(S(0.08)),
                               StereoRig<S>::verged(S(0.11), S(0.5))};
  const PinholeCamera<S> cam = PinholeCamera<S>::logitech_c270();
  const pinv::Svd svd;
  const pinv::DampedLeastSquares dls(0.05, 0.01);
  const pinv::NormalEquations ne;
  const pinv::Guarded guarded;
  for (int i = 0; i < 100000; ++i) {
    const StereoRig<S>& rig = rigs[i % 2];
    const Vec3<S> p(nasty<S>(), nasty<S>(), nasty<S>());
    const Vec2<S> a(nasty<S>(), nasty<S>()), b(nasty<S>(), nasty<S>());
    ASSERT_TRUE(point_interaction(a.x(), a.y(), p.z()).allFinite());
    ASSERT_TRUE(stereo_point_interaction(rig, p).allFinite());
    ASSERT_TRUE(parallel_stereo_interaction(a.x(), b.x(), a.y(), p.x()).allFinite());
    const auto t = triangulate(rig, a, b);
    ASSERT_TRUE(t.point.allFinite());
    ASSERT_EQ(t.valid, t.status == Status::ok);
    ASSERT_TRUE(triangulation_covariance(rig, cam, cam, a, b, S(0.5)).covariance.allFinite());
    ASSERT_TRUE(triangulate_disparity(a, b, p.x()).point.allFinite());
    ASSERT_TRUE(triangulate_verged_closed_form(a, b, p.y()).result.point.allFinite());
    ASSERT_TRUE(cam.project(p).uv.allFinite());
    Vec2<S> xy;
    (void)cam.to_normalized(a, xy);
    ASSERT_TRUE(xy.allFinite());
    Vec4<S> s;
    (void)rig.project(p, s);
    ASSERT_TRUE(s.allFinite());
    Status st;
    ASSERT_TRUE(is_finite(disparity_depth(a.x(), b.x(), p.x(), p.y(), &st)));
    if (i % 10 == 0) {
      Eigen::Matrix<S, 8, 6> m;
      for (int r = 0; r < 8; ++r)
        for (int c = 0; c < 6; ++c)
          m(r, c) = (r + c + i) % 7 == 0 ? nasty<S>() : static_cast<S>(ptest::uniform(-1, 1));
      Eigen::Matrix<S, 6, 8> pm;
      (void)svd.compute(m, pm);
      ASSERT_TRUE(pm.allFinite());
      (void)dls.compute(m, pm);
      ASSERT_TRUE(pm.allFinite());
      (void)ne.compute(m, pm);
      ASSERT_TRUE(pm.allFinite());
      (void)guarded.compute(m, pm);
      ASSERT_TRUE(pm.allFinite());
      // Without the nasty entries too, scaled over 60 decades: the fast path's finiteness
      // argument (no check of its output) must hold at every magnitude.
      const S scale = static_cast<S>(std::pow(10.0, ptest::uniform(-30, 30)));
      Eigen::Matrix<S, 16, 6> big;
      for (int r = 0; r < 16; ++r)
        for (int c = 0; c < 6; ++c) big(r, c) = scale * static_cast<S>(ptest::uniform(-1, 1));
      Eigen::Matrix<S, 6, 16> pb;
      (void)guarded.compute(big, pb);
      ASSERT_TRUE(pb.allFinite()) << "scale " << scale;
    }
  }
}

}  // namespace
