// AprilTag targets against the other tool and the truth: tags drawn from the family's code
// words with a known homography, blur and noise (tests/vision/apriltag_images.py), detected by
// Parallax and by python3-apriltag; the tags as the servo's image points; bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "parallax/vision/apriltag.hpp"
#include "parallax/vision/pnm.hpp"

#ifndef PARALLAX_APRILTAG_DIR
#error "PARALLAX_APRILTAG_DIR must name the AprilTag fixture's directory"
#endif

namespace {

using namespace parallax;
using namespace parallax::vision;

const std::string kDir = PARALLAX_APRILTAG_DIR;

// (tag id, corner 0–3 or 4 for the centre) → (u, v), from a fixture CSV.
using Points = std::map<std::pair<int, int>, Vec2<double>>;

Points read_points(const std::string& file) {
  std::ifstream in(file);
  Points p;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    int id = 0;
    char corner[8] = {0};
    double u = 0, v = 0;
    if (std::sscanf(line.c_str(), "%d,%7[^,],%lf,%lf", &id, corner, &u, &v) != 4) continue;
    const int k = corner[0] == 'c' ? 4 : std::atoi(corner);
    p[{id, k}] = Vec2<double>(u, v);
  }
  return p;
}

Points detected(const TagDetector& d) {
  Points p;
  for (const TagDetection& t : d.detections()) {
    for (int k = 0; k < 4; ++k) p[{t.id, k}] = t.corners[static_cast<std::size_t>(k)];
    p[{t.id, 4}] = t.center;
  }
  return p;
}

// The same parameters as the fixture's python3-apriltag run.
TagDetectorConfig as_python() {
  TagDetectorConfig c;
  c.decimate = 1.0f;
  c.sigma = 0.0f;
  c.refine_edges = true;
  c.max_hamming = 1;
  return c;
}

bool have_images() { return std::ifstream(kDir + "/four_tags.pgm").good(); }

#define REQUIRE_IMAGES() \
  if (!have_images())    \
  GTEST_SKIP() << "no tag images in " << kDir << " (python3-apriltag or python3-opencv missing?)"

class TagImages : public ::testing::TestWithParam<const char*> {};

// Every tag python3-apriltag finds, Parallax finds with the same id, corners and centre: to
// 1e-6 px once the library's half-pixel offset is taken out; and both are within 0.25 px of
// the drawn corners (the noise and blur move an edge fit by up to about 0.16 px here), with no
// mean offset left (the half pixel would show as one).
TEST_P(TagImages, AgreeWithPython3AprilTagAndTheTruth) {
  REQUIRE_IMAGES();
  const std::string name = GetParam();
  const Image img = read_pnm(kDir + "/" + name + ".pgm");
  TagDetector d(as_python());
  ASSERT_EQ(d.detect(img.view()), Status::ok);
  const Points ours = detected(d);
  const Points python = read_points(kDir + "/" + name + "_python.csv");
  const Points truth = read_points(kDir + "/" + name + "_truth.csv");
  ASSERT_EQ(ours.size(), truth.size()) << "every drawn tag is found, nothing else";
  ASSERT_EQ(python.size(), truth.size());
  double worst_python = 0, worst_truth = 0, sum_truth = 0;
  Vec2<double> mean_offset = Vec2<double>::Zero();
  for (const auto& [key, p] : truth) {
    ASSERT_EQ(ours.count(key), 1u) << "tag " << key.first << " corner " << key.second;
    const Vec2<double> half(0.5, 0.5);
    worst_python = std::max(worst_python, (ours.at(key) - (python.at(key) - half)).norm());
    worst_truth = std::max(worst_truth, (ours.at(key) - p).norm());
    sum_truth += (ours.at(key) - p).norm();
    mean_offset += (ours.at(key) - p) / static_cast<double>(truth.size());
  }
  EXPECT_LT(worst_python, 1e-6);  // the fixture prints 9 decimals
  EXPECT_LT(worst_truth, 0.25);
  EXPECT_LT(mean_offset.norm(), 0.05);
  std::printf(
      "%s: %zu points, worst against python3-apriltag %.2e px; against the truth: worst %.3f px, "
      "mean %.3f px, mean offset (%.3f, %.3f) px\n",
      name.c_str(), truth.size(), worst_python, worst_truth,
      sum_truth / static_cast<double>(truth.size()), mean_offset.x(), mean_offset.y());
}

INSTANTIATE_TEST_SUITE_P(Fixture, TagImages, ::testing::Values("four_tags", "one_tag"));

// An RGB image of the same pixels gives the same tags (the grey conversion of equal channels
// is the identity), and the library's default decimation still finds them (within 0.5 px).
TEST(TagDetector, RgbAndDecimatedImagesFindTheSameTags) {
  REQUIRE_IMAGES();
  const Image grey = read_pnm(kDir + "/four_tags.pgm");
  Image rgb(grey.width, grey.height, PixelFormat::rgb8);
  for (std::size_t i = 0; i < grey.pixels.size(); ++i)
    rgb.pixels[3 * i] = rgb.pixels[3 * i + 1] = rgb.pixels[3 * i + 2] = grey.pixels[i];
  TagDetector a(as_python()), b(as_python());
  ASSERT_EQ(a.detect(grey.view()), Status::ok);
  ASSERT_EQ(b.detect(rgb.view()), Status::ok);
  EXPECT_EQ(detected(a), detected(b));
  TagDetector fast;  // decimate 2, the library's default
  ASSERT_EQ(fast.detect(grey.view()), Status::ok);
  const Points p = detected(fast), q = detected(a);
  ASSERT_EQ(p.size(), q.size());
  for (const auto& [key, x] : q) EXPECT_LT((p.at(key) - x).norm(), 0.5) << key.first;
}

// The servo's image points: the centres of four tags chosen by id, or one tag's corners.
TEST(TagPixels, TheTagIdSelectsWhichPointIsWhich) {
  REQUIRE_IMAGES();
  TagDetector d(as_python());
  ASSERT_EQ(d.detect(read_pnm(kDir + "/four_tags.pgm").view()), Status::ok);
  const Points truth = read_points(kDir + "/four_tags_truth.csv");
  PixelPoints<double, 4> uv;
  std::array<bool, 4> found;
  ASSERT_EQ(tag_pixels<4>(d.detections(), TagTarget<4>::centres({19, 3, 7, 11}), uv, found),
            Status::ok);
  const int order[4] = {19, 3, 7, 11};
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(found[static_cast<std::size_t>(i)]);
    EXPECT_LT((Vec2<double>(uv.col(i)) - truth.at({order[i], 4})).norm(), 0.25) << i;
  }
  // A tag that is not in the image: its point is not found, NaN, and the call says so.
  EXPECT_EQ(tag_pixels<4>(d.detections(), TagTarget<4>::centres({19, 3, 7, 400}), uv, found),
            Status::stale_input);
  EXPECT_FALSE(found[3]);
  EXPECT_TRUE(std::isnan(uv(0, 3)));
  EXPECT_TRUE(found[0]);
  // Corners of one tag, in the library's order.
  ASSERT_EQ(tag_pixels<4>(d.detections(), TagTarget<4>::corners(7), uv, found), Status::ok);
  for (int k = 0; k < 4; ++k)
    EXPECT_LT((Vec2<double>(uv.col(k)) - truth.at({7, k})).norm(), 0.25) << k;
  // Two prints of one tag are ambiguous: not found.
  std::vector<TagDetection> twice = d.detections();
  twice.push_back(twice.front());
  EXPECT_EQ(tag_pixels<4>(twice, TagTarget<4>::corners(twice.front().id), uv, found),
            Status::stale_input);
  for (bool f : found) EXPECT_FALSE(f);
}

TEST(TagDetector, BadInputGivesAStatusOrAClearError) {
  TagDetector d;
  EXPECT_EQ(d.detect(ImageView{}), Status::invalid_argument);
  EXPECT_TRUE(d.detections().empty());
  const Image flat(64, 48, PixelFormat::gray8, 128);
  EXPECT_EQ(d.detect(flat.view()), Status::ok);  // no tag: ok, none found
  EXPECT_TRUE(d.detections().empty());
  TagDetectorConfig c;
  c.decimate = 0.5f;
  EXPECT_THROW(TagDetector{c}, std::invalid_argument);
  c = {};
  c.max_hamming = 3;
  EXPECT_THROW(TagDetector{c}, std::invalid_argument);
  c = {};
  c.sigma = std::nanf("");
  EXPECT_THROW(TagDetector{c}, std::invalid_argument);
  TagFamily f;
  EXPECT_TRUE(parse_tag_family("tag25h9", &f));
  EXPECT_EQ(f, TagFamily::tag25h9);
  EXPECT_FALSE(parse_tag_family("tag99h1", &f));
}

}  // namespace
