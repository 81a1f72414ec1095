// The colour tests and the marker detector (vision/color.hpp, vision/markers.hpp; thesis §5.5,
// eqs 5.1–5.2) on images drawn here by an independent routine: discs of exact
// area coverage (16 × 16 samples per pixel) over a textured background, at random sub-pixel
// centres, with a brightness gain. The PIL-drawn images of another tool: test_pil.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "parallax/vision/markers.hpp"

namespace {

using namespace parallax;
using namespace parallax::vision;

struct Disc {
  double u, v, radius;
  int r, g, b;
};

/// Draws `discs` over a grey, lightly textured background, each pixel the area-weighted mix
/// (16 × 16 samples) of disc colour and background, then times `gain`, clamped to 0…255.
Image draw(int w, int h, const std::vector<Disc>& discs, double gain = 1.0,
           PixelFormat format = PixelFormat::rgb8) {
  Image img(w, h, format);
  for (int v = 0; v < h; ++v) {
    std::uint8_t* row = img.row(v);
    for (int u = 0; u < w; ++u) {
      const double bg = 110 + 20 * std::sin(0.3 * u) * std::cos(0.2 * v);
      double rgb[3] = {bg, bg, bg};
      for (const Disc& d : discs) {
        int inside = 0;
        for (int sy = 0; sy < 16; ++sy)
          for (int sx = 0; sx < 16; ++sx) {
            const double x = u - 0.5 + (sx + 0.5) / 16, y = v - 0.5 + (sy + 0.5) / 16;
            inside += (x - d.u) * (x - d.u) + (y - d.v) * (y - d.v) <= d.radius * d.radius;
          }
        const double a = inside / 256.0;
        rgb[0] = a * d.r + (1 - a) * rgb[0];
        rgb[1] = a * d.g + (1 - a) * rgb[1];
        rgb[2] = a * d.b + (1 - a) * rgb[2];
      }
      for (int k = 0; k < 3; ++k) {
        const int c = static_cast<int>(std::lround(std::min(255.0, std::max(0.0, rgb[k] * gain))));
        const int at = format == PixelFormat::bgr8 ? 2 - k : k;
        row[3 * u + at] = static_cast<std::uint8_t>(c);
      }
    }
  }
  return img;
}

std::vector<Disc> four_markers(std::mt19937_64& gen, double radius) {
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  const int colours[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 0}};
  std::vector<Disc> d;
  for (int i = 0; i < 4; ++i)
    d.push_back({40.0 + 60 * (i % 2) + jitter(gen), 40.0 + 60 * (i / 2) + jitter(gen), radius,
                 colours[i][0], colours[i][1], colours[i][2]});
  return d;
}

TEST(ColorTest, HsvHueWrapsAroundRedAndRgbToleranceIsPerChannel) {
  MarkerColor red = default_markers()[0];
  red.hue_tolerance_deg = 20;
  const ColorTest hsv(red, ColorMethod::hsv), rgb(red, ColorMethod::rgb);
  EXPECT_TRUE(hsv(255, 0, 60));      // hue 345.9°
  EXPECT_TRUE(hsv(255, 60, 0));      // hue 14.1°
  EXPECT_FALSE(hsv(255, 120, 0));    // hue 28.2°
  EXPECT_FALSE(hsv(255, 0, 120));    // hue 331.8°
  EXPECT_FALSE(hsv(30, 0, 0));       // too dark (value 0.12 < 0.15)
  EXPECT_FALSE(hsv(255, 200, 200));  // too pale (saturation 0.22 < 0.5)
  EXPECT_TRUE(rgb(200, 55, 40));
  EXPECT_FALSE(rgb(194, 0, 0));  // R off by 61 > 60
  EXPECT_EQ(hue_decidegrees(255, 255, 0), 600);
  EXPECT_EQ(hue_decidegrees(0, 255, 255), 1800);
  EXPECT_EQ(hue_decidegrees(255, 0, 255), 3000);
}

TEST(ColorTest, InvalidColoursAreRefusedByName) {
  MarkerColor grey;
  grey.name = "grey";
  grey.r = grey.g = grey.b = 128;
  try {
    ColorTest t(grey, ColorMethod::hsv);
    FAIL() << "a grey marker was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'grey'"), std::string::npos) << e.what();
  }
  MarkerColor bad = default_markers()[1];
  bad.min_saturation = 1.5;
  EXPECT_THROW(ColorTest(bad, ColorMethod::hsv), std::invalid_argument);
}

// The target: without noise at brightness 1.0 both methods find every marker
// within 0.1 px of the drawn centre (the chroma-weighted centroid; eq 5.1–5.2's plain mean is
// bounded looser, its threshold cuts edge pixels unevenly); at brightness 0.6 HSV still finds
// every marker, where the fixed RGB tolerance finds none of the primaries. (Measured: weighted
// 0.004 px, plain 0.198 px; the bounds are a few times that.)
TEST(MarkerDetector, FindsEveryMarkerWithinATenthOfAPixel) {
  std::mt19937_64 gen(3);
  double worst_weighted = 0, worst_plain = 0;
  for (ColorMethod method : {ColorMethod::rgb, ColorMethod::hsv}) {
    MarkerDetector::Config cfg;
    cfg.method = method;
    MarkerDetector det(160, 140, default_markers(), cfg);
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<Disc> discs = four_markers(gen, 6 + trial % 5);
      const Image img = draw(160, 140, discs);
      ASSERT_EQ(det.detect(img.view()), Status::ok);
      for (int i = 0; i < 4; ++i) {
        const Blob& b = det.blobs()[static_cast<std::size_t>(i)];
        ASSERT_TRUE(b.found) << to_string(method) << " marker " << i;
        worst_weighted = std::max(worst_weighted,
                                  std::hypot(b.u_weighted - discs[i].u, b.v_weighted - discs[i].v));
        worst_plain = std::max(worst_plain, std::hypot(b.u - discs[i].u, b.v - discs[i].v));
        const double area = M_PI * discs[i].radius * discs[i].radius;
        EXPECT_NEAR(b.area, area, 0.25 * area);
        EXPECT_LE(b.u_min, discs[i].u);
        EXPECT_GE(b.u_max, discs[i].u);
      }
    }
  }
  RecordProperty("worst_weighted_px", std::to_string(worst_weighted));
  RecordProperty("worst_plain_px", std::to_string(worst_plain));
  EXPECT_LT(worst_weighted, 0.02);  // measured 0.004 px
  EXPECT_LT(worst_plain, 0.3);
}

TEST(MarkerDetector, HsvHoldsUpAtLowBrightnessWhereRgbToleranceFails) {
  std::mt19937_64 gen(4);
  const std::vector<Disc> discs = four_markers(gen, 8);
  const Image dark = draw(160, 140, discs, 0.6);
  MarkerDetector::Config cfg;
  cfg.method = ColorMethod::hsv;
  MarkerDetector hsv(160, 140, default_markers(), cfg);
  ASSERT_EQ(hsv.detect(dark.view()), Status::ok);
  for (int i = 0; i < 4; ++i) {
    const Blob& b = hsv.blobs()[static_cast<std::size_t>(i)];
    ASSERT_TRUE(b.found) << i;
    EXPECT_LT(std::hypot(b.u_weighted - discs[i].u, b.v_weighted - discs[i].v), 0.15) << i;
  }
  cfg.method = ColorMethod::rgb;
  MarkerDetector rgb(160, 140, default_markers(), cfg);
  ASSERT_EQ(rgb.detect(dark.view()), Status::ok);
  for (int i = 0; i < 3; ++i)  // 255 · 0.6 = 153: each primary's channel is 102 off (> 60)
    EXPECT_FALSE(rgb.blobs()[static_cast<std::size_t>(i)].found) << i;
}

TEST(MarkerDetector, TheLargestBlobWinsOverStrayPixelsAndASmallerBlob) {
  std::vector<Disc> discs = {{50.3, 60.7, 9, 255, 0, 0}};
  const Image clean = draw(160, 140, discs);
  discs.push_back({130, 20, 4, 255, 0, 0});  // a smaller red blob
  Image img = draw(160, 140, discs);
  for (int k = 0; k < 5; ++k) {  // stray red pixels
    std::uint8_t* p = img.row(100 + 7 * k) + 3 * (20 + 25 * k);
    p[0] = 255;
    p[1] = p[2] = 0;
  }
  MarkerDetector det(160, 140, default_markers());
  ASSERT_EQ(det.detect(clean.view()), Status::ok);
  const Blob ref = det.blobs()[0];
  ASSERT_EQ(det.detect(img.view()), Status::ok);
  const Blob& b = det.blobs()[0];
  ASSERT_TRUE(b.found);
  EXPECT_EQ(b.area, ref.area);
  EXPECT_DOUBLE_EQ(b.u, ref.u);
  EXPECT_DOUBLE_EQ(b.v, ref.v);
  EXPECT_NEAR(b.u_weighted, 50.3, 0.1);
  // A non-convex marker (a ring cut open) is one component through its 8-connected pixels.
  Image ring(60, 60, PixelFormat::rgb8, 90);
  for (int v = 0; v < 60; ++v)
    for (int u = 0; u < 60; ++u) {
      const double r = std::hypot(u - 30.0, v - 30.0);
      if (r > 15 && r < 18 && !(u > 30 && std::abs(v - 30) < 3)) {
        std::uint8_t* p = ring.row(v) + 3 * u;
        p[0] = 255;
        p[1] = p[2] = 0;
      }
    }
  MarkerDetector one(60, 60, default_markers());
  ASSERT_EQ(one.detect(ring.view()), Status::ok);
  int expected = 0;
  for (int v = 0; v < 60; ++v)
    for (int u = 0; u < 60; ++u) expected += ring.row(v)[3 * u] == 255;
  EXPECT_EQ(one.blobs()[0].area, expected);
}

TEST(MarkerDetector, AMissingMarkerIsNotFoundNeverZero) {
  const Image img = draw(80, 60, {{20, 20, 6, 0, 255, 0}});
  MarkerDetector det(80, 60, default_markers());
  ASSERT_EQ(det.detect(img.view()), Status::ok);
  EXPECT_TRUE(det.blobs()[1].found);
  for (int i : {0, 2, 3}) {
    const Blob& b = det.blobs()[static_cast<std::size_t>(i)];
    EXPECT_FALSE(b.found);
    EXPECT_TRUE(std::isnan(b.u) && std::isnan(b.v) && std::isnan(b.u_weighted));
    EXPECT_EQ(b.area, 0);
  }
}

TEST(MarkerDetector, BgrRowPaddingAndGreyGiveTheSameAnswers) {
  std::mt19937_64 gen(9);
  const std::vector<Disc> discs = four_markers(gen, 7);
  const Image rgb = draw(160, 140, discs, 1.0, PixelFormat::rgb8);
  const Image bgr = draw(160, 140, discs, 1.0, PixelFormat::bgr8);
  // The RGB image again with 13 bytes of padding after every row (a camera buffer's stride).
  std::vector<std::uint8_t> padded(static_cast<std::size_t>(140) * (160 * 3 + 13), 7);
  for (int v = 0; v < 140; ++v)
    std::copy(rgb.view().row(v), rgb.view().row(v) + 160 * 3, padded.begin() + v * (160 * 3 + 13));
  const ImageView padded_view{padded.data(), 160, 140, 160 * 3 + 13, PixelFormat::rgb8};
  MarkerDetector a(160, 140, default_markers()), b(160, 140, default_markers()),
      c(160, 140, default_markers());
  ASSERT_EQ(a.detect(rgb.view()), Status::ok);
  ASSERT_EQ(b.detect(bgr.view()), Status::ok);
  ASSERT_EQ(c.detect(padded_view), Status::ok);
  for (int i = 0; i < 4; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    ASSERT_TRUE(a.blobs()[k].found);
    EXPECT_EQ(a.blobs()[k].u, b.blobs()[k].u);
    EXPECT_EQ(a.blobs()[k].v_weighted, b.blobs()[k].v_weighted);
    EXPECT_EQ(a.blobs()[k].u, c.blobs()[k].u);
    EXPECT_EQ(a.blobs()[k].area, c.blobs()[k].area);
  }
  Image grey(160, 140, PixelFormat::gray8, 200);
  ASSERT_EQ(a.detect(grey.view()), Status::ok);
  for (const Blob& bl : a.blobs()) EXPECT_FALSE(bl.found);
}

TEST(MarkerDetector, BadViewsAndTooManyLabelsGiveAStatusAndNoMarker) {
  const Image img = draw(80, 60, {{20, 20, 6, 255, 0, 0}});
  MarkerDetector det(80, 60, default_markers());
  ASSERT_EQ(det.detect(img.view()), Status::ok);
  ASSERT_TRUE(det.blobs()[0].found);
  ImageView v = img.view();
  v.data = nullptr;
  EXPECT_EQ(det.detect(v), Status::invalid_argument);
  EXPECT_FALSE(det.blobs()[0].found);  // nothing kept from the last frame
  v = img.view();
  v.stride = 80 * 3 - 1;
  EXPECT_EQ(det.detect(v), Status::invalid_argument);
  v = img.view();
  v.width = 0;
  EXPECT_EQ(det.detect(v), Status::invalid_argument);
  const Image big = draw(81, 60, {});
  EXPECT_EQ(det.detect(big.view()), Status::invalid_argument);  // larger than the buffers
  // A red checkerboard needs one label per pixel of every other row.
  Image noise(80, 60, PixelFormat::rgb8, 100);
  for (int y = 0; y < 60; y += 2)
    for (int x = y % 4; x < 80; x += 4) {
      std::uint8_t* p = noise.row(y) + 3 * x;
      p[0] = 255;
      p[1] = p[2] = 0;
    }
  MarkerDetector::Config cfg;
  cfg.max_labels = 100;
  MarkerDetector small(80, 60, default_markers(), cfg);
  EXPECT_EQ(small.detect(noise.view()), Status::saturated);
  for (const Blob& b : small.blobs()) EXPECT_FALSE(b.found);
  EXPECT_THROW(MarkerDetector(0, 10, default_markers()), std::invalid_argument);
  EXPECT_THROW(MarkerDetector(10, 10, {}), std::invalid_argument);
}

}  // namespace

// The HSV detector skips the pixels that fail every colour's floors eight at a time: a red
// run that starts at the first column or ends at the last, in rows of every width from 1 to
// 40, is found whole; and on images of random pixels, none touching another, a colour is
// found exactly when its own test (ColorTest) passes some pixel.
TEST(MarkerDetector, TheHsvScreenSkipsNoMarkerPixelAtAnyRowWidth) {
  for (int w = 1; w <= 40; ++w)
    for (int len : {1, 3, 9}) {
      if (len > w) continue;
      for (bool at_end : {false, true}) {
        Image img(w, 3, PixelFormat::rgb8, 120);
        const int u0 = at_end ? w - len : 0;
        for (int u = u0; u < u0 + len; ++u) {
          std::uint8_t* p = img.row(1) + 3 * u;
          p[0] = 250;
          p[1] = 10;
          p[2] = 20;
        }
        MarkerDetector::Config cfg;
        cfg.min_area = 1;
        MarkerDetector det(w, 3, default_markers(), cfg);
        ASSERT_EQ(det.detect(img.view()), Status::ok);
        const Blob& b = det.blobs()[0];
        ASSERT_TRUE(b.found) << "width " << w << " run " << len << (at_end ? " at end" : "");
        EXPECT_EQ(b.area, len);
        EXPECT_DOUBLE_EQ(b.u, u0 + (len - 1) / 2.0);
      }
    }
  // Random colours on every other pixel of every other row (no two touch): each colour's
  // blob is one pixel, found exactly when the colour's own test passes somewhere.
  std::mt19937_64 gen(5);
  std::uniform_int_distribution<int> byte(0, 255);
  const std::vector<MarkerColor> colors = default_markers();
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 17 + trial, h = 11;
    Image img(w, h, PixelFormat::rgb8, 128);
    std::vector<int> passes(colors.size(), 0);
    for (int v = 0; v < h; v += 2)
      for (int u = 0; u < w; u += 2) {
        std::uint8_t* p = img.row(v) + 3 * u;
        for (int c = 0; c < 3; ++c) p[c] = static_cast<std::uint8_t>(byte(gen));
        for (std::size_t c = 0; c < colors.size(); ++c)
          if (ColorTest(colors[c], ColorMethod::hsv)(p[0], p[1], p[2])) {
            ++passes[c];
            break;  // a pixel goes to the first colour it passes
          }
      }
    MarkerDetector::Config cfg;
    cfg.min_area = 1;
    MarkerDetector det(w, h, colors, cfg);
    ASSERT_EQ(det.detect(img.view()), Status::ok);
    for (std::size_t c = 0; c < colors.size(); ++c) {
      EXPECT_EQ(det.blobs()[c].found, passes[c] > 0) << "trial " << trial << " colour " << c;
      if (passes[c] > 0) {
        EXPECT_EQ(det.blobs()[c].area, 1);
      }
    }
  }
}
