/// @file
/// The closed loop fed from images (thesis §5.5–5.6): a `FrontEnd` for
/// `run_closed_loop` that renders every camera frame with `MarkerRenderer` and finds the
/// markers in it with `vision::MarkerDetector`, so a run goes render → detect → predict →
/// servo. The feature pixels are the detector's centroids (chroma-weighted by default, or
/// eqs 5.1–5.2 as printed); a marker not found is an invalid image point. It also keeps the
/// front end's own error against the renderer's ground truth. Not on the control path (it is
/// the simulated camera); allocation-free per frame after the first.
#pragma once

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "parallax/sim/closed_loop.hpp"
#include "parallax/sim/render.hpp"
#include "parallax/vision/marker_set.hpp"
#include "parallax/vision/markers.hpp"

namespace parallax::sim {

/// What the front end saw over a run: its detection error against the rendered centres.
struct FrontEndStats {
  long images = 0;
  long markers_whole = 0;    ///< markers drawn whole inside an image (see `RenderedMarker::whole`)
  long whole_not_found = 0;  ///< of those, not found by the detector
  long found_not_whole = 0;  ///< found though cut by the image border (a biased centroid)
  double mean_error_px = 0;  ///< over the whole markers found: |detected − rendered centre|
  double max_error_px = 0;
  long detector_failures = 0;  ///< frames the detector refused (status other than ok)
};

/// Renders the target's markers into each camera's image and detects them.
class PixelFrontEnd final : public FrontEnd {
 public:
  /// `markers[i]` (target frame) is feature point i and has colour `colors[i]`; `camera` is
  /// every camera of the rig (the simulator's `CameraModel::camera`).
  PixelFrontEnd(const PinholeCamera<double>& camera, std::vector<Marker> markers,
                RenderConfig render = RenderConfig(), vision::DetectorConfig detector = {},
                std::vector<vision::MarkerColor> colors = vision::default_markers(),
                vision::Centroid centroid = vision::Centroid::weighted)
      : camera_(camera),
        markers_(std::move(markers)),
        renderer_(camera.width, camera.height, render),
        detector_(camera.width, camera.height, colors, detector),
        centroid_(centroid) {
    camera_.validate();
    if (markers_.empty() || colors.size() < markers_.size())
      throw std::invalid_argument("parallax::sim::PixelFrontEnd: needs a colour per marker (" +
                                  std::to_string(markers_.size()) + " markers, " +
                                  std::to_string(colors.size()) + " colours)");
    for (vision::Image& im : images_)
      im = vision::Image(camera.width, camera.height, vision::PixelFormat::rgb8);
    for (auto& d : drawn_) d.resize(markers_.size());
  }

  void measure(double, const Pose<double>* camera_T_target, int cameras, int points, double* px,
               bool* valid) override {
    if (cameras < 1 || cameras > 2 || points != static_cast<int>(markers_.size()))
      throw std::invalid_argument("parallax::sim::PixelFrontEnd: the servo has " +
                                  std::to_string(points) + " points per camera, the front end " +
                                  std::to_string(markers_.size()) + " markers");
    for (int k = 0; k < cameras; ++k) {
      const std::size_t ku = static_cast<std::size_t>(k);
      renderer_.render(camera_, camera_T_target[k], markers_, images_[ku], &drawn_[ku]);
      ++stats_.images;
      const bool ok = detector_.detect(images_[ku].view()) == Status::ok;
      if (!ok) ++stats_.detector_failures;
      const std::vector<vision::Blob>& blobs = detector_.blobs();
      for (int i = 0; i < points; ++i) {
        const vision::Blob& b = blobs[static_cast<std::size_t>(i)];
        const RenderedMarker& truth = drawn_[ku][static_cast<std::size_t>(i)];
        const int j = cameras * i + k;  // the simulator's image point order
        const bool found = ok && b.found;
        const double u = centroid_ == vision::Centroid::weighted ? b.u_weighted : b.u;
        const double v = centroid_ == vision::Centroid::weighted ? b.v_weighted : b.v;
        valid[j] = found;
        px[2 * j] = found ? u : 0.0;
        px[2 * j + 1] = found ? v : 0.0;
        if (truth.whole) {
          ++stats_.markers_whole;
          if (!found) {
            ++stats_.whole_not_found;
          } else {
            const double e = std::hypot(u - truth.uv.x(), v - truth.uv.y());
            sum_error_ += e;
            ++n_error_;
            stats_.max_error_px = std::max(stats_.max_error_px, e);
          }
        } else if (found) {
          ++stats_.found_not_whole;
        }
      }
    }
    stats_.mean_error_px = n_error_ ? sum_error_ / static_cast<double>(n_error_) : 0.0;
  }

  const FrontEndStats& stats() const noexcept { return stats_; }
  /// The last image of camera `k` (0: mono or left, 1: right), e.g. to save it.
  const vision::Image& image(int k) const { return images_.at(static_cast<std::size_t>(k)); }

 private:
  PinholeCamera<double> camera_;
  std::vector<Marker> markers_;
  MarkerRenderer renderer_;
  vision::MarkerDetector detector_;
  vision::Centroid centroid_;
  std::array<vision::Image, 2> images_;
  std::array<std::vector<RenderedMarker>, 2> drawn_;
  FrontEndStats stats_;
  double sum_error_ = 0;
  long n_error_ = 0;
};

}  // namespace parallax::sim
