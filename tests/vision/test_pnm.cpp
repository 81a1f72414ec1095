// PGM/PPM files (vision/pnm.hpp): a round trip, the header forms Netpbm allows
// (comments, any whitespace, maxval < 255), and every malformed file refused with a message
// naming the file and the problem. Files written by another tool (PIL): test_pil.cpp.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "parallax/vision/pnm.hpp"

namespace {

using namespace parallax::vision;

std::vector<std::uint8_t> bytes(const std::string& header, std::size_t samples,
                                std::uint8_t value = 7) {
  std::vector<std::uint8_t> b(header.begin(), header.end());
  b.insert(b.end(), samples, value);
  return b;
}

void expect_refused(const std::vector<std::uint8_t>& b, const std::string& needle) {
  try {
    (void)decode_pnm(b.data(), b.size(), "case.pnm");
    ADD_FAILURE() << "accepted; expected an error with '" << needle << "'";
  } catch (const ImageFileError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("case.pnm"), std::string::npos) << m;
    EXPECT_NE(m.find(needle), std::string::npos) << m;
  }
}

TEST(Pnm, RoundTripsRgbBgrAndGrey) {
  Image rgb(5, 3, PixelFormat::rgb8);
  for (std::size_t i = 0; i < rgb.pixels.size(); ++i)
    rgb.pixels[i] = static_cast<std::uint8_t>(i * 17);
  const std::string path = ::testing::TempDir() + "parallax_rt.ppm";
  write_pnm(path, rgb.view());
  const Image back = read_pnm(path);
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.format, PixelFormat::rgb8);
  EXPECT_EQ(back.pixels, rgb.pixels);
  // BGR is written as RGB: the same picture.
  Image bgr = rgb;
  bgr.format = PixelFormat::bgr8;
  for (std::size_t i = 0; i < bgr.pixels.size(); i += 3)
    std::swap(bgr.pixels[i], bgr.pixels[i + 2]);
  write_pnm(path, bgr.view());
  EXPECT_EQ(read_pnm(path).pixels, rgb.pixels);
  Image grey(4, 2, PixelFormat::gray8);
  for (std::size_t i = 0; i < grey.pixels.size(); ++i)
    grey.pixels[i] = static_cast<std::uint8_t>(200 + i);
  const std::string gpath = ::testing::TempDir() + "parallax_rt.pgm";
  write_pnm(gpath, grey.view());
  const Image gback = read_pnm(gpath);
  EXPECT_EQ(gback.format, PixelFormat::gray8);
  EXPECT_EQ(gback.pixels, grey.pixels);
  std::remove(path.c_str());
  std::remove(gpath.c_str());
}

TEST(Pnm, AcceptsCommentsWhitespaceAndSmallMaxval) {
  const std::vector<std::uint8_t> a = bytes("P5\n# made by hand\n2\t3 # size\n\n255\n", 6, 9);
  const Image img = decode_pnm(a.data(), a.size(), "a.pgm");
  EXPECT_EQ(img.width, 2);
  EXPECT_EQ(img.height, 3);
  EXPECT_EQ(img.pixels[5], 9);
  // maxval 15: 15 → 255, 7 → 119 (7 · 255 / 15)
  std::vector<std::uint8_t> b = bytes("P5 2 1 15\n", 0);
  b.push_back(15);
  b.push_back(7);
  const Image s = decode_pnm(b.data(), b.size(), "b.pgm");
  EXPECT_EQ(s.pixels[0], 255);
  EXPECT_EQ(s.pixels[1], 119);
}

TEST(Pnm, EveryMalformedFileIsRefusedByName) {
  expect_refused(bytes("", 0), "not a PNM");
  expect_refused(bytes("GIF89a", 0), "not a PNM");
  expect_refused(bytes("P3\n1 1\n255\n", 3), "ASCII");
  expect_refused(bytes("P7\n1 1\n255\n", 3), "not a PNM");
  expect_refused(bytes("P6x1 1\n255\n", 3), "whitespace after the magic");
  expect_refused(bytes("P6\n", 0), "before the width");
  expect_refused(bytes("P6\n4", 0), "before the height");
  expect_refused(bytes("P6\n-4 2\n255\n", 24), "width");
  expect_refused(bytes("P6\n0 2\n255\n", 0), "not positive");
  expect_refused(bytes("P6\n99999999999 2\n255\n", 0), "too large");
  expect_refused(bytes("P6\n40000 2\n255\n", 0), "beyond the limits");
  expect_refused(bytes("P6\n30000 30000\n255\n", 0), "beyond the limits");
  expect_refused(bytes("P6\n2 2\n65535\n", 24), "16-bit");
  expect_refused(bytes("P6\n2 2\n0\n", 12), "maxval 0");
  expect_refused(bytes("P6\n2 2\n255", 0), "single whitespace");
  expect_refused(bytes("P6\n2 2\n255\n", 11), "truncated: 11 of 12");
  expect_refused(bytes("P6\n2 2\n255\n", 13), "1 bytes after the pixel data");
  expect_refused(bytes("P5\n2 1\n100\n", 2, 101), "exceeds maxval 100");
  try {
    (void)read_pnm("/nonexistent/parallax.ppm");
    ADD_FAILURE() << "a missing file was read";
  } catch (const ImageFileError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/parallax.ppm: cannot be opened"),
              std::string::npos)
        << e.what();
  }
  Image empty;
  EXPECT_THROW(write_pnm(::testing::TempDir() + "x.ppm", empty.view()), ImageFileError);
  EXPECT_THROW(write_pnm("/nonexistent/dir/x.ppm", Image(1, 1, PixelFormat::gray8).view()),
               ImageFileError);
}

}  // namespace

#include "parallax/vision/marker_file.hpp"

namespace {

TEST(MarkerFile, ParsesColoursTolerancesCommentsAndSeparators) {
  const auto m = parallax::vision::parse_marker_colors(
      "# name R G B\nred 255 0 0\n\norange,255,128,0, 50, 12, 0.6, 0.2  # tuned\n", "m.txt");
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].name, "red");
  EXPECT_EQ(m[0].rgb_tolerance, parallax::vision::MarkerColor().rgb_tolerance);
  EXPECT_EQ(m[1].g, 128);
  EXPECT_EQ(m[1].rgb_tolerance, 50);
  EXPECT_DOUBLE_EQ(m[1].hue_tolerance_deg, 12);
  EXPECT_DOUBLE_EQ(m[1].min_saturation, 0.6);
  EXPECT_DOUBLE_EQ(m[1].min_value, 0.2);
}

TEST(MarkerFile, EveryProblemNamesTheFileLineAndField) {
  using parallax::vision::MarkerFileError;
  using parallax::vision::parse_marker_colors;
  const std::pair<const char*, const char*> cases[] = {
      {"red 255 0\n", "m.txt:1: expected 4 fields"},
      {"red 255 0 0\nblue 0 0 256\n", "m.txt:2: B '256' is not a number in [0, 255]"},
      {"red 255 0 x\n", "B 'x' is not a number"},
      {"red 25.5 0 0\n", "R '25.5' is not an integer"},
      {"red 255 0 0 60 20 1.5 0.1\n", "min_saturation '1.5'"},
      {"grey 9 9 9\n", "m.txt:1: parallax::vision::MarkerColor 'grey': a grey colour has no hue"},
      {"# nothing\n\n", "m.txt: no marker in the file"},
  };
  for (const auto& [text, needle] : cases) {
    try {
      (void)parse_marker_colors(text, "m.txt");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const MarkerFileError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW((void)parallax::vision::read_marker_colors("/nonexistent/markers.txt"),
               MarkerFileError);
}

}  // namespace
