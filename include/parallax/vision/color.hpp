/// @file
/// Marker colours and the two pixel tests of thesis §5.5: RGB within a tolerance of
/// the marker's colour (§5.5.1), and HSV within a hue band around the marker's hue with
/// saturation and value floors (§5.5.2), which holds up under a change of brightness because
/// brightness moves V, not H. Integer and branch-light: one call per pixel on the per-frame path.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace parallax::vision {

/// Which test a detector applies.
enum class ColorMethod : std::uint8_t { rgb, hsv };

constexpr const char* to_string(ColorMethod m) noexcept {
  return m == ColorMethod::rgb ? "rgb" : "hsv";
}

/// One marker's colour and the tolerances of both tests.
struct MarkerColor {
  std::string name;
  std::uint8_t r = 0, g = 0, b = 0;  ///< the marker's colour (sRGB, 0…255)
  /// RGB test (§5.5.1): |R − r|, |G − g|, |B − b| all ≤ this.
  int rgb_tolerance = 60;
  /// HSV test (§5.5.2): the pixel's hue within ± this of the marker's [deg] (wrapping at
  /// 0/360°, so red works)…
  double hue_tolerance_deg = 20;
  double min_saturation = 0.5;  ///< … its saturation (max − min)/max at least this …
  double min_value = 0.15;      ///< … and its value max/255 at least this.

  /// Throws std::invalid_argument naming the colour and the field.
  void validate() const {
    auto fail = [this](const char* what) {
      throw std::invalid_argument("parallax::vision::MarkerColor '" + name + "': " + what);
    };
    if (rgb_tolerance < 0 || rgb_tolerance > 255) fail("rgb_tolerance must be in [0, 255]");
    if (!(hue_tolerance_deg > 0 && hue_tolerance_deg <= 180))
      fail("hue_tolerance_deg must be in (0, 180]");
    if (!(min_saturation >= 0 && min_saturation <= 1)) fail("min_saturation must be in [0, 1]");
    if (!(min_value >= 0 && min_value <= 1)) fail("min_value must be in [0, 1]");
    if (std::max({r, g, b}) == std::min({r, g, b}))
      fail("a grey colour has no hue: the HSV test cannot find it");
  }
};

/// The default markers, in the feature-point order 1–4: red, green, blue, yellow (pure sRGB
/// primaries and red + green).
inline std::vector<MarkerColor> default_markers() {
  std::vector<MarkerColor> m(4);
  m[0].name = "red";
  m[0].r = 255;
  m[1].name = "green";
  m[1].g = 255;
  m[2].name = "blue";
  m[2].b = 255;
  m[3].name = "yellow";
  m[3].r = 255;
  m[3].g = 255;
  return m;
}

/// Hue in 1/10 degree, [0, 3600), of a pixel with max > min (the hexcone hue, as OpenCV's
/// cvtColor defines it before its own scaling).
inline int hue_decidegrees(int r, int g, int b) noexcept {
  const int mx = std::max({r, g, b}), mn = std::min({r, g, b});
  const int c = mx - mn;  // > 0
  int h;                  // in 1/10 degree
  if (mx == r) {
    h = (600 * (g - b)) / c;  // (−600, 600)
    if (h < 0) h += 3600;
  } else if (mx == g) {
    h = 1200 + (600 * (b - r)) / c;
  } else {
    h = 2400 + (600 * (r - g)) / c;
  }
  return h;
}

/// The per-pixel test of one colour, precomputed in integers.
class ColorTest {
 public:
  ColorTest() = default;
  ColorTest(const MarkerColor& m, ColorMethod method) : method_(method) {
    m.validate();
    r_ = m.r;
    g_ = m.g;
    b_ = m.b;
    tol_ = m.rgb_tolerance;
    hue_ = hue_decidegrees(m.r, m.g, m.b);
    hue_tol_ = static_cast<int>(std::lround(m.hue_tolerance_deg * 10));
    sat_num_ = static_cast<int>(std::lround(m.min_saturation * 1000));
    val_min_ = static_cast<int>(std::ceil(m.min_value * 255 - 1e-9));
  }

  /// True when the pixel (r, g, b) passes.
  bool operator()(int r, int g, int b) const noexcept {
    if (method_ == ColorMethod::rgb) return rgb_passes(r, g, b);
    const int mx = std::max({r, g, b}), mn = std::min({r, g, b});
    // (max − min)/max ≥ min_saturation, max/255 ≥ min_value, then the hue band.
    return hsv_passes(mx, mx - mn, [&] { return hue_decidegrees(r, g, b); });
  }

  ColorMethod method() const noexcept { return method_; }
  int value_floor() const noexcept { return val_min_; }  ///< HSV: min max(R, G, B)
  int saturation_floor_permille() const noexcept {
    return sat_num_;
  }  ///< HSV: 1000 · min_saturation

  /// The HSV test on a pixel's max, max − min and (lazily) hue: value and saturation first,
  /// so a grey or dark pixel costs no division. `hue` is called at most once.
  template <class Hue>
  bool hsv_passes(int mx, int chroma, Hue&& hue) const noexcept {
    if (mx < val_min_ || chroma == 0 || chroma * 1000 < sat_num_ * mx) return false;
    int d = std::abs(hue() - hue_);
    if (d > 1800) d = 3600 - d;
    return d <= hue_tol_;
  }
  /// The RGB test alone.
  bool rgb_passes(int r, int g, int b) const noexcept {
    return std::abs(r - r_) <= tol_ && std::abs(g - g_) <= tol_ && std::abs(b - b_) <= tol_;
  }

  /// True when the pixel has a hue (max > min) within the marker's hue tolerance, whatever its
  /// saturation and value: a pixel the marker covers in part, blended with a grey background,
  /// keeps the marker's hue (the detector's sub-pixel refinement uses this).
  bool hue_near(int r, int g, int b) const noexcept {
    if (std::max({r, g, b}) == std::min({r, g, b})) return false;
    int d = std::abs(hue_decidegrees(r, g, b) - hue_);
    if (d > 1800) d = 3600 - d;
    return d <= hue_tol_;
  }

 private:
  ColorMethod method_ = ColorMethod::rgb;
  int r_ = 0, g_ = 0, b_ = 0, tol_ = 0, hue_ = 0, hue_tol_ = 0, sat_num_ = 0, val_min_ = 0;
};

}  // namespace parallax::vision
