/// @file
/// A renderer for the simulated cameras: coloured round markers drawn as discs of
/// their projected size, anti-aliased by pixel coverage, on a textured grey background, with a
/// brightness gain, Gaussian pixel noise, an optional Gaussian blur and an optional occluder,
/// into an 8-bit RGB image. So a simulated run can go render → detect → predict → servo.
/// Pixel convention: vision/image.hpp (the centre of the top-left pixel is (0, 0)).
///
/// Ground truth: each marker's disc is centred on the projection of its centre (with the
/// camera's distortion), radius f·ρ/Z for a marker of radius ρ at depth Z: the detector's
/// error against `RenderedMarker::uv` is the whole front end's. Allocation-free per frame
/// after construction (its buffers are sized there: six of width × height × 3 doubles with a
/// blur, two without); not noexcept (it is a simulator). With a blur, a frame costs the
/// noise pass over the image plus a blur around each drawn disc: the background is blurred
/// once, at construction.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallax/camera/pinhole.hpp"
#include "parallax/camera/stereo_rig.hpp"
#include "parallax/vision/color.hpp"
#include "parallax/vision/image.hpp"

namespace parallax::sim {

/// A round marker on the target: centre in the target frame [m], radius [m], sRGB colour.
struct Marker {
  Vec3<double> position = Vec3<double>::Zero();
  double radius = 0.005;
  std::uint8_t r = 255, g = 0, b = 0;
};

/// Four markers of the first four `colors`, in order, on the corners of a square of side
/// `side` [m] in the target's z = 0 plane, centred on its origin, in the thesis's corner order
/// p1…p4 (x then y: (−, −), (+, −), (−, +), (+, +)), each of radius `radius` [m]. Throws
/// std::invalid_argument for fewer than four colours or a non-positive size.
inline std::vector<Marker> square_markers(
    double side, double radius,
    const std::vector<vision::MarkerColor>& colors = vision::default_markers()) {
  if (colors.size() < 4 || !(side > 0) || !(radius > 0))
    throw std::invalid_argument(
        "parallax::sim::square_markers: needs 4 colours, side > 0 and radius > 0 [m]");
  std::vector<Marker> m(4);
  for (std::size_t i = 0; i < 4; ++i) {
    m[i].position = Vec3<double>((i % 2 ? 0.5 : -0.5) * side, (i / 2 ? 0.5 : -0.5) * side, 0);
    m[i].radius = radius;
    m[i].r = colors[i].r;
    m[i].g = colors[i].g;
    m[i].b = colors[i].b;
  }
  return m;
}

/// How the images are spoiled.
struct RenderConfig {
  double gain = 1.0;   ///< brightness: every channel × this, then clamped [0, 10]
  double noise = 0.0;  ///< σ of Gaussian noise per channel [grey levels, 0…255]; independent per
                       ///< channel and frame
  double blur_sigma_px = 0.0;  ///< Gaussian blur σ [px]; 0: none
  double background = 110;     ///< mean grey of the background [0, 255]
  double texture = 25;         ///< amplitude of its smooth texture [grey levels]
  /// A lighting gradient: the brightness falls linearly from 1 + gradient/2 at the left edge to
  /// 1 − gradient/2 at the right (× `gain`); 0: even light.
  double gradient = 0.0;
  /// An occluder: a grey rectangle [u0, u1) × [v0, v1) [px] drawn over the markers; empty
  /// (u1 ≤ u0) by default.
  int occluder_u0 = 0, occluder_v0 = 0, occluder_u1 = 0, occluder_v1 = 0;
  unsigned seed = 1;  ///< of the noise

  void validate() const {
    auto fail = [](const char* what) {
      throw std::invalid_argument(std::string("parallax::sim::RenderConfig: ") + what);
    };
    if (!(gain >= 0 && gain <= 10)) fail("gain must be in [0, 10]");
    if (!(noise >= 0 && noise <= 100)) fail("noise must be in [0, 100] grey levels");
    if (!(blur_sigma_px >= 0 && blur_sigma_px <= 20)) fail("blur_sigma_px must be in [0, 20]");
    if (!(background >= 0 && background <= 255)) fail("background must be in [0, 255]");
    if (!(texture >= 0 && texture <= 128)) fail("texture must be in [0, 128]");
    if (!(gradient >= 0 && gradient <= 1)) fail("gradient must be in [0, 1]");
  }
};

/// Where a marker was drawn.
struct RenderedMarker {
  Vec2<double> uv = Vec2<double>::Zero();  ///< the disc's centre [px]
  double radius_px = 0;
  bool visible = false;  ///< in front of the camera and its disc at least partly in the image
  /// The whole disc (and a pixel around it) lies in the image: only then is the centroid of
  /// what is seen the disc's centre.
  bool whole = false;
};

/// Draws markers into images of one size.
class MarkerRenderer {
 public:
  MarkerRenderer(int width, int height, RenderConfig config = RenderConfig())
      : width_(width), height_(height), config_(config), gen_(config.seed) {
    if (width <= 0 || height <= 0 || width > (1 << 14) || height > (1 << 14))
      throw std::invalid_argument(
          "parallax::sim::MarkerRenderer: the image size must be in [1, 16384]");
    config_.validate();
    if (config_.noise > 0) {
      noise_table_.resize(std::size_t(1) << 16);
      std::normal_distribution<double> normal(0.0, 1.0);
      double mean = 0, sq = 0;
      for (double& x : noise_table_) mean += x = normal(gen_);
      mean /= static_cast<double>(noise_table_.size());
      for (double x : noise_table_) sq += (x - mean) * (x - mean);
      const double scale = 1 / std::sqrt(sq / static_cast<double>(noise_table_.size()));
      for (double& x : noise_table_) x = (x - mean) * scale;  // mean 0, σ 1 exactly
      // xorshift's step as a 64 × 64 matrix over GF(2) (column b: the step of bit b alone),
      // raised to the power of a quarter frame's draws by squaring: the noise lanes' jump.
      Gf2 step, power;
      for (std::size_t b = 0; b < 64; ++b) {
        step[b] = xorshift(std::uint64_t(1) << b);
        power[b] = std::uint64_t(1) << b;  // the identity
      }
      for (std::size_t e = static_cast<std::size_t>(width) * height * 3 / 4; e > 0; e >>= 1) {
        if (e & 1) power = times(step, power);
        step = times(step, step);
      }
      jump_ = power;
    }
    rng_ =
        0x9E3779B97F4A7C15ULL ^ (static_cast<std::uint64_t>(config_.seed) * 0xD1B54A32D192ED03ULL);
    if (rng_ == 0) rng_ = 1;  // xorshift's one fixed point
    work_.resize(static_cast<std::size_t>(width) * height * 3);
    background_.resize(work_.size());
    for (int v = 0; v < height_; ++v)
      for (int u = 0; u < width_; ++u) {
        const double g =
            config_.background + config_.texture * std::sin(0.11 * u + 0.7) * std::cos(0.07 * v);
        double* p = &background_[3 * (static_cast<std::size_t>(v) * width_ + u)];
        p[0] = p[1] = p[2] = g;
      }
    std::copy(background_.begin(), background_.end(), work_.begin());
    dirty_.reserve(16);
    // The lighting gradient's factor per sample of a row (a pixel's three channels alike).
    light3_.resize(3 * static_cast<std::size_t>(width_));
    const double du = width_ > 1 ? 1.0 / (width_ - 1) : 0.0;
    for (std::size_t k = 0; k < light3_.size(); ++k)
      light3_[k] = 1 + config_.gradient * (0.5 - static_cast<int>(k / 3) * du);
    blurred_dirty_.reserve(16);
    const double s = config_.blur_sigma_px;
    if (s > 0) {
      const int r = static_cast<int>(std::ceil(3 * s));
      kernel_.resize(static_cast<std::size_t>(2 * r + 1));
      double sum = 0;
      for (int k = -r; k <= r; ++k)
        sum += kernel_[static_cast<std::size_t>(k + r)] = std::exp(-0.5 * k * k / (s * s));
      for (double& w : kernel_) w /= sum;
      // The background blurred once, both passes kept: a frame re-blurs only around what it
      // drew (the blur is linear and local, so elsewhere the result is the background's).
      const Box all{0, 0, width_ - 1, height_ - 1};
      background_rows_.resize(work_.size());
      blur_pass(all, background_, background_rows_, true);
      background_blurred_.resize(work_.size());
      blur_pass(all, background_rows_, background_blurred_, false);
      tmp_ = background_rows_;
      blurred_ = background_blurred_;
    }
  }

  const RenderConfig& config() const noexcept { return config_; }

  /// Renders `markers` (target frame) seen by `camera` at `camera_T_target` into `out`, which
  /// must be width × height rgb8 (std::invalid_argument otherwise); `drawn` (if given, one per
  /// marker) says where each disc went.
  void render(const PinholeCamera<double>& camera, const Pose<double>& camera_T_target,
              const std::vector<Marker>& markers, vision::Image& out,
              std::vector<RenderedMarker>* drawn = nullptr) {
    if (out.width != width_ || out.height != height_ || out.format != vision::PixelFormat::rgb8 ||
        out.pixels.size() != work_.size())
      throw std::invalid_argument(
          "parallax::sim::MarkerRenderer: the output image must be width x height rgb8");
    if (drawn) drawn->resize(markers.size());
    // work_ is the background again: put it back where the last frame drew.
    for (const Box& b : dirty_) restore(b, background_, work_);
    dirty_.clear();
    // Markers, far to near (a nearer one covers a farther one).
    order_.resize(markers.size());
    for (std::size_t i = 0; i < markers.size(); ++i) order_[i] = i;
    depth_.resize(markers.size());
    for (std::size_t i = 0; i < markers.size(); ++i)
      depth_[i] = (camera_T_target * markers[i].position).z();
    std::sort(order_.begin(), order_.end(),
              [&](std::size_t a, std::size_t b) { return depth_[a] > depth_[b]; });
    for (std::size_t i : order_) {
      const Marker& m = markers[i];
      RenderedMarker rm;
      const Vec3<double> pc = camera_T_target * m.position;
      const Projection<double> pr = camera.project(pc);
      if (pr.status == Status::ok || pr.status == Status::outside_image) {
        rm.uv = pr.uv;
        rm.radius_px = camera.fx * m.radius / pc.z();
        rm.visible = draw_disc(rm.uv, rm.radius_px, m);
        const double e = rm.radius_px + 1.5;
        rm.whole = rm.visible && rm.uv.x() - e >= 0 && rm.uv.y() - e >= 0 &&
                   rm.uv.x() + e <= width_ - 1 && rm.uv.y() + e <= height_ - 1;
      }
      if (drawn) (*drawn)[i] = rm;
    }
    // Occluder.
    const Box occluder{std::max(0, config_.occluder_u0), std::max(0, config_.occluder_v0),
                       std::min(width_, config_.occluder_u1) - 1,
                       std::min(height_, config_.occluder_v1) - 1};
    if (occluder.u1 >= occluder.u0 && occluder.v1 >= occluder.v0) {
      for (int v = occluder.v0; v <= occluder.v1; ++v)
        for (int u = occluder.u0; u <= occluder.u1; ++u) {
          double* p = &work_[3 * (static_cast<std::size_t>(v) * width_ + u)];
          p[0] = p[1] = p[2] = 60;
        }
      dirty_.push_back(occluder);
    }
    if (!kernel_.empty()) blur();
    const std::vector<double>& image = kernel_.empty() ? work_ : blurred_;
    // Noise: a Gaussian sample per channel, picked at random (xorshift64*) from a table of
    // 65 536 N(0, 1) draws made at construction (shifted and scaled to mean 0, σ 1); a frame costs
    // O(pixels) with no call to the logarithm (a closed loop renders tens of thousands of frames).
    // The one stream of draws is walked in four lanes at once, each from its own quarter of the
    // frame: lane j starts where the stream stands after j quarters (`jump_`, xorshift being
    // linear over GF(2)), so every sample is the one a single walk would give it, and the lanes
    // do not wait on one another.
    const double gain = config_.gain, sigma = config_.noise;
    const bool lit = config_.gradient > 0;
    const std::size_t n = image.size(), row = 3 * static_cast<std::size_t>(width_);
    const double* const in = image.data();
    const double* const light = light3_.data();  // the gradient's factor per sample of a row
    const double* const table = noise_table_.data();
    std::uint8_t* const dst = out.pixels.data();
    const auto shade = [=](std::size_t k, std::size_t column, double z) noexcept {
      double x = in[k] * gain;
      if (lit) x *= light[column];
      x += sigma * z;
      // Clamped to [0, 255], then rounded half up (the same as lround there).
      x = x < 0.0 ? 0.0 : x;
      x = x > 255.0 ? 255.0 : x;
      dst[k] = static_cast<std::uint8_t>(x + 0.5);
    };
    if (!(sigma > 0)) {
      for (std::size_t k = 0, c = 0; k < n; ++k, c = c + 1 == row ? 0 : c + 1) shade(k, c, 0.0);
      return;
    }
    const auto step = [table](std::uint64_t& x) noexcept {
      x = xorshift(x);
      return table[static_cast<std::size_t>((x * 0x2545F4914F6CDD1DULL) >> 48)];
    };
    const std::size_t q = n / 4;
    std::uint64_t s0 = rng_, s1 = jump(s0), s2 = jump(s1), s3 = jump(s2);
    std::size_t c0 = 0, c1 = q % row, c2 = (2 * q) % row, c3 = (3 * q) % row;
    for (std::size_t i = 0; i < q; ++i) {
      shade(i, c0, step(s0));
      shade(q + i, c1, step(s1));
      shade(2 * q + i, c2, step(s2));
      shade(3 * q + i, c3, step(s3));
      c0 = c0 + 1 == row ? 0 : c0 + 1;
      c1 = c1 + 1 == row ? 0 : c1 + 1;
      c2 = c2 + 1 == row ? 0 : c2 + 1;
      c3 = c3 + 1 == row ? 0 : c3 + 1;
    }
    for (std::size_t k = 4 * q; k < n; ++k) {  // the rest, lane 3 going on
      shade(k, c3, step(s3));
      c3 = c3 + 1 == row ? 0 : c3 + 1;
    }
    rng_ = s3;
  }

  /// Both images of a stereo rig: the target at `sensor_T_target` in {S}.
  void render_stereo(const PinholeCamera<double>& left_camera,
                     const PinholeCamera<double>& right_camera, const StereoRig<double>& rig,
                     const Pose<double>& sensor_T_target, const std::vector<Marker>& markers,
                     vision::Image& left, vision::Image& right,
                     std::vector<RenderedMarker>* drawn_left = nullptr,
                     std::vector<RenderedMarker>* drawn_right = nullptr) {
    render(left_camera, rig.left_T_sensor * sensor_T_target, markers, left, drawn_left);
    render(right_camera, rig.right_T_sensor * sensor_T_target, markers, right, drawn_right);
  }

 private:
  /// Area coverage of the disc per pixel, approximated by clamp(r − d + ½, 0, 1) with d the
  /// distance from the pixel's centre (symmetric about the centre, exact away from the edge).
  bool draw_disc(const Vec2<double>& c, double r, const Marker& m) {
    if (!(r > 0) || !std::isfinite(c.x()) || !std::isfinite(c.y())) return false;
    const int u0 = std::max(0, static_cast<int>(std::floor(c.x() - r - 1)));
    const int u1 = std::min(width_ - 1, static_cast<int>(std::ceil(c.x() + r + 1)));
    const int v0 = std::max(0, static_cast<int>(std::floor(c.y() - r - 1)));
    const int v1 = std::min(height_ - 1, static_cast<int>(std::ceil(c.y() + r + 1)));
    if (u1 < u0 || v1 < v0) return false;
    bool any = false;
    dirty_.push_back(Box{u0, v0, u1, v1});
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) {
        const double d = std::hypot(u - c.x(), v - c.y());
        const double a = std::min(1.0, std::max(0.0, r - d + 0.5));
        if (a <= 0) continue;
        any = true;
        double* p = &work_[3 * (static_cast<std::size_t>(v) * width_ + u)];
        p[0] = a * m.r + (1 - a) * p[0];
        p[1] = a * m.g + (1 - a) * p[1];
        p[2] = a * m.b + (1 - a) * p[2];
      }
    return any;
  }

  /// A pixel box, bounds included.
  struct Box {
    int u0, v0, u1, v1;
  };

  /// `b` grown by `du`, `dv` pixels and cut to the image.
  Box grown(const Box& b, int du, int dv) const noexcept {
    return Box{std::max(0, b.u0 - du), std::max(0, b.v0 - dv), std::min(width_ - 1, b.u1 + du),
               std::min(height_ - 1, b.v1 + dv)};
  }

  void restore(const Box& b, const std::vector<double>& from, std::vector<double>& to) const {
    for (int v = b.v0; v <= b.v1; ++v) {
      const std::size_t k0 = 3 * (static_cast<std::size_t>(v) * width_ + b.u0);
      const std::size_t k1 = 3 * (static_cast<std::size_t>(v) * width_ + b.u1 + 1);
      std::copy(from.begin() + static_cast<std::ptrdiff_t>(k0),
                from.begin() + static_cast<std::ptrdiff_t>(k1),
                to.begin() + static_cast<std::ptrdiff_t>(k0));
    }
  }

  /// The Gaussian along each row (`along_rows`) or column of `src` into `dst`, over box `b`;
  /// edges clamped.
  void blur_pass(const Box& b, const std::vector<double>& src, std::vector<double>& dst,
                 bool along_rows) const {
    const int r = static_cast<int>(kernel_.size() / 2);
    for (int v = b.v0; v <= b.v1; ++v)
      for (int u = b.u0; u <= b.u1; ++u)
        for (int ch = 0; ch < 3; ++ch) {
          double acc = 0;
          for (int k = -r; k <= r; ++k) {
            const int uu = along_rows ? std::min(width_ - 1, std::max(0, u + k)) : u;
            const int vv = along_rows ? v : std::min(height_ - 1, std::max(0, v + k));
            acc += kernel_[static_cast<std::size_t>(k + r)] *
                   src[3 * (static_cast<std::size_t>(vv) * width_ + uu) + ch];
          }
          dst[3 * (static_cast<std::size_t>(v) * width_ + u) + ch] = acc;
        }
  }

  /// The separable Gaussian blur of work_ (edges clamped) into blurred_, computed only where
  /// it differs from the blurred background: a row pass changes tmp_ within r columns of a
  /// drawn box, the column pass then changes blurred_ within r pixels of it. The sums are the
  /// same as a whole-image blur's, term for term. The last frame's grown boxes are put back
  /// to the background's first.
  void blur() {
    const int r = static_cast<int>(kernel_.size() / 2);
    for (const Box& b : blurred_dirty_) {
      restore(grown(b, r, 0), background_rows_, tmp_);
      restore(grown(b, r, r), background_blurred_, blurred_);
    }
    blurred_dirty_ = dirty_;
    for (const Box& b : dirty_) blur_pass(grown(b, r, 0), work_, tmp_, true);
    for (const Box& b : dirty_) blur_pass(grown(b, r, r), tmp_, blurred_, false);
  }

  int width_, height_;
  RenderConfig config_;
  std::mt19937_64 gen_;
  /// work_: this frame before the blur (the background where nothing was drawn); tmp_: its
  /// row pass; blurred_: the blurred frame; the background_* ones: the same with nothing drawn.
  std::vector<double> work_, tmp_, blurred_, background_, background_rows_, background_blurred_;
  std::vector<double> kernel_, depth_, noise_table_, light3_;
  std::vector<Box> dirty_, blurred_dirty_;  ///< boxes drawn this frame, and blurred last frame
  std::uint64_t rng_ = 1;
  /// xorshift64's step (the state; the draw is x · 0x2545F4914F6CDD1D, its top 16 bits).
  static std::uint64_t xorshift(std::uint64_t x) noexcept {
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    return x;
  }
  using Gf2 = std::array<std::uint64_t, 64>;  ///< a 64 × 64 matrix over GF(2), by columns
  Gf2 jump_{};                                ///< xorshift's step to the power n / 4
  static std::uint64_t apply(const Gf2& m, std::uint64_t x) noexcept {
    std::uint64_t y = 0;
    for (int b = 0; b < 64; ++b)
      if ((x >> b) & 1) y ^= m[static_cast<std::size_t>(b)];
    return y;
  }
  static Gf2 times(const Gf2& a, const Gf2& b) noexcept {  // a · b
    Gf2 c;
    for (std::size_t j = 0; j < 64; ++j) c[j] = apply(a, b[j]);
    return c;
  }
  std::uint64_t jump(std::uint64_t x) const noexcept { return apply(jump_, x); }
  std::vector<std::size_t> order_;
};

}  // namespace parallax::sim
