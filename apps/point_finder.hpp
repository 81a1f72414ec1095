// The four image points of one camera's images, from the colour markers or from AprilTags:
// parallax_vision's recorded and live sources and parallax_servo_node's images.
#pragma once
#include <cmath>
#include <memory>
#include <parallax/vision/markers.hpp>
#include <vector>
#ifdef PARALLAX_HAVE_APRILTAG
#include <array>
#include <parallax/vision/apriltag.hpp>
#endif

namespace lab {

using namespace parallax;

class PointFinder {
 public:
  /// The colour markers, in point order (the first four are the points).
  PointFinder(std::vector<vision::MarkerColor> markers, vision::DetectorConfig config)
      : colors_(std::move(markers)), markers_cfg_(config) {}
#ifdef PARALLAX_HAVE_APRILTAG
  /// AprilTags of `family`, `target` naming which point is which.
  PointFinder(vision::TagFamily family, const vision::TagTarget<4>& target)
      : tag_target_(target), tags_(true) {
    vision::TagDetectorConfig c;
    c.family = family;
    tag_detector_ = std::make_unique<vision::TagDetector>(c);
  }
#endif

  /// Null if `view` can be searched, else why not (static text): colour markers need colour.
  const char* refusal(const vision::ImageView& view) const noexcept {
    return !tags_ && view.format == vision::PixelFormat::gray8
               ? "mono8: colour markers need rgb8 or bgr8"
               : nullptr;
  }

  /// uv[i] and found[i] of point i; false if the detector refused the image. The marker
  /// detector is sized for the largest image seen (a larger one re-sizes it, allocating).
  bool find(const vision::ImageView& view, double uv[4][2], bool found[4]) {
    for (int i = 0; i < 4; ++i) found[i] = false;
#ifdef PARALLAX_HAVE_APRILTAG
    if (tags_) {
      if (tag_detector_->detect(view) != Status::ok) return false;
      PixelPoints<double, 4> px;
      std::array<bool, 4> f;
      (void)vision::tag_pixels<4>(tag_detector_->detections(), tag_target_, px, f);
      for (int i = 0; i < 4; ++i) {
        found[i] = f[static_cast<std::size_t>(i)];
        uv[i][0] = px(0, i);
        uv[i][1] = px(1, i);
      }
      return true;
    }
#endif
    if (!markers_ || view.width > max_w_ || view.height > max_h_) {
      max_w_ = view.width;
      max_h_ = view.height;
      markers_ = std::make_unique<vision::MarkerDetector>(max_w_, max_h_, colors_, markers_cfg_);
    }
    if (markers_->detect(view) != Status::ok) return false;
    for (int i = 0; i < 4; ++i) {
      const vision::Blob& b = markers_->blobs()[static_cast<std::size_t>(i)];
      found[i] = b.found && std::isfinite(b.u_weighted) && std::isfinite(b.v_weighted);
      uv[i][0] = b.u_weighted;
      uv[i][1] = b.v_weighted;
    }
    return true;
  }

 private:
  std::vector<vision::MarkerColor> colors_;
  vision::DetectorConfig markers_cfg_;
  std::unique_ptr<vision::MarkerDetector> markers_;
  int max_w_ = 0, max_h_ = 0;
#ifdef PARALLAX_HAVE_APRILTAG
  std::unique_ptr<vision::TagDetector> tag_detector_;
  vision::TagTarget<4> tag_target_;
#endif
  bool tags_ = false;
};

}  // namespace lab
