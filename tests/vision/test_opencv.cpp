// The optional OpenCV component (vision/opencv.hpp), built where OpenCV is installed:
// a cv::Mat is viewed without a copy (also a sub-matrix, through its step); anti-aliased discs
// drawn by OpenCV's own cv::circle at sub-pixel centres are found at their centres; PNG and
// JPEG files written by PIL (tests/vision/pil_images.py) are read with PIL's values.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgproc.hpp>
#include <random>

#include "parallax/vision/markers.hpp"
#include "parallax/vision/opencv.hpp"

namespace {

using namespace parallax;
using namespace parallax::vision;

TEST(OpenCvView, IsZeroCopyAndFollowsTheStepOfASubMatrix) {
  cv::Mat m(50, 60, CV_8UC3, cv::Scalar(10, 20, 30));
  const ImageView v = view_of(m);
  EXPECT_EQ(v.data, m.data);
  EXPECT_EQ(v.width, 60);
  EXPECT_EQ(v.height, 50);
  EXPECT_EQ(v.stride, static_cast<std::ptrdiff_t>(m.step[0]));
  EXPECT_EQ(v.format, PixelFormat::bgr8);
  EXPECT_EQ(v.check(), Status::ok);
  const cv::Mat roi = m(cv::Rect(5, 7, 20, 10));
  const ImageView r = view_of(roi);
  EXPECT_EQ(r.data, roi.data);
  EXPECT_EQ(r.stride, static_cast<std::ptrdiff_t>(m.step[0]));  // the parent's rows
  EXPECT_EQ(r.width, 20);
  EXPECT_EQ(view_of(cv::Mat(5, 5, CV_8UC1)).format, PixelFormat::gray8);
  EXPECT_EQ(view_of(cv::Mat(5, 5, CV_32FC3)).check(), Status::invalid_argument);
  EXPECT_EQ(view_of(cv::Mat()).check(), Status::invalid_argument);
}

TEST(OpenCvView, DiscsDrawnByOpenCvAreFoundAtTheirCentres) {
  std::mt19937_64 gen(21);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  const cv::Scalar bgr[4] = {{0, 0, 255}, {0, 255, 0}, {255, 0, 0}, {0, 255, 255}};
  MarkerDetector det(240, 200, default_markers());
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    cv::Mat m(200, 240, CV_8UC3, cv::Scalar(115, 115, 115));
    double cu[4], cv_[4];
    for (int i = 0; i < 4; ++i) {
      cu[i] = 50 + 110 * (i % 2) + jitter(gen);
      cv_[i] = 50 + 100 * (i / 2) + jitter(gen);
      // 8 fractional bits of sub-pixel position and radius, anti-aliased.
      cv::circle(m,
                 cv::Point(static_cast<int>(std::lround(cu[i] * 256)),
                           static_cast<int>(std::lround(cv_[i] * 256))),
                 static_cast<int>(std::lround((8 + trial % 6) * 256)), bgr[i], cv::FILLED,
                 cv::LINE_AA, 8);
    }
    ASSERT_EQ(det.detect(view_of(m)), Status::ok);
    for (int i = 0; i < 4; ++i) {
      const Blob& b = det.blobs()[static_cast<std::size_t>(i)];
      ASSERT_TRUE(b.found) << i;
      worst = std::max(worst, std::hypot(b.u_weighted - cu[i], b.v_weighted - cv_[i]));
    }
  }
  RecordProperty("worst_px", std::to_string(worst));
  EXPECT_LT(worst, 0.1);
}

const std::string kDir = PARALLAX_PIL_DIR;

TEST(OpenCvFiles, PngAndJpegWrittenByPilAreRead) {
  if (!std::ifstream(kDir + "/pattern.png").good()) GTEST_SKIP() << "no PIL images in " << kDir;
  const Image png = read_image(kDir + "/pattern.png");
  const Image ppm = read_pnm(kDir + "/pattern.ppm");
  ASSERT_EQ(png.format, PixelFormat::rgb8);
  EXPECT_EQ(png.pixels, ppm.pixels);  // lossless: PIL's values exactly
  const Image jpg = read_image(kDir + "/markers.jpg");
  const Image ref = read_pnm(kDir + "/markers.ppm");
  MarkerDetector a(jpg.width, jpg.height, default_markers()),
      b(ref.width, ref.height, default_markers());
  ASSERT_EQ(a.detect(jpg.view()), Status::ok);
  ASSERT_EQ(b.detect(ref.view()), Status::ok);
  for (std::size_t i = 0; i < 4; ++i) {
    ASSERT_TRUE(a.blobs()[i].found) << i;
    EXPECT_LT(std::hypot(a.blobs()[i].u_weighted - b.blobs()[i].u,
                         a.blobs()[i].v_weighted - b.blobs()[i].v),
              0.25)
        << i;
  }
}

TEST(OpenCvFiles, RoundTripAndErrorsNameTheFile) {
  Image img(9, 4, PixelFormat::rgb8);
  for (std::size_t i = 0; i < img.pixels.size(); ++i)
    img.pixels[i] = static_cast<std::uint8_t>(i * 7);
  const std::string path = ::testing::TempDir() + "parallax_cv.png";
  write_image(path, img.view());
  EXPECT_EQ(read_image(path).pixels, img.pixels);
  try {
    (void)read_image("/nonexistent/a.png");
    ADD_FAILURE() << "read a missing file";
  } catch (const ImageFileError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/a.png"), std::string::npos);
  }
  EXPECT_THROW(write_image(::testing::TempDir() + "x.unknown_ext", img.view()), ImageFileError);
  EXPECT_THROW(write_image(path, Image().view()), ImageFileError);
}

}  // namespace
