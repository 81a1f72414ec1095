// Image sequences in the EuRoC / ASL layout, written by OpenCV (tests/vision/recordings.py),
// read back frame by frame and paired by time; bad timestamp files refused with the file, the
// line and the reason.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "parallax/vision/frame_source.hpp"
#include "parallax/vision/stereo_pairing.hpp"
#include "vision/recordings.hpp"

namespace {

using namespace parallax::vision;

const std::string& kDir = ptest::kRecordings;

struct Expected {
  long k;
  long long left_ns, right_ns;
  int r, g, left_b, right_b;
};

std::vector<Expected> expected() {
  std::ifstream in(kDir + "/frames.csv");
  std::vector<Expected> e;
  std::string line;
  std::getline(in, line);
  Expected x{};
  while (std::getline(in, line))
    if (std::sscanf(line.c_str(), "%ld,%lld,%lld,%d,%d,%d,%d", &x.k, &x.left_ns, &x.right_ns, &x.r,
                    &x.g, &x.left_b, &x.right_b) == 7)
      e.push_back(x);
  return e;
}

// Every pixel of a frame is its colour (PPM: lossless).
void expect_filled(const Image& img, int r, int g, int b) {
  ASSERT_EQ(img.width, 64);
  ASSERT_EQ(img.height, 48);
  ASSERT_EQ(img.format, PixelFormat::rgb8);
  for (std::size_t i = 0; i < img.pixels.size(); i += 3) {
    ASSERT_EQ(img.pixels[i], r) << i;
    ASSERT_EQ(img.pixels[i + 1], g) << i;
    ASSERT_EQ(img.pixels[i + 2], b) << i;
  }
}

TEST(ImageSequence, ReadsTheFramesAndTimesOpenCvWrote) {
  REQUIRE_RECORDINGS();
  const std::vector<Expected> e = expected();
  ASSERT_EQ(e.size(), 12u);
  ImageSequence left(kDir + "/stereo/cam0");
  EXPECT_EQ(left.name(), "images:" + kDir + "/stereo/cam0");
  ASSERT_EQ(left.entries().size(), 12u);
  Frame f;
  for (const Expected& x : e) {
    ASSERT_EQ(left.next(f), SourceStatus::ok) << left.error();
    EXPECT_EQ(f.index, x.k);
    EXPECT_EQ(f.capture_ns, x.left_ns);
    expect_filled(f.image, x.r, x.g, x.left_b);
  }
  EXPECT_EQ(left.next(f), SourceStatus::end_of_stream);
  EXPECT_EQ(left.next(f), SourceStatus::end_of_stream);  // and stays so
}

// The recording's two cameras paired by time: the right camera's lost frame drops its left
// partner, every other pair is frame k with frame k, 7 ms apart, at the right frame's time.
TEST(ImageSequence, AStereoRecordingPairsByTime) {
  REQUIRE_RECORDINGS();
  const std::vector<Expected> e = expected();
  ImageSequence left(kDir + "/stereo/cam0"), right(kDir + "/stereo/cam1");
  StereoPairer<Frame> pairer = StereoPairer<Frame>::for_frame_rate(30);
  std::vector<StereoPair<Frame>> pairs;
  Frame fl, fr;
  bool more_l = left.next(fl) == SourceStatus::ok, more_r = right.next(fr) == SourceStatus::ok;
  while (more_l || more_r) {  // the frames in capture order, as they would arrive
    const bool take_left = !more_r || (more_l && fl.capture_ns <= fr.capture_ns);
    if (take_left) {
      const std::int64_t t = fl.capture_ns;
      pairer.push(Side::left, t, std::move(fl));
      more_l = left.next(fl) == SourceStatus::ok;
    } else {
      const std::int64_t t = fr.capture_ns;
      pairer.push(Side::right, t, std::move(fr));
      more_r = right.next(fr) == SourceStatus::ok;
    }
    StereoPair<Frame> p;
    while (pairer.pop(p)) pairs.push_back(std::move(p));
  }
  ASSERT_EQ(pairs.size(), 11u);
  EXPECT_EQ(pairer.stats().dropped_left, 1);
  EXPECT_EQ(pairer.stats().max_skew_ns, 7'000'000);
  for (const StereoPair<Frame>& p : pairs) {
    const Expected& x = e[static_cast<std::size_t>(p.left.index)];
    EXPECT_NE(x.right_ns, -1) << "frame " << x.k << " has no right image";
    EXPECT_EQ(p.left_ns, x.left_ns);
    EXPECT_EQ(p.right_ns, x.right_ns);
    EXPECT_EQ(p.capture_ns, x.right_ns);
    expect_filled(p.left.image, x.r, x.g, x.left_b);
    expect_filled(p.right.image, x.r, x.g, x.right_b);
  }
}

/// A frame source of this test only: `n` grey frames of 8 × 6 pixels whose value is the frame
/// number, `period` apart from `start` — a new source is one class, no edit elsewhere.
class CountingSource : public FrameSource {
 public:
  CountingSource(int n, std::int64_t start, std::int64_t period)
      : n_(n), start_(start), period_(period) {}
  SourceStatus next(Frame& out) override {
    if (k_ >= n_) return SourceStatus::end_of_stream;
    out.image = Image(8, 6, PixelFormat::gray8, static_cast<std::uint8_t>(k_));
    out.capture_ns = start_ + k_ * period_;
    out.index = k_++;
    return SourceStatus::ok;
  }
  const std::string& name() const noexcept override { return name_; }

 private:
  int n_, k_ = 0;
  std::int64_t start_, period_;
  std::string name_ = "counting";
};

// Two test-local sources through the same pairing as the library's: every frame pairs with
// the other camera's frame of the same number.
TEST(FrameSourceExtension, ATestLocalSourcePairsLikeTheLibrarys) {
  CountingSource left(20, 0, 33'333'333), right(20, 4'000'000, 33'333'333);
  std::vector<FrameSource*> cams{&left, &right};
  StereoPairer<Frame> pairer = StereoPairer<Frame>::for_frame_rate(30);
  Frame f[2];
  bool more[2] = {cams[0]->next(f[0]) == SourceStatus::ok, cams[1]->next(f[1]) == SourceStatus::ok};
  int pairs = 0;
  while (more[0] || more[1]) {
    const int k = !more[1] || (more[0] && f[0].capture_ns <= f[1].capture_ns) ? 0 : 1;
    const std::int64_t t = f[k].capture_ns;
    pairer.push(k == 0 ? Side::left : Side::right, t, std::move(f[k]));
    more[k] = cams[static_cast<std::size_t>(k)]->next(f[k]) == SourceStatus::ok;
    StereoPair<Frame> p;
    while (pairer.pop(p)) {
      EXPECT_EQ(p.left.image.pixels[0], p.right.image.pixels[0]);
      EXPECT_EQ(p.capture_ns, p.right_ns);
      ++pairs;
    }
  }
  EXPECT_EQ(pairs, 20);
}

// A scratch recording whose data.csv is `csv` and whose data/ holds `files` (empty PGMs).
std::string scratch(const std::string& name, const std::string& csv,
                    const std::vector<std::string>& files) {
  const std::string dir = ::testing::TempDir() + "parallax_seq_" + name;
  std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "/data'").c_str());
  std::ofstream(dir + "/data.csv") << csv;
  for (const std::string& f : files) std::ofstream(dir + "/data/" + f) << "P5\n1 1\n255\n" << '\0';
  return dir;
}

void expect_refused(const std::string& dir, const std::string& says) {
  try {
    ImageSequence s(dir);
    ADD_FAILURE() << "opened " << dir;
  } catch (const SourceError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(says), std::string::npos) << what;
    EXPECT_NE(what.find(dir), std::string::npos) << what;  // names the source
  }
}

TEST(ImageSequence, BadRecordingsAreRefusedWithFileLineAndReason) {
  const std::string h = "#timestamp [ns],filename\n";
  expect_refused(scratch("none", "", {}), "lists no frame");
  expect_refused(::testing::TempDir() + "parallax_seq_missing_dir", "no ");
  expect_refused(scratch("noheader", "10,a.pgm\n", {"a.pgm"}), "line 1: no '#timestamp");
  expect_refused(scratch("nocomma", h + "10 a.pgm\n", {"a.pgm"}), "line 2: expected");
  expect_refused(scratch("badtime", h + "1e9,a.pgm\n", {"a.pgm"}), "line 2: '1e9' is not");
  expect_refused(scratch("negative", h + "-5,a.pgm\n", {"a.pgm"}), "line 2: '-5' is not");
  expect_refused(scratch("back", h + "20,a.pgm\n10,b.pgm\n", {"a.pgm", "b.pgm"}),
                 "line 3: the time goes back");
  expect_refused(scratch("nofile", h + "10,a.pgm\n20,gone.pgm\n", {"a.pgm"}), "line 3: the image");
  expect_refused(scratch("twofiles", h + "10,a.pgm,b.pgm\n", {"a.pgm"}), "line 2: expected one");
  // Equal times and CRLF line ends are accepted.
  ImageSequence ok(scratch("crlf", h + "10,a.pgm\r\n10,b.pgm\r\n", {"a.pgm", "b.pgm"}));
  EXPECT_EQ(ok.entries().size(), 2u);
}

// A frame that is not an image fails with its source, its number and the reader's reason;
// the source then stays failed.
TEST(ImageSequence, ACorruptFrameFailsNamingIt) {
  const std::string dir =
      scratch("corrupt", "#timestamp [ns],filename\n10,a.pgm\n20,b.pgm\n", {"a.pgm"});
  std::ofstream(dir + "/data/b.pgm") << "not an image";
  ImageSequence s(dir);
  Frame f;
  ASSERT_EQ(s.next(f), SourceStatus::ok) << s.error();
  EXPECT_EQ(f.image.width, 1);
  EXPECT_EQ(s.next(f), SourceStatus::failed);
  EXPECT_NE(s.error().find("images:" + dir + ": frame 1"), std::string::npos) << s.error();
  EXPECT_NE(s.error().find("b.pgm"), std::string::npos) << s.error();
  EXPECT_EQ(s.next(f), SourceStatus::failed);
}

}  // namespace
