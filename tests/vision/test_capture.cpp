// Recorded video and live cameras through cv::VideoCapture (the OpenCV component): a
// Motion-JPEG AVI written by cv2.VideoWriter (tests/vision/recordings.py) read back with its
// timestamp file and without, a cut file, missing and wrong sources, and a PNG sequence.
#include <glob.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "parallax/vision/opencv_capture.hpp"
#include "vision/recordings.hpp"

namespace {

using namespace parallax::vision;

const std::string& kDir = ptest::kRecordings;
constexpr long long kT0 = 1'403'636'579'763'555'584LL;
constexpr long long kPeriod = 33'333'333;

// The mean of each channel of a frame.
std::array<double, 3> mean_rgb(const Image& img) {
  std::array<double, 3> m{0, 0, 0};
  for (std::size_t i = 0; i < img.pixels.size(); ++i) m[i % 3] += img.pixels[i];
  for (double& x : m) x /= static_cast<double>(img.pixels.size() / 3);
  return m;
}

// Frame k is filled with (10 k, 255 − 10 k, 100); Motion-JPEG moves a flat colour by a few
// levels (chroma subsampling and quantization): within 6.
void expect_colour(const Image& img, long k) {
  ASSERT_EQ(img.width, 64);
  ASSERT_EQ(img.height, 48);
  const std::array<double, 3> m = mean_rgb(img);
  EXPECT_NEAR(m[0], 10.0 * static_cast<double>(k), 6) << "frame " << k;
  EXPECT_NEAR(m[1], 255.0 - 10.0 * static_cast<double>(k), 6) << "frame " << k;
  EXPECT_NEAR(m[2], 100.0, 6) << "frame " << k;
}

TEST(VideoSource, ReadsAVideoFileWithItsTimestampFile) {
  REQUIRE_RECORDINGS();
  auto s = VideoSource::file(kDir + "/video/left.avi", kDir + "/video/left_times.csv");
  EXPECT_EQ(s->name(), "video:" + kDir + "/video/left.avi");
  EXPECT_EQ(s->granted().width, 64);
  EXPECT_EQ(s->granted().height, 48);
  EXPECT_NEAR(s->granted().fps, 30.0, 1e-6);
  EXPECT_EQ(s->granted().fourcc, "MJPG");
  Frame f;
  for (long k = 0; k < 12; ++k) {
    ASSERT_EQ(s->next(f), SourceStatus::ok) << s->error();
    EXPECT_EQ(f.index, k);
    EXPECT_EQ(f.capture_ns, kT0 + k * kPeriod);
    expect_colour(f.image, k);
  }
  EXPECT_EQ(s->next(f), SourceStatus::end_of_stream);
}

// Without a timestamp file, the video's own frame times: k / 30 s.
TEST(VideoSource, WithoutATimestampFileTakesTheVideosFrameTimes) {
  REQUIRE_RECORDINGS();
  auto s = VideoSource::file(kDir + "/video/left.avi");
  Frame f;
  long n = 0;
  while (s->next(f) == SourceStatus::ok) {
    EXPECT_NEAR(static_cast<double>(f.capture_ns), static_cast<double>(n) * 1e9 / 30, 1e3);
    expect_colour(f.image, n);
    ++n;
  }
  EXPECT_EQ(n, 12);
  EXPECT_EQ(s->next(f), SourceStatus::end_of_stream);
}

// The file cut short: with its timestamp file, the missing frames are a failure that names
// the source; without it, the video simply ends early.
TEST(VideoSource, ACutVideoIsAFailureAgainstItsTimestampFile) {
  REQUIRE_RECORDINGS();
  auto s = VideoSource::file(kDir + "/video/truncated.avi", kDir + "/video/left_times.csv");
  Frame f;
  long n = 0;
  SourceStatus st;
  while ((st = s->next(f)) == SourceStatus::ok) ++n;
  EXPECT_LT(n, 12);
  EXPECT_EQ(st, SourceStatus::failed);
  EXPECT_NE(s->error().find("video:" + kDir + "/video/truncated.avi: the video ends at frame"),
            std::string::npos)
      << s->error();
  auto plain = VideoSource::file(kDir + "/video/truncated.avi");
  long m = 0;
  while ((st = plain->next(f)) == SourceStatus::ok) ++m;
  EXPECT_EQ(m, n);
  EXPECT_EQ(st, SourceStatus::end_of_stream);
}

void expect_source_error(const std::function<void()>& open, const std::string& says) {
  try {
    open();
    ADD_FAILURE() << "opened; expected: " << says;
  } catch (const SourceError& e) {
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
  }
}

TEST(VideoSource, MissingAndWrongSourcesAreRefusedNamingThem) {
  expect_source_error([] { VideoSource::file("/nonexistent/left.avi"); },
                      "video:/nonexistent/left.avi: the file does not exist");
  const std::string text = ::testing::TempDir() + "parallax_not_a_video.avi";
  std::ofstream(text) << "not a video";
  expect_source_error([&] { VideoSource::file(text); },
                      "video:" + text + ": cannot be opened as a video");
  expect_source_error([] { VideoSource::device("/dev/parallax_no_such_camera"); },
                      "v4l2:/dev/parallax_no_such_camera: the device does not exist");
  expect_source_error([] { VideoSource::device("/dev/null"); }, "v4l2:/dev/null: cannot be opened");
  if (ptest::have_recordings()) {
    const std::string bad = ::testing::TempDir() + "parallax_bad_times.csv";
    std::ofstream(bad) << "#timestamp [ns]\n100\n50\n";
    expect_source_error([&] { VideoSource::file(kDir + "/video/left.avi", bad); },
                        bad + " line 3: the time goes back");
    std::ofstream(bad) << "100\n";
    expect_source_error([&] { VideoSource::file(kDir + "/video/left.avi", bad); },
                        bad + " line 1: no '#timestamp [ns]' header");
  }
}

// A live device, where the machine has one (a USB camera or a v4l2loopback device fed by
// something); skipped with a message otherwise.
TEST(VideoSource, ALiveDeviceDeliversTimestampedFrames) {
  glob_t g{};
  const bool any = ::glob("/dev/video*", 0, nullptr, &g) == 0 && g.gl_pathc > 0;
  const std::string dev = any ? g.gl_pathv[0] : "";
  globfree(&g);
  if (!any) GTEST_SKIP() << "no /dev/video* on this machine (no camera, no v4l2loopback)";
  std::unique_ptr<VideoSource> s;
  try {
    s = VideoSource::device(dev);
  } catch (const SourceError& e) {
    GTEST_SKIP() << dev << " cannot be opened here: " << e.what();
  }
  Frame f;
  const SourceStatus st = s->next(f);
  if (st != SourceStatus::ok) GTEST_SKIP() << dev << " delivers no frame: " << s->error();
  EXPECT_GT(f.image.width, 0);
  EXPECT_GT(f.capture_ns, 0);
}

TEST(ImageSequence, ReadsAPngRecordingThroughOpenCv) {
  REQUIRE_RECORDINGS();
  ImageSequence s(kDir + "/stereo_png/cam0", read_image);
  Frame f;
  for (long k = 0; k < 12; ++k) {
    ASSERT_EQ(s.next(f), SourceStatus::ok) << s.error();
    EXPECT_EQ(f.capture_ns, kT0 + k * kPeriod);
    ASSERT_EQ(f.image.pixels.size(), 64u * 48u * 3u);
    EXPECT_EQ(f.image.pixels[0], 10 * k);  // PNG is lossless
    EXPECT_EQ(f.image.pixels[1], 255 - 10 * k);
    EXPECT_EQ(f.image.pixels[2], 100);
  }
  EXPECT_EQ(s.next(f), SourceStatus::end_of_stream);
}

}  // namespace
