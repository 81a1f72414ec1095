// OpenCV's distortion models against OpenCV itself: the pixels cv2.projectPoints and
// cv2.fisheye.projectPoints computed, and the normalized points cv2.undistortPointsIter and
// cv2.fisheye.undistortPoints gave back, for the 4-, 5-, 8-, 12- and 14-coefficient vectors
// and the fisheye model (written by the fixture tests/camera/opencv_distortion.py).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "parallax/camera/pinhole.hpp"

namespace {

using namespace parallax;

struct Point {
  Vec3<double> p;
  Vec2<double> uv, xy;
};
struct Case {
  std::string name, model;
  PinholeCamera<double> camera;
  std::vector<Point> points;
};

std::vector<Case> read_cases() {
  std::vector<Case> cases;
  std::ifstream in(std::string(PARALLAX_OPENCV_DISTORTION_DIR) + "/opencv_distortion.txt");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string kind;
    s >> kind;
    if (kind == "case") {
      Case c;
      int n = 0;
      s >> c.name >> c.model >> c.camera.fx >> c.camera.fy >> c.camera.cx >> c.camera.cy >> n;
      std::vector<double> k(static_cast<std::size_t>(n));
      for (double& v : k) s >> v;
      if (c.model == "fisheye") {
        Equidistant<double> f;
        f.k1 = k.at(0);
        f.k2 = k.at(1);
        f.k3 = k.at(2);
        f.k4 = k.at(3);
        c.camera.fisheye = f;
      } else {
        c.camera.distortion = BrownConrady<double>::from_opencv(k.data(), n);
      }
      c.camera.width = 640;
      c.camera.height = 480;
      cases.push_back(c);
    } else if (kind == "point" && !cases.empty()) {
      Point p;
      s >> p.p.x() >> p.p.y() >> p.p.z() >> p.uv.x() >> p.uv.y() >> p.xy.x() >> p.xy.y();
      cases.back().points.push_back(p);
    }
  }
  return cases;
}

TEST(OpenCvDistortion, ProjectionAndUndistortionEqualOpenCvsToANanopixel) {
  const std::vector<Case> cases = read_cases();
  if (cases.empty()) GTEST_SKIP() << "opencv_distortion.txt not written (python3-opencv missing?)";
  ASSERT_EQ(cases.size(), 7u);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ASSERT_NO_THROW(c.camera.validate());
    ASSERT_EQ(c.points.size(), 130u);
    double worst_projection = 0, worst_undistortion = 0, worst_truth = 0;
    for (const Point& p : c.points) {
      const Projection<double> pr = c.camera.project(p.p);
      ASSERT_TRUE(pr.status == Status::ok || pr.status == Status::outside_image);
      worst_projection = std::max(worst_projection, (pr.uv - p.uv).cwiseAbs().maxCoeff());
      Vec2<double> xy;
      ASSERT_EQ(c.camera.to_normalized(p.uv, xy), Status::ok);
      // In pixels: the normalized difference times the focal length.
      worst_undistortion = std::max(worst_undistortion, c.camera.fx * (xy - p.xy).norm());
      worst_truth = std::max(worst_truth, c.camera.fx * (xy - p.p.head<2>() / p.p.z()).norm());
    }
    std::printf("%-16s worst |uv - OpenCV| %.2e px, undistortion %.2e px, truth %.2e px\n",
                c.name.c_str(), worst_projection, worst_undistortion, worst_truth);
    EXPECT_LT(worst_projection, 1e-9) << "px against cv2.projectPoints";
    EXPECT_LT(worst_undistortion, 1e-9) << "px against OpenCV's undistortion";
    EXPECT_LT(worst_truth, 1e-9) << "px against the point that was projected";
  }
}

}  // namespace
