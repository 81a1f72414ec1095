/// @file
/// Colour-marker detection (thesis §5.5, eqs 5.1–5.2): each pixel is tested against
/// every marker colour (RGB tolerance or HSV band, `color.hpp`), the pixels that pass are
/// grouped into 8-connected components by a one-pass run-length labelling, and per marker the
/// **largest** component is kept — a stray pixel or a smaller blob of the same colour elsewhere
/// does not pull the centroid. Per marker it reports the centroid of eqs 5.1–5.2 (the mean of
/// the component's pixel coordinates), a chroma-weighted sub-pixel variant, the area and the
/// bounding box; a marker not found is `found = false` with NaN coordinates, never (0, 0).
///
/// O(pixels) per frame and no allocation after construction: the run and label buffers are
/// sized there for the largest frame and a label budget (`Config::max_labels`); a frame that
/// needs more labels (noise everywhere) gives `saturated` and no marker, not a half answer.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallax/core/types.hpp"
#include "parallax/vision/color.hpp"
#include "parallax/vision/image.hpp"

namespace parallax::vision {

/// One marker in one image. Pixel convention: image.hpp (centre of the top-left pixel (0, 0)).
struct Blob {
  bool found = false;
  double u = std::numeric_limits<double>::quiet_NaN();  ///< eq 5.1 [px]
  double v = std::numeric_limits<double>::quiet_NaN();  ///< eq 5.2 [px]
  /// The same means weighted by each pixel's chroma (max − min of R, G, B) over the
  /// component's box widened by 2 px, every pixel of the marker's hue counted: an edge pixel
  /// the marker covers in part, blended with the background, counts in proportion [px].
  double u_weighted = std::numeric_limits<double>::quiet_NaN();
  double v_weighted = std::numeric_limits<double>::quiet_NaN();
  int area = 0;                                      ///< pixels in the component
  int u_min = 0, v_min = 0, u_max = -1, v_max = -1;  ///< bounding box, inclusive [px]
};

/// How a `MarkerDetector` classifies and groups pixels.
struct DetectorConfig {
  ColorMethod method = ColorMethod::hsv;
  int min_area = 1;  ///< a component smaller than this [px] is not a marker
  /// Provisional labels one frame may use (one per run of marker pixels that touches no
  /// earlier run); beyond it the frame gives `saturated`. 48 bytes each.
  int max_labels = 1 << 16;
};

/// Finds up to 255 markers of given colours in 8-bit RGB, BGR (or grey: nothing is found)
/// images no larger than the size given at construction.
class MarkerDetector {
 public:
  using Config = DetectorConfig;

  MarkerDetector(int max_width, int max_height, std::vector<MarkerColor> colors, Config config = {})
      : colors_(std::move(colors)),
        config_(config),
        max_width_(max_width),
        max_height_(max_height) {
    if (max_width <= 0 || max_height <= 0 || max_width > (1 << 15) || max_height > (1 << 15))
      throw std::invalid_argument(
          "parallax::vision::MarkerDetector: the image size must be in [1, 32768]");
    if (colors_.empty() || colors_.size() > 255)
      throw std::invalid_argument(
          "parallax::vision::MarkerDetector: between 1 and 255 marker colours");
    if (config_.min_area < 1)
      throw std::invalid_argument("parallax::vision::MarkerDetector: min_area must be >= 1");
    if (config_.max_labels < 1)
      throw std::invalid_argument("parallax::vision::MarkerDetector: max_labels must be >= 1");
    for (const MarkerColor& c : colors_) tests_.emplace_back(c, config_.method);  // validates
    value_floor_ = 255;
    saturation_floor_ = 1000;
    for (const ColorTest& t : tests_) {
      value_floor_ = std::min(value_floor_, t.value_floor());
      saturation_floor_ = std::min(saturation_floor_, t.saturation_floor_permille());
    }
    // A row holds at most one run per pixel (colours alternating without a gap).
    prev_.resize(static_cast<std::size_t>(max_width) + 1);
    candidate_.resize(static_cast<std::size_t>(max_width));
    cur_.resize(static_cast<std::size_t>(max_width) + 1);
    labels_.resize(static_cast<std::size_t>(config_.max_labels));
    blobs_.resize(colors_.size());
    best_.resize(colors_.size());
  }

  const std::vector<MarkerColor>& colors() const noexcept { return colors_; }
  const Config& config() const noexcept { return config_; }
  /// The last frame's result, one per colour in the constructor's order.
  const std::vector<Blob>& blobs() const noexcept { return blobs_; }

  /// Detects every marker in `image`. ok (`blobs()` says which were found); invalid_argument
  /// for an invalid view or one larger than the constructor's size; saturated when the frame
  /// needs more than `max_labels` labels. On anything but ok no marker is found.
  Status detect(const ImageView& image) noexcept {
    for (Blob& b : blobs_) b = Blob();
    if (image.check() != Status::ok || image.width > max_width_ || image.height > max_height_)
      return Status::invalid_argument;
    if (image.format == PixelFormat::gray8) return Status::ok;  // no colour, no marker
    const int ri = image.format == PixelFormat::rgb8 ? 0 : 2, bi = 2 - ri;
    int n_labels = 0, n_prev = 0;
    for (int v = 0; v < image.height; ++v) {
      const std::uint8_t* p = image.row(v);
      int n_cur = 0, u = 0;
      int k0 = 0;  // the first run of the row above that a run from here on can still touch
      const bool screened = screen_row(p, image.width);
      // Runs of one class along the row.
      while (u < image.width) {
        if (screened) {  // past the pixels that fail every floor, eight at a time
          std::uint64_t word;
          while (u + 8 <= image.width &&
                 (std::memcpy(&word, &candidate_[static_cast<std::size_t>(u)], 8), word == 0))
            u += 8;
          while (u < image.width && !candidate_[static_cast<std::size_t>(u)]) ++u;
          if (u >= image.width) break;
        }
        const std::uint8_t* q = p + 3 * u;
        const int cls = classify(q[ri], q[1], q[bi]);
        if (cls == 0) {
          ++u;
          continue;
        }
        Run& run = cur_[static_cast<std::size_t>(n_cur++)];
        run.u0 = u;
        run.cls = cls;
        run.label = -1;
        Label acc{};
        do {
          const std::uint8_t* s = p + 3 * u;
          const int w = chroma(s[0], s[1], s[2]);
          acc.count += 1;
          acc.sum_u += u;
          acc.sum_w += w;
          acc.sum_wu += static_cast<double>(w) * u;
          ++u;
        } while (u < image.width && classify(p[3 * u + ri], p[3 * u + 1], p[3 * u + bi]) == cls);
        run.u1 = u - 1;
        acc.sum_v = static_cast<double>(acc.count) * v;
        acc.sum_wv = acc.sum_w * v;
        acc.u_min = run.u0;
        acc.u_max = run.u1;
        acc.v_min = acc.v_max = v;
        // 8-connected to a run of the row above: overlapping columns widened by one. Runs of
        // the row above wholly left of this one touch no later run either: skipped for good,
        // so a row costs O(its runs + the runs above), not their product.
        while (k0 < n_prev && prev_[static_cast<std::size_t>(k0)].u1 < run.u0 - 1) ++k0;
        for (int k = k0; k < n_prev; ++k) {
          const Run& a = prev_[static_cast<std::size_t>(k)];
          if (a.u0 > run.u1 + 1) break;
          if (a.cls != cls) continue;
          const int ra = find(a.label);
          if (run.label < 0) {
            run.label = ra;
          } else {
            const int rb = find(run.label);
            if (ra != rb) unite(ra, rb);
            run.label = find(run.label);
          }
        }
        if (run.label < 0) {
          if (n_labels >= config_.max_labels) return saturate();
          Label& fresh = labels_[static_cast<std::size_t>(n_labels)];
          fresh = Label{};
          fresh.parent = n_labels;
          fresh.cls = cls;
          run.label = n_labels++;
        }
        merge(labels_[static_cast<std::size_t>(find(run.label))], acc);
      }
      std::swap(prev_, cur_);
      n_prev = n_cur;
    }
    // The largest component per colour (ties: the first labelled, i.e. topmost).
    for (std::size_t c = 0; c < best_.size(); ++c) best_[c] = -1;
    for (int l = 0; l < n_labels; ++l) {
      if (labels_[static_cast<std::size_t>(l)].parent != l) continue;
      const Label& lab = labels_[static_cast<std::size_t>(l)];
      const std::size_t c = static_cast<std::size_t>(lab.cls - 1);
      if (lab.count < config_.min_area) continue;
      if (best_[c] < 0 || lab.count > labels_[static_cast<std::size_t>(best_[c])].count)
        best_[c] = l;
    }
    for (std::size_t c = 0; c < best_.size(); ++c) {
      if (best_[c] < 0) continue;
      const Label& lab = labels_[static_cast<std::size_t>(best_[c])];
      Blob& b = blobs_[c];
      b.found = true;
      b.area = static_cast<int>(lab.count);
      b.u = lab.sum_u / static_cast<double>(lab.count);
      b.v = lab.sum_v / static_cast<double>(lab.count);
      refine(image, c, lab, b);
      b.u_min = lab.u_min;
      b.u_max = lab.u_max;
      b.v_min = lab.v_min;
      b.v_max = lab.v_max;
    }
    return Status::ok;
  }

 private:
  struct Run {
    int u0, u1, label, cls;
  };
  /// A provisional label: union–find parent, and (at a root) its component's sums.
  struct Label {
    int parent = 0;
    int cls = 0;
    long long count = 0;
    double sum_u = 0, sum_v = 0, sum_w = 0, sum_wu = 0, sum_wv = 0;
    int u_min = std::numeric_limits<int>::max(), u_max = -1;
    int v_min = std::numeric_limits<int>::max(), v_max = -1;
  };

  /// max(r, g, b) and, in `mn`, min(r, g, b), by sign masks rather than compares: a compiler
  /// turns std::max of noisy bytes into a branch, which the grey background mispredicts every
  /// other pixel.
  static int max_min(int r, int g, int b, int& mn) noexcept {
    const int d = r - g, s = d & (d >> 31);  // s = min(r − g, 0)
    const int hi = r - s, lo = g + s;        // max(r, g), min(r, g)
    const int e = hi - b, f = lo - b;
    mn = b + (f & (f >> 31));
    return hi - (e & (e >> 31));
  }
  /// 1 when a pixel of this max and min passes the loosest HSV value and saturation floors of
  /// all colours (a pixel that fails them passes no colour), else 0; branch-free.
  int above_floors(int mx, int mn) const noexcept {
    return (mx >= value_floor_) & ((mx - mn) * 1000 >= saturation_floor_ * mx) & (mx != mn);
  }

  /// HSV: marks in candidate_ the pixels of row `p` that pass `above_floors`, in one
  /// branch-free pass; false (nothing marked) for the RGB test, which has no common floor.
  bool screen_row(const std::uint8_t* __restrict p, int width) noexcept {
    if (config_.method != ColorMethod::hsv) return false;
    std::uint8_t* __restrict c = candidate_.data();
    for (int u = 0; u < width; ++u) {
      int mn;
      const int mx = max_min(p[3 * u], p[3 * u + 1], p[3 * u + 2], mn);
      c[u] = static_cast<std::uint8_t>(above_floors(mx, mn));
    }
    return true;
  }

  /// 0 for no marker, else 1 + the first colour the pixel passes. For HSV the pixel's max,
  /// min and hue are computed once for all colours (the hue only if some colour's value and
  /// saturation floors pass: never for the grey background).
  int classify(int r, int g, int b) const noexcept {
    if (config_.method == ColorMethod::rgb) {
      for (std::size_t c = 0; c < tests_.size(); ++c)
        if (tests_[c].rgb_passes(r, g, b)) return static_cast<int>(c) + 1;
      return 0;
    }
    // The background fails every colour's value or saturation floor: one test for all.
    int mn;
    const int mx = max_min(r, g, b, mn);
    if (!above_floors(mx, mn)) return 0;
    int hue = -1;
    auto lazy_hue = [&] {
      if (hue < 0) hue = hue_decidegrees(r, g, b);
      return hue;
    };
    for (std::size_t c = 0; c < tests_.size(); ++c)
      if (tests_[c].hsv_passes(mx, mx - mn, lazy_hue)) return static_cast<int>(c) + 1;
    return 0;
  }
  static int chroma(int a, int b, int c) noexcept {
    const int mx = a > b ? (a > c ? a : c) : (b > c ? b : c);
    const int mn = a < b ? (a < c ? a : c) : (b < c ? b : c);
    return mx - mn;
  }
  int find(int l) noexcept {
    while (labels_[static_cast<std::size_t>(l)].parent != l) {
      Label& x = labels_[static_cast<std::size_t>(l)];
      x.parent = labels_[static_cast<std::size_t>(x.parent)].parent;  // path halving
      l = x.parent;
    }
    return l;
  }
  static void merge(Label& into, const Label& from) noexcept {
    into.count += from.count;
    into.sum_u += from.sum_u;
    into.sum_v += from.sum_v;
    into.sum_w += from.sum_w;
    into.sum_wu += from.sum_wu;
    into.sum_wv += from.sum_wv;
    into.u_min = std::min(into.u_min, from.u_min);
    into.u_max = std::max(into.u_max, from.u_max);
    into.v_min = std::min(into.v_min, from.v_min);
    into.v_max = std::max(into.v_max, from.v_max);
  }
  /// Joins two roots: the later label under the earlier, its sums moved up.
  void unite(int a, int b) noexcept {
    if (b < a) std::swap(a, b);
    Label& keep = labels_[static_cast<std::size_t>(a)];
    Label& gone = labels_[static_cast<std::size_t>(b)];
    merge(keep, gone);
    gone.parent = a;
  }
  /// The chroma-weighted centroid over the component's bounding box widened by 2 px: every
  /// pixel there whose hue is the marker's counts with its chroma (max − min), the edge pixels
  /// the colour test cut included — so the weights fall continuously to 0 across the edge,
  /// with no threshold step to bias the centre. The background (grey: no chroma) adds nothing.
  /// Falls back to the component's own weighted sums if the box has no weight.
  void refine(const ImageView& image, std::size_t c, const Label& lab, Blob& b) const noexcept {
    const int ri = image.format == PixelFormat::rgb8 ? 0 : 2, bi = 2 - ri;
    const int u0 = std::max(0, lab.u_min - 2), u1 = std::min(image.width - 1, lab.u_max + 2);
    const int v0 = std::max(0, lab.v_min - 2), v1 = std::min(image.height - 1, lab.v_max + 2);
    double sw = 0, su = 0, sv = 0;
    for (int v = v0; v <= v1; ++v) {
      const std::uint8_t* p = image.row(v);
      for (int u = u0; u <= u1; ++u) {
        const std::uint8_t* q = p + 3 * u;
        if (!tests_[c].hue_near(q[ri], q[1], q[bi])) continue;
        const double w = chroma(q[0], q[1], q[2]);
        sw += w;
        su += w * u;
        sv += w * v;
      }
    }
    if (sw > 0) {
      b.u_weighted = su / sw;
      b.v_weighted = sv / sw;
    } else {
      b.u_weighted = lab.sum_w > 0 ? lab.sum_wu / lab.sum_w : b.u;
      b.v_weighted = lab.sum_w > 0 ? lab.sum_wv / lab.sum_w : b.v;
    }
  }

  Status saturate() noexcept {
    for (Blob& b : blobs_) b = Blob();
    return Status::saturated;
  }

  std::vector<MarkerColor> colors_;
  std::vector<ColorTest> tests_;
  Config config_;
  int max_width_, max_height_;
  int value_floor_ = 0, saturation_floor_ = 0;  ///< the loosest HSV floors of all colours
  std::vector<Run> prev_, cur_;
  std::vector<std::uint8_t> candidate_;  ///< per pixel of a row: passes the HSV floors
  std::vector<Label> labels_;
  std::vector<Blob> blobs_;
  std::vector<int> best_;
};

}  // namespace parallax::vision
