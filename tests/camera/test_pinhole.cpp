#include "parallax/camera/pinhole.hpp"
#include "test_util.hpp"

namespace {

using parallax::PinholeCamera;
using parallax::Status;
using parallax::Vec2;
using parallax::Vec3;

template <class S>
class Pinhole : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(Pinhole, Scalars);

TYPED_TEST(Pinhole, ProjectIsFxXOverZPlusCx) {
  using S = TypeParam;
  const auto cam = PinholeCamera<S>::thesis_simulation();
  const Vec3<S> p(S(0.1), S(-0.05), S(0.5));
  const parallax::Projection<S> pr = cam.project(p);
  ASSERT_EQ(pr.status, Status::ok);
  // u = 800 · 0.2 + 512 = 672, v = 800 · (−0.1) + 512 = 432.
  EXPECT_NEAR(pr.uv.x(), S(672), S(1e-4));
  EXPECT_NEAR(pr.uv.y(), S(432), S(1e-4));
  EXPECT_NEAR(pr.xy.x(), S(0.2), S(1e-6));
}

TYPED_TEST(Pinhole, NormalizedAndPixelAreInverse) {
  using S = TypeParam;
  const S tol = std::is_same_v<S, double> ? S(1e-9) : S(2e-3);  // [px]; float: ε · 320 px · κ
  for (const auto& cam :
       {PinholeCamera<S>::thesis_simulation(), PinholeCamera<S>::logitech_c270()}) {
    for (int i = 0; i < 500; ++i) {
      const Vec2<S> uv(static_cast<S>(ptest::uniform(0, cam.width)),
                       static_cast<S>(ptest::uniform(0, cam.height)));
      Vec2<S> xy;
      ASSERT_EQ(cam.to_normalized(uv, xy), Status::ok);
      EXPECT_LT((cam.to_pixel(xy) - uv).norm(), tol);
      EXPECT_LT((cam.to_normalized(uv) - xy).norm(), S(1e-12) + tol / S(100));
    }
  }
}

TYPED_TEST(Pinhole, BehindCameraAndOutsideImageAreReported) {
  using S = TypeParam;
  const auto cam = PinholeCamera<S>::thesis_simulation();
  EXPECT_EQ(cam.project(Vec3<S>(0, 0, -1)).status, Status::behind_camera);
  EXPECT_EQ(cam.project(Vec3<S>(0, 0, 0)).status, Status::behind_camera);
  EXPECT_TRUE(cam.project(Vec3<S>(0, 0, -1)).uv.isZero());
  const auto out = cam.project(Vec3<S>(S(1), 0, S(1)));  // u = 1312 > 1024
  EXPECT_EQ(out.status, Status::outside_image);
  EXPECT_NEAR(out.uv.x(), S(1312), S(1e-3));
  EXPECT_EQ(cam.project(Vec3<S>(std::numeric_limits<S>::quiet_NaN(), 0, 1)).status,
            Status::non_finite_input);
  EXPECT_EQ(cam.project(Vec3<S>(0, std::numeric_limits<S>::infinity(), 1)).status,
            Status::non_finite_input);
  Vec2<S> xy;
  EXPECT_EQ(cam.to_normalized(Vec2<S>(std::numeric_limits<S>::quiet_NaN(), 1), xy),
            Status::non_finite_input);
  EXPECT_TRUE(xy.isZero());
}

TEST(Pinhole, PresetsAreAsDocumented) {
  const auto sim = PinholeCamera<double>::thesis_simulation();
  EXPECT_EQ(sim.width, 1024);
  EXPECT_EQ(sim.height, 1024);
  EXPECT_EQ(sim.fx, 800.0);
  EXPECT_EQ(sim.cx, 512.0);
  EXPECT_FALSE(sim.distortion.has_value());
  // The thesis's §4.2.1 initial features are the corners of a square centred near (512, 512).
  EXPECT_NEAR((382 + 641) / 2.0, sim.cx, 1.0);
  EXPECT_NEAR((382 + 642) / 2.0, sim.cy, 1.0);
  const auto c270 = PinholeCamera<double>::logitech_c270();  // thesis Table 5.1
  EXPECT_EQ(c270.fx, 408.93022);
  EXPECT_EQ(c270.fy, 408.45085);
  EXPECT_EQ(c270.cx, 162.62803);
  EXPECT_EQ(c270.cy, 118.94100);
  ASSERT_TRUE(c270.distortion.has_value());
  EXPECT_EQ(c270.distortion->k1, -0.01386);
  EXPECT_EQ(c270.distortion->k2, 0.17520);
  EXPECT_EQ(c270.distortion->p1, -0.00125);
  EXPECT_EQ(c270.distortion->p2, -0.00132);
  EXPECT_EQ(c270.distortion->k3, 0.0);
  EXPECT_EQ(c270.width, 320);
  EXPECT_EQ(c270.height, 240);
  EXPECT_NO_THROW(sim.validate());
  EXPECT_NO_THROW(c270.validate());
}

TEST(Pinhole, ValidateNamesTheBadParameter) {
  auto cam = PinholeCamera<double>::thesis_simulation();
  cam.fx = 0;
  try {
    cam.validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fx"), std::string::npos);
  }
  cam = PinholeCamera<double>::thesis_simulation();
  cam.cy = std::nan("");
  EXPECT_THROW(cam.validate(), std::invalid_argument);
  cam = PinholeCamera<double>::logitech_c270();
  cam.distortion->k2 = INFINITY;
  EXPECT_THROW(cam.validate(), std::invalid_argument);
}

}  // namespace
