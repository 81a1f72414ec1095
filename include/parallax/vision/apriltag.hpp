/// @file
/// AprilTag targets (the optional component `parallax::apriltag`, on the AprilTag library,
/// Debian: libapriltag-dev; not in any umbrella): `TagDetector` finds the tags of one family
/// in an `ImageView`, each with its id, its centre and its four corners in the library's own
/// order, refined to sub-pixel by the library's edge refinement; `tag_pixels` turns the tags
/// into the servo's N image points, the tag id selecting which point is which — the four
/// corners of one tag, or the centres of N tags.
///
/// Status and allocation: `detect` is `noexcept` and gives a `Status` (invalid_argument for a
/// bad view). The grey copy of the image is a buffer reused from frame to frame, so a frame of
/// an unchanged size costs Parallax no allocation; the AprilTag library itself allocates
/// inside every detection (its quads, its clusters, its result list), which Parallax cannot
/// avoid. The detections are copied into a vector reserved for `max_tags`; tags beyond it are
/// dropped (`dropped()` counts them).
#pragma once

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagStandard41h12.h>
}

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallax/camera/features.hpp"
#include "parallax/core/types.hpp"
#include "parallax/vision/image.hpp"

namespace parallax::vision {

/// The tag families offered (those Debian's libapriltag-dev ships that labs print most).
enum class TagFamily : std::uint8_t { tag36h11, tag25h9, tag16h5, tagStandard41h12 };

constexpr const char* to_string(TagFamily f) noexcept {
  switch (f) {
    case TagFamily::tag36h11:
      return "tag36h11";
    case TagFamily::tag25h9:
      return "tag25h9";
    case TagFamily::tag16h5:
      return "tag16h5";
    case TagFamily::tagStandard41h12:
      return "tagStandard41h12";
  }
  return "?";
}

/// `name` as a family; false if it names none.
inline bool parse_tag_family(const std::string& name, TagFamily* out) noexcept {
  for (TagFamily f :
       {TagFamily::tag36h11, TagFamily::tag25h9, TagFamily::tag16h5, TagFamily::tagStandard41h12}) {
    if (name == to_string(f)) {
      *out = f;
      return true;
    }
  }
  return false;
}

/// The detector's parameters, the AprilTag library's own (its defaults but `max_hamming`).
struct TagDetectorConfig {
  TagFamily family = TagFamily::tag36h11;
  float decimate = 2.0f;  ///< quads found on an image this many times smaller (≥ 1)
  float sigma = 0.0f;     ///< Gaussian blur before segmentation [px] (≥ 0; 0.8 for noisy images)
  bool refine_edges = true;         ///< snap the quad's edges to the image gradient (sub-pixel)
  double decode_sharpening = 0.25;  ///< sharpening of the decoded bits (≥ 0)
  int threads = 1;                  ///< the library's worker threads (≥ 1)
  int max_hamming = 1;              ///< bit errors corrected (0–2; more costs memory)
  std::size_t max_tags = 64;        ///< detections kept per frame

  void validate() const {
    if (!(decimate >= 1.0f && std::isfinite(decimate)))
      throw std::invalid_argument("parallax::vision::TagDetectorConfig: decimate must be ≥ 1");
    if (!(sigma >= 0.0f && std::isfinite(sigma)))
      throw std::invalid_argument("parallax::vision::TagDetectorConfig: sigma must be ≥ 0 px");
    if (!(decode_sharpening >= 0 && std::isfinite(decode_sharpening)))
      throw std::invalid_argument(
          "parallax::vision::TagDetectorConfig: decode_sharpening must be ≥ 0");
    if (threads < 1 || threads > 64)
      throw std::invalid_argument(
          "parallax::vision::TagDetectorConfig: threads must be in [1, 64]");
    if (max_hamming < 0 || max_hamming > 2)
      throw std::invalid_argument(
          "parallax::vision::TagDetectorConfig: max_hamming must be in [0, 2]");
    if (max_tags < 1 || max_tags > 4096)
      throw std::invalid_argument(
          "parallax::vision::TagDetectorConfig: max_tags must be in [1, 4096]");
  }
};

/// One detected tag, in pixels, in the pixel convention of docs/conventions.md (the centre of
/// the top-left pixel is (0, 0)). The AprilTag library's own coordinates put that centre at
/// (0.5, 0.5); `TagDetector` subtracts the half pixel (measured: docs/vision.md).
struct TagDetection {
  int id = -1;
  int hamming = 0;             ///< bits corrected
  double decision_margin = 0;  ///< the library's decoding quality (larger is better)
  Vec2<double> center = Vec2<double>::Zero();
  /// The corners of the black border in the library's order, which wraps counter-clockwise
  /// as seen in the image: the tag's bottom-left, bottom-right, top-right and top-left corner
  /// as printed (python3-apriltag's "lb-rb-rt-lt").
  std::array<Vec2<double>, 4> corners{};
};

/// The AprilTag detector over one family. Not copyable (it owns the library's detector).
class TagDetector {
 public:
  explicit TagDetector(const TagDetectorConfig& config = {}) : config_(config) {
    config_.validate();
    family_ = create_family(config_.family);
    td_ = apriltag_detector_create();
    if (family_ == nullptr || td_ == nullptr) {
      release();
      throw std::runtime_error(
          "parallax::vision::TagDetector: the AprilTag library failed to "
          "create its detector");
    }
    apriltag_detector_add_family_bits(td_, family_, config_.max_hamming);
    td_->quad_decimate = config_.decimate;
    td_->quad_sigma = config_.sigma;
    td_->refine_edges = config_.refine_edges;
    td_->decode_sharpening = config_.decode_sharpening;
    td_->nthreads = config_.threads;
    detections_.reserve(config_.max_tags);
  }
  ~TagDetector() { release(); }
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  /// Detects the tags in `image` (grey, RGB or BGR): ok, invalid_argument for a bad view
  /// (nothing detected), or degenerate if the library returned nothing (out of memory).
  Status detect(const ImageView& image) noexcept {
    detections_.clear();
    dropped_ = 0;
    if (image.check() != Status::ok) return Status::invalid_argument;
    const std::size_t w = static_cast<std::size_t>(image.width);
    const std::size_t h = static_cast<std::size_t>(image.height);
    if (grey_.size() < w * h) {
      try {
        grey_.resize(w * h);
      } catch (...) {
        return Status::degenerate;
      }
    }
    for (int v = 0; v < image.height; ++v) {
      const std::uint8_t* src = image.row(v);
      std::uint8_t* dst = grey_.data() + static_cast<std::size_t>(v) * w;
      if (image.format == PixelFormat::gray8) {
        for (std::size_t u = 0; u < w; ++u) dst[u] = src[u];
      } else {
        // ITU-R BT.601 luma, as OpenCV's and PIL's RGB → grey, in integers (weights / 1024).
        const int r = image.format == PixelFormat::rgb8 ? 0 : 2, b = 2 - r;
        for (std::size_t u = 0; u < w; ++u) {
          const std::uint8_t* p = src + 3 * u;
          dst[u] = static_cast<std::uint8_t>((306 * p[r] + 601 * p[1] + 117 * p[b] + 512) >> 10);
        }
      }
    }
    image_u8_t im{image.width, image.height, image.width, grey_.data()};
    zarray_t* found = apriltag_detector_detect(td_, &im);
    if (found == nullptr) return Status::degenerate;
    const int n = zarray_size(found);
    for (int i = 0; i < n; ++i) {
      apriltag_detection_t* d = nullptr;
      zarray_get(found, i, &d);
      if (detections_.size() == config_.max_tags) {
        ++dropped_;
        continue;
      }
      TagDetection t;
      t.id = d->id;
      t.hamming = d->hamming;
      t.decision_margin = d->decision_margin;
      // The library's pixel centres are at +0.5: to this library's convention.
      t.center = Vec2<double>(d->c[0] - 0.5, d->c[1] - 0.5);
      for (int k = 0; k < 4; ++k)
        t.corners[static_cast<std::size_t>(k)] = {d->p[k][0] - 0.5, d->p[k][1] - 0.5};
      detections_.push_back(t);  // within the reserved capacity: no allocation
    }
    apriltag_detections_destroy(found);
    return Status::ok;
  }

  /// The tags of the last `detect`, in the library's order.
  const std::vector<TagDetection>& detections() const noexcept { return detections_; }
  /// Tags of the last `detect` beyond `max_tags`, not kept.
  int dropped() const noexcept { return dropped_; }
  const TagDetectorConfig& config() const noexcept { return config_; }

 private:
  static apriltag_family_t* create_family(TagFamily f) noexcept {
    switch (f) {
      case TagFamily::tag36h11:
        return tag36h11_create();
      case TagFamily::tag25h9:
        return tag25h9_create();
      case TagFamily::tag16h5:
        return tag16h5_create();
      case TagFamily::tagStandard41h12:
        return tagStandard41h12_create();
    }
    return nullptr;
  }
  void release() noexcept {
    if (td_ != nullptr) apriltag_detector_destroy(td_);
    td_ = nullptr;
    if (family_ == nullptr) return;
    switch (config_.family) {
      case TagFamily::tag36h11:
        tag36h11_destroy(family_);
        break;
      case TagFamily::tag25h9:
        tag25h9_destroy(family_);
        break;
      case TagFamily::tag16h5:
        tag16h5_destroy(family_);
        break;
      case TagFamily::tagStandard41h12:
        tagStandard41h12_destroy(family_);
        break;
    }
    family_ = nullptr;
  }

  TagDetectorConfig config_;
  apriltag_family_t* family_ = nullptr;
  apriltag_detector_t* td_ = nullptr;
  std::vector<std::uint8_t> grey_;
  std::vector<TagDetection> detections_;
  int dropped_ = 0;
};

/// Which tag gives which of the servo's N image points.
template <int N>
struct TagTarget {
  /// The four corners of one tag (N = 4), in the library's corner order; or
  bool corners_of_one = true;
  int id = 0;  ///< the tag, when `corners_of_one`
  /// the centres of N tags: point i is the centre of tag ids[i].
  std::array<int, static_cast<std::size_t>(N)> ids{};

  /// Corners of tag `id` as points 0–3.
  static TagTarget corners(int id) {
    static_assert(N == 4, "parallax::vision::TagTarget: a tag has four corners");
    TagTarget t;
    t.corners_of_one = true;
    t.id = id;
    return t;
  }
  /// The centres of the tags `ids`, in that order.
  static TagTarget centres(const std::array<int, static_cast<std::size_t>(N)>& ids) {
    TagTarget t;
    t.corners_of_one = false;
    t.ids = ids;
    return t;
  }
};

/// The N image points of `target` from `tags` (a detector's `detections()`): `found[i]` false
/// and the point NaN when its tag is not among them. A tag id seen twice (two prints of one
/// tag) is ambiguous: its points are not found. Returns ok when all N are found, else
/// stale_input.
template <int N>
Status tag_pixels(const std::vector<TagDetection>& tags, const TagTarget<N>& target,
                  PixelPoints<double, N>& uv,
                  std::array<bool, static_cast<std::size_t>(N)>& found) noexcept {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  uv.setConstant(nan);
  found.fill(false);
  // The one detection of `id`, or null (none, or two).
  auto only = [&](int id) -> const TagDetection* {
    const TagDetection* hit = nullptr;
    for (const TagDetection& t : tags) {
      if (t.id != id) continue;
      if (hit != nullptr) return nullptr;
      hit = &t;
    }
    return hit;
  };
  if (target.corners_of_one) {
    const TagDetection* t = only(target.id);
    if (t != nullptr)
      for (int i = 0; i < N && i < 4; ++i) {
        uv.col(i) = t->corners[static_cast<std::size_t>(i)];
        found[static_cast<std::size_t>(i)] = true;
      }
  } else {
    for (int i = 0; i < N; ++i) {
      const TagDetection* t = only(target.ids[static_cast<std::size_t>(i)]);
      if (t == nullptr) continue;
      uv.col(i) = t->center;
      found[static_cast<std::size_t>(i)] = true;
    }
  }
  for (bool f : found)
    if (!f) return Status::stale_input;
  return Status::ok;
}

}  // namespace parallax::vision
