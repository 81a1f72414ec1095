// The marker renderer (sim/render.hpp) through the detector (vision/markers.hpp): a
// run can go render → detect. Noise-free at gain 1 the detected centres are within 0.1 px of
// where the renderer drew each disc, for both colour tests; at gain 0.6 HSV finds every
// marker; noise, blur and an occluder do what they say.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "parallax/core/twist.hpp"
#include "parallax/sim/render.hpp"
#include "parallax/vision/markers.hpp"

namespace {

using namespace parallax;
using namespace parallax::sim;
using namespace parallax::vision;

Pose<double> random_pose(std::mt19937_64& gen) {
  std::uniform_real_distribution<double> u(-1, 1);
  Pose<double> p = Pose<double>::Identity();
  p.linear() = so3_exp(Vec3<double>(0.3 * u(gen), 0.3 * u(gen), 0.5 * u(gen)));
  p.translation() = Vec3<double>(0.02 * u(gen), 0.02 * u(gen), 0.25 + 0.05 * u(gen));
  return p;
}

/// Max distance [px] between detected (weighted) and drawn centres over `frames` random poses,
/// over the markers whose whole disc is in the image (a cut disc's centroid is not its
/// centre); -1 if such a marker was not found.
double worst_error(ColorMethod method, const RenderConfig& rc, int frames, unsigned seed) {
  const PinholeCamera<double> cam = PinholeCamera<double>::logitech_c270();
  MarkerRenderer renderer(cam.width, cam.height, rc);
  DetectorConfig dc;
  dc.method = method;
  MarkerDetector det(cam.width, cam.height, default_markers(), dc);
  Image img(cam.width, cam.height, PixelFormat::rgb8);
  std::vector<RenderedMarker> drawn;
  std::mt19937_64 gen(seed);
  double worst = 0;
  int whole = 0;
  for (int f = 0; f < frames; ++f) {
    renderer.render(cam, random_pose(gen), square_markers(0.06, 0.006), img, &drawn);
    EXPECT_EQ(det.detect(img.view()), Status::ok);
    for (std::size_t i = 0; i < 4; ++i) {
      if (!drawn[i].whole) continue;
      ++whole;
      const Blob& b = det.blobs()[i];
      if (!b.found) return -1;
      worst = std::max(worst,
                       std::hypot(b.u_weighted - drawn[i].uv.x(), b.v_weighted - drawn[i].uv.y()));
    }
  }
  EXPECT_GT(whole,
            2 * frames);  // most markers were whole in the image: the test measured something
  return worst;
}

TEST(MarkerRenderer, DetectedCentresMatchTheDrawnOnesWithinATenthOfAPixel) {
  for (ColorMethod m : {ColorMethod::rgb, ColorMethod::hsv}) {
    const double e = worst_error(m, RenderConfig(), 50, 1);
    RecordProperty(std::string("worst_px_") + to_string(m), std::to_string(e));
    EXPECT_GE(e, 0) << to_string(m) << ": a visible marker was not found";
    EXPECT_LT(e, 0.05) << to_string(m);  // the target is 0.1; measured 0.015
  }
}

TEST(MarkerRenderer, HsvFindsEveryMarkerAtLowBrightnessRgbDoesNot) {
  RenderConfig dark;
  dark.gain = 0.6;
  EXPECT_GE(worst_error(ColorMethod::hsv, dark, 20, 2), 0);
  EXPECT_LT(worst_error(ColorMethod::hsv, dark, 20, 2), 0.15);
  EXPECT_EQ(worst_error(ColorMethod::rgb, dark, 20, 2), -1);  // 255 · 0.6 is 102 off: lost
}

TEST(MarkerRenderer, NoiseAndBlurCostAccuracyNotDetection) {
  RenderConfig noisy;
  noisy.noise = 4;
  const double e_noise = worst_error(ColorMethod::hsv, noisy, 20, 3);
  EXPECT_GE(e_noise, 0);
  EXPECT_LT(e_noise, 0.5);
  RenderConfig blurred;
  blurred.blur_sigma_px = 1.0;
  const double e_blur = worst_error(ColorMethod::hsv, blurred, 20, 3);
  EXPECT_GE(e_blur, 0);
  EXPECT_LT(e_blur, 0.15);  // a symmetric blur keeps the centre
}

TEST(MarkerRenderer, AnOccluderHidesAMarkerAndTheStereoPairIsDrawnFromOneScene) {
  const PinholeCamera<double> cam = PinholeCamera<double>::logitech_c270();
  Pose<double> pose = Pose<double>::Identity();
  pose.translation() = Vec3<double>(0, 0, 0.25);
  std::vector<RenderedMarker> drawn;
  Image img(cam.width, cam.height, PixelFormat::rgb8);
  MarkerRenderer clear(cam.width, cam.height);
  clear.render(cam, pose, square_markers(0.06, 0.006), img, &drawn);
  RenderConfig rc;  // a box over marker 0 (red)
  rc.occluder_u0 = static_cast<int>(drawn[0].uv.x()) - 15;
  rc.occluder_u1 = static_cast<int>(drawn[0].uv.x()) + 15;
  rc.occluder_v0 = static_cast<int>(drawn[0].uv.y()) - 15;
  rc.occluder_v1 = static_cast<int>(drawn[0].uv.y()) + 15;
  MarkerRenderer occluded(cam.width, cam.height, rc);
  occluded.render(cam, pose, square_markers(0.06, 0.006), img, &drawn);
  MarkerDetector det(cam.width, cam.height, default_markers());
  ASSERT_EQ(det.detect(img.view()), Status::ok);
  EXPECT_FALSE(det.blobs()[0].found);
  EXPECT_TRUE(det.blobs()[1].found && det.blobs()[2].found && det.blobs()[3].found);
  // Stereo: the left and right discs are the rig's projections of the same markers (an ideal
  // camera, so that disparity is f b / Z exactly).
  PinholeCamera<double> ideal = cam;
  ideal.distortion = PinholeCamera<double>().distortion;
  const StereoRig<double> rig = StereoRig<double>::parallel(0.12);
  Image l(cam.width, cam.height, PixelFormat::rgb8), r(cam.width, cam.height, PixelFormat::rgb8);
  std::vector<RenderedMarker> dl, dr;
  clear.render_stereo(ideal, ideal, rig, pose, square_markers(0.06, 0.006), l, r, &dl, &dr);
  for (std::size_t i = 0; i < 4; ++i) {
    const Vec3<double> p = pose * square_markers(0.06, 0.006)[i].position;
    EXPECT_NEAR(dl[i].uv.x() - dr[i].uv.x(), ideal.fx * 0.12 / p.z(), 1e-9);  // disparity f b / Z
    EXPECT_NEAR(dl[i].uv.y(), dr[i].uv.y(), 1e-9);
  }
  EXPECT_THROW(clear.render(cam, pose, {}, l = Image(10, 10, PixelFormat::rgb8)),
               std::invalid_argument);
  RenderConfig bad;
  bad.gain = -1;
  EXPECT_THROW(MarkerRenderer(10, 10, bad), std::invalid_argument);
}

}  // namespace

// The noise is what RenderConfig says: on a flat background (no texture, no marker) of grey
// 100 the pixel values have mean 100 and σ = `noise` (to 2 %, over 3 frames of 320 × 240 × 3
// values), every frame differs, and two renderers with the same seed draw the same frames.
TEST(MarkerRenderer, NoiseHasTheStatedSigmaAndIsFreshEveryFrame) {
  const PinholeCamera<double> cam = PinholeCamera<double>::logitech_c270();
  RenderConfig rc;
  rc.texture = 0;
  rc.background = 100;
  rc.noise = 6;
  rc.seed = 7;
  MarkerRenderer a(cam.width, cam.height, rc), b(cam.width, cam.height, rc);
  Image ia(cam.width, cam.height, PixelFormat::rgb8), ib(cam.width, cam.height, PixelFormat::rgb8);
  std::vector<std::uint8_t> previous;
  const std::vector<Marker> none;
  double sum = 0, sq = 0;
  long n = 0;
  for (int frame = 0; frame < 3; ++frame) {
    a.render(cam, Pose<double>::Identity(), none, ia);
    b.render(cam, Pose<double>::Identity(), none, ib);
    EXPECT_EQ(ia.pixels, ib.pixels);
    if (frame > 0) {
      EXPECT_NE(ia.pixels, previous);
    }
    previous = ia.pixels;
    for (std::uint8_t p : ia.pixels) {
      sum += p;
      sq += (p - 100.0) * (p - 100.0);
      ++n;
    }
  }
  EXPECT_NEAR(sum / n, 100.0, 0.05);
  // Rounding to integers adds 1/12 grey level² of variance.
  EXPECT_NEAR(std::sqrt(sq / n - 1.0 / 12), 6.0, 0.12);
}

namespace {

/// The separable Gaussian of σ `s` (taps to ⌈3σ⌉, edges clamped) of one channel of `img`,
/// over the whole image: the reference the renderer's blur around the discs is checked on.
std::vector<double> whole_image_blur(const parallax::vision::Image& img, int ch, double s) {
  const int r = static_cast<int>(std::ceil(3 * s)), w = img.width, h = img.height;
  std::vector<double> k(static_cast<std::size_t>(2 * r + 1)), rows(std::size_t(w) * h),
      out(rows.size());
  double sum = 0;
  for (int i = -r; i <= r; ++i) sum += k[std::size_t(i + r)] = std::exp(-0.5 * i * i / (s * s));
  for (double& x : k) x /= sum;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      double a = 0;
      for (int i = -r; i <= r; ++i)
        a += k[std::size_t(i + r)] * img.view().row(v)[3 * std::clamp(u + i, 0, w - 1) + ch];
      rows[std::size_t(v) * w + u] = a;
    }
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      double a = 0;
      for (int i = -r; i <= r; ++i)
        a += k[std::size_t(i + r)] * rows[std::size_t(std::clamp(v + i, 0, h - 1)) * w + u];
      out[std::size_t(v) * w + u] = a;
    }
  return out;
}

/// The largest difference [grey levels] between `blurred` and the whole-image blur of `sharp`.
double worst_against_whole_blur(const parallax::vision::Image& sharp,
                                const parallax::vision::Image& blurred, double s) {
  double worst = 0;
  for (int ch = 0; ch < 3; ++ch) {
    const std::vector<double> ref = whole_image_blur(sharp, ch, s);
    for (std::size_t k = 0; k < ref.size(); ++k)
      worst = std::max(worst, std::abs(ref[k] - blurred.pixels[3 * k + std::size_t(ch)]));
  }
  return worst;
}

}  // namespace

// The renderer blurs only around what it drew (the background is blurred once): each frame
// of a target moving across the image, with an occluder, is the whole-image blur of the
// unblurred frame (to 1 grey level: the reference blurs the rounded frame), and the same
// bytes as a renderer made for that one frame (nothing of the last frame stays behind).
TEST(MarkerRenderer, ABlurredFrameIsTheWholeImageBlurAndKeepsNothingOfTheLastOne) {
  const PinholeCamera<double> cam = PinholeCamera<double>::logitech_c270();
  RenderConfig sharp;
  sharp.occluder_u0 = 300;
  sharp.occluder_u1 = 340;
  sharp.occluder_v0 = 200;
  sharp.occluder_v1 = 260;
  RenderConfig blurred = sharp;
  blurred.blur_sigma_px = 1.7;
  MarkerRenderer a(cam.width, cam.height, sharp), b(cam.width, cam.height, blurred);
  Image ia(cam.width, cam.height, PixelFormat::rgb8), ib(cam.width, cam.height, PixelFormat::rgb8),
      fresh(cam.width, cam.height, PixelFormat::rgb8);
  std::vector<RenderedMarker> drawn;
  int far_from_background = 0;
  for (int frame = 0; frame < 6; ++frame) {
    Pose<double> pose = Pose<double>::Identity();
    pose.translation() = Vec3<double>(-0.05 + 0.02 * frame, 0.02 * (frame % 3 - 1), 0.25);
    const std::vector<Marker> markers = square_markers(0.06, 0.006 + 0.002 * frame);
    a.render(cam, pose, markers, ia);
    b.render(cam, pose, markers, ib, &drawn);
    MarkerRenderer once(cam.width, cam.height, blurred);
    once.render(cam, pose, markers, fresh);
    EXPECT_EQ(ib.pixels, fresh.pixels) << "frame " << frame;
    EXPECT_LE(worst_against_whole_blur(ia, ib, blurred.blur_sigma_px), 1.0) << "frame " << frame;
    for (const RenderedMarker& m : drawn) far_from_background += m.visible;
  }
  EXPECT_EQ(far_from_background, 24);  // every disc was in the image: the test saw them
  // On a flat white background the occluder's frame has whole grey levels before the blur, so
  // the reference is exact and each pixel is it rounded (to 0.5): a blur cut short by one tap
  // around the occluder (0.0044 of 195 grey levels) would fail this.
  RenderConfig flat = blurred;
  flat.texture = 0;
  flat.background = 255;
  flat.blur_sigma_px = 1.0;
  RenderConfig flat_sharp = flat;
  flat_sharp.blur_sigma_px = 0;
  MarkerRenderer c(cam.width, cam.height, flat), d(cam.width, cam.height, flat_sharp);
  c.render(cam, Pose<double>::Identity(), {}, ib);
  d.render(cam, Pose<double>::Identity(), {}, ia);
  const double worst = worst_against_whole_blur(ia, ib, flat.blur_sigma_px);
  EXPECT_LE(worst, 0.5 + 1e-9);
  EXPECT_GT(worst, 0.1);  // the blur made fractions: the rounding bound was tested
}
