// Images this project did not draw: PPM and PGM files written by Python's PIL
// (tests/vision/pil_images.py, run by ctest before this test) are read with the values PIL
// wrote, and the detector finds PIL's discs at their centres. Skipped (not passed) when the
// files are missing: ctest's fixture runs the script, which exits 77 without python3-pil.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "parallax/vision/markers.hpp"
#include "parallax/vision/pnm.hpp"

namespace {

using namespace parallax;
using namespace parallax::vision;

const std::string kDir = PARALLAX_PIL_DIR;

int value(int u, int v, int k) {
  const int vals[3] = {(7 * u + 3 * v) % 256, (u * u + v) % 256, (u + 11 * v) % 256};
  return vals[k];
}

bool have(const std::string& f) { return std::ifstream(kDir + "/" + f).good(); }

TEST(PilImages, PpmAndPgmWrittenByPilReadBackExactly) {
  if (!have("pattern.ppm"))
    GTEST_SKIP() << "no PIL images in " << kDir << " (python3-pil missing?)";
  const Image rgb = read_pnm(kDir + "/pattern.ppm");
  const Image grey = read_pnm(kDir + "/pattern.pgm");
  ASSERT_EQ(rgb.width, 37);
  ASSERT_EQ(rgb.height, 23);
  ASSERT_EQ(rgb.format, PixelFormat::rgb8);
  ASSERT_EQ(grey.format, PixelFormat::gray8);
  for (int v = 0; v < 23; ++v)
    for (int u = 0; u < 37; ++u) {
      for (int k = 0; k < 3; ++k)
        ASSERT_EQ(rgb.pixels[static_cast<std::size_t>(3 * (v * 37 + u) + k)], value(u, v, k))
            << u << "," << v;
      ASSERT_EQ(grey.pixels[static_cast<std::size_t>(v * 37 + u)], value(u, v, 0));
    }
}

TEST(PilImages, DetectorFindsPilDiscsAtTheirCentres) {
  if (!have("markers.ppm"))
    GTEST_SKIP() << "no PIL images in " << kDir << " (python3-pil missing?)";
  std::ifstream csv(kDir + "/markers.csv");
  std::string line;
  std::getline(csv, line);
  std::map<std::string, std::pair<double, double>> centre;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string name, u, v;
    std::getline(ss, name, ',');
    std::getline(ss, u, ',');
    std::getline(ss, v, ',');
    centre[name] = {std::stod(u), std::stod(v)};
  }
  ASSERT_EQ(centre.size(), 4u);
  const Image img = read_pnm(kDir + "/markers.ppm");
  for (ColorMethod m : {ColorMethod::rgb, ColorMethod::hsv}) {
    MarkerDetector::Config cfg;
    cfg.method = m;
    MarkerDetector det(img.width, img.height, default_markers(), cfg);
    ASSERT_EQ(det.detect(img.view()), Status::ok);
    for (std::size_t i = 0; i < 4; ++i) {
      const Blob& b = det.blobs()[i];
      const auto& c = centre.at(det.colors()[i].name);
      ASSERT_TRUE(b.found) << det.colors()[i].name;
      // PIL's discs are not anti-aliased and symmetric about their box's centre: exact.
      EXPECT_NEAR(b.u, c.first, 1e-9) << det.colors()[i].name << " " << to_string(m);
      EXPECT_NEAR(b.v, c.second, 1e-9) << det.colors()[i].name << " " << to_string(m);
    }
  }
}

}  // namespace
