// Detecting 4 colour markers in one frame: Parallax's MarkerDetector (HSV,
// one pass, buffers sized at construction) at the thesis cameras' full 1280 × 720, at 640 × 480
// and at 320 × 240, and — where OpenCV is installed — the same job done the usual OpenCV way in the
// same program on the same frames: cvtColor to HSV, inRange per colour (two ranges for red),
// connectedComponentsWithStats, the largest component's centroid; single thread
// (cv::setNumThreads(1)), output Mats reused across frames. Before timing, both must find every
// marker and agree on each centroid (Parallax's eqs 5.1–5.2 mean against OpenCV's) to 0.5 px;
// the program exits 1 if not. Counters: frames per second on the one core (items_per_second),
// and Parallax's heap allocations per frame (operator new, counted here). Where the AprilTag
// component is built, AprilTag detection on a 640 × 480 frame of four tags beside them (it
// must find all four before timing).
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "parallax/sim/render.hpp"
#include "parallax/vision/markers.hpp"
#include "parallax/vision/pnm.hpp"
#ifdef PARALLAX_HAVE_APRILTAG
#include <algorithm>
#include <cmath>
#include <random>

#include "parallax/vision/apriltag.hpp"
#endif
#ifdef PARALLAX_HAVE_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "parallax/vision/opencv.hpp"
#endif

// ---- operator new counter (Parallax's detector allocates through it, if at all) ----
namespace {
std::atomic<long> g_news{0};
}
void* operator new(std::size_t n) {
  ++g_news;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// GCC 12 reports this replacement pair as mismatched when it inlines it into a caller that
// allocates (a false positive: both sides are malloc/free). It did so only in a build without
// OpenCV (found by building with the optional components disabled).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace parallax;
using namespace parallax::vision;

/// One rendered frame of the four default markers, 6 cm apart, filling about a third of it.
struct Frame {
  Image rgb;
  int width, height;
  Frame(int w, int h) : rgb(w, h, PixelFormat::rgb8), width(w), height(h) {
    PinholeCamera<double> cam;
    cam.fx = cam.fy = 0.9 * w;
    cam.cx = (w - 1) / 2.0;
    cam.cy = (h - 1) / 2.0;
    cam.width = w;
    cam.height = h;
    const std::vector<sim::Marker> m = sim::square_markers(0.06, 0.008);
    Pose<double> pose = Pose<double>::Identity();
    pose.translation() = Vec3<double>(0.004, -0.003, 0.3);
    sim::RenderConfig rc;
    rc.noise = 2;
    sim::MarkerRenderer(w, h, rc).render(cam, pose, m, rgb);
  }
};

const Frame& frame(int which) {
  static const Frame small(320, 240), large(1280, 720), vga(640, 480);
  return which == 0 ? small : (which == 1 ? large : vga);
}

void BM_Detect_Parallax(benchmark::State& state) {
  const Frame& f = frame(static_cast<int>(state.range(0)));
  MarkerDetector det(f.width, f.height, default_markers());
  const ImageView v = f.rgb.view();
  (void)det.detect(v);  // warm
  const long before = g_news.load();
  long frames = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(det.detect(v));
    benchmark::DoNotOptimize(det.blobs().data());
    ++frames;
  }
  state.counters["allocs_per_frame"] =
      frames ? static_cast<double>(g_news.load() - before) / frames : 0;
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::to_string(f.width) + "x" + std::to_string(f.height));
}
BENCHMARK(BM_Detect_Parallax)->Arg(0)->Arg(2)->Arg(1)->Unit(benchmark::kMicrosecond);

// The same detector (default markers, HSV) on the image file named by PARALLAX_BENCH_IMAGE (a
// PPM), registered only when that is set: benchmarks/python_overhead.py times the Python
// binding on the same file against it.
void BM_Detect_ParallaxOnFile(benchmark::State& state, const std::string& path) {
  const Image image = read_pnm(path);
  MarkerDetector det(image.width, image.height, default_markers());
  const ImageView v = image.view();
  if (det.detect(v) != Status::ok) state.SkipWithError("the detector did not take the image");
  for (auto _ : state) {
    benchmark::DoNotOptimize(det.detect(v));
    benchmark::DoNotOptimize(det.blobs().data());
  }
  state.SetLabel(std::to_string(image.width) + "x" + std::to_string(image.height));
}
const bool g_file_benchmark = [] {
  if (const char* path = std::getenv("PARALLAX_BENCH_IMAGE"))
    benchmark::RegisterBenchmark("BM_Detect_ParallaxOnFile", BM_Detect_ParallaxOnFile,
                                 std::string(path))
        ->Unit(benchmark::kMicrosecond);
  return true;
}();

#ifdef PARALLAX_HAVE_APRILTAG
/// A 640 × 480 grey frame with four tag36h11 tags (ids 0–3), each the library's own drawing of
/// its code word scaled to 120 px, on a mid-grey background with noise σ 2.
const Image& tag_frame() {
  static const Image img = [] {
    Image g(640, 480, PixelFormat::gray8, 140);
    apriltag_family_t* fam = tag36h11_create();
    const int at[4][2] = {{100, 60}, {420, 60}, {420, 300}, {100, 300}};
    for (int id = 0; id < 4; ++id) {
      image_u8_t* bm = apriltag_to_image(fam, id);
      for (int v = 0; v < 120; ++v)
        for (int u = 0; u < 120; ++u)
          g.row(at[id][1] + v)[at[id][0] + u] =
              bm->buf[(v * bm->height / 120) * bm->stride + u * bm->width / 120];
      image_u8_destroy(bm);
    }
    tag36h11_destroy(fam);
    std::mt19937 rng(1);
    std::normal_distribution<double> n(0, 2);
    for (std::uint8_t& p : g.pixels)
      p = static_cast<std::uint8_t>(std::clamp(std::lround(p + n(rng)), 0L, 255L));
    return g;
  }();
  return img;
}

/// AprilTag detection (tag36h11, one thread) on the 640 × 480 tag frame, at the library's
/// default decimation 2 (Arg 2) and at full resolution (Arg 1). No allocation counter: the
/// AprilTag library allocates with C's malloc, which the operator new counter does not see.
void BM_Detect_AprilTag(benchmark::State& state) {
  TagDetectorConfig c;
  c.decimate = static_cast<float>(state.range(0));
  TagDetector det(c);
  const ImageView v = tag_frame().view();
  (void)det.detect(v);
  for (auto _ : state) benchmark::DoNotOptimize(det.detect(v));
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("640x480, decimate " + std::to_string(state.range(0)));
}
BENCHMARK(BM_Detect_AprilTag)->Arg(2)->Arg(1)->Unit(benchmark::kMicrosecond);
#endif

#ifdef PARALLAX_HAVE_OPENCV
/// The usual OpenCV pipeline, its Mats kept across frames.
struct OpenCvDetector {
  cv::Mat hsv, mask, mask2, labels, stats, centroids;
  struct Range {
    cv::Scalar lo, hi, lo2, hi2;
    bool two;
  };
  std::vector<Range> ranges;
  OpenCvDetector() {
    // The same bands as MarkerColor's defaults: hue ± 20°, S ≥ 0.5, V ≥ 0.15, in OpenCV's 8-bit
    // HSV (H in degrees / 2, S and V in 0…255).
    const double s = 0.5 * 255, v = 0.15 * 255;
    ranges.push_back({{0, s, v}, {10, 255, 255}, {170, s, v}, {180, 255, 255}, true});  // red
    ranges.push_back({{50, s, v}, {70, 255, 255}, {}, {}, false});                      // green
    ranges.push_back({{110, s, v}, {130, 255, 255}, {}, {}, false});                    // blue
    ranges.push_back({{20, s, v}, {40, 255, 255}, {}, {}, false});                      // yellow
  }
  /// Centroids (u, v) of the largest component per colour; found false if none.
  void detect(const cv::Mat& bgr, double (*out)[2], bool* found) {
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    for (std::size_t c = 0; c < ranges.size(); ++c) {
      cv::inRange(hsv, ranges[c].lo, ranges[c].hi, mask);
      if (ranges[c].two) {
        cv::inRange(hsv, ranges[c].lo2, ranges[c].hi2, mask2);
        cv::bitwise_or(mask, mask2, mask);
      }
      const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
      int best = -1;
      for (int l = 1; l < n; ++l)
        if (best < 0 || stats.at<int>(l, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA))
          best = l;
      found[c] = best > 0;
      if (best > 0) {
        out[c][0] = centroids.at<double>(best, 0);
        out[c][1] = centroids.at<double>(best, 1);
      }
    }
  }
};

cv::Mat bgr_of(const Frame& f) {
  cv::Mat m(f.height, f.width, CV_8UC3);
  for (int v = 0; v < f.height; ++v)
    for (int u = 0; u < f.width; ++u)
      for (int k = 0; k < 3; ++k)
        m.ptr<std::uint8_t>(v)[3 * u + k] = f.rgb.view().row(v)[3 * u + 2 - k];
  return m;
}

void BM_Detect_OpenCV(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat bgr = bgr_of(frame(static_cast<int>(state.range(0))));
  OpenCvDetector det;
  double c[4][2];
  bool found[4];
  for (auto _ : state) {
    det.detect(bgr, c, found);
    benchmark::DoNotOptimize(c);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows));
}
BENCHMARK(BM_Detect_OpenCV)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// Parallax on the OpenCV Mat itself (BGR, zero-copy view): what a user with a cv::Mat runs.
void BM_Detect_ParallaxOnMat(benchmark::State& state) {
  const cv::Mat bgr = bgr_of(frame(static_cast<int>(state.range(0))));
  MarkerDetector det(bgr.cols, bgr.rows, default_markers());
  const ImageView v = view_of(bgr);
  for (auto _ : state) benchmark::DoNotOptimize(det.detect(v));
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows));
}
BENCHMARK(BM_Detect_ParallaxOnMat)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
#endif

/// Both find every marker, and agree to 0.5 px, on every frame; and the tag detector finds the
/// four tags of its frame.
bool same_centroids() {
  bool ok = true;
#ifdef PARALLAX_HAVE_APRILTAG
  for (float decimate : {1.0f, 2.0f}) {
    TagDetectorConfig c;
    c.decimate = decimate;
    TagDetector tags(c);
    int mask = 0;
    if (tags.detect(tag_frame().view()) == Status::ok)
      for (const TagDetection& d : tags.detections())
        if (d.id >= 0 && d.id < 4) mask |= 1 << d.id;
    if (mask != 15 || tags.detections().size() != 4) {
      std::fprintf(stderr, "bench_vision: the tag detector (decimate %.0f) missed a tag\n",
                   static_cast<double>(decimate));
      ok = false;
    }
  }
#endif
  for (int which = 0; which < 3; ++which) {
    const Frame& f = frame(which);
    MarkerDetector det(f.width, f.height, default_markers());
    if (det.detect(f.rgb.view()) != Status::ok) return false;
#ifdef PARALLAX_HAVE_OPENCV
    cv::setNumThreads(1);
    OpenCvDetector cvd;
    double c[4][2];
    bool found[4];
    cvd.detect(bgr_of(f), c, found);
#endif
    for (std::size_t i = 0; i < 4; ++i) {
      const Blob& b = det.blobs()[i];
      if (!b.found) {
        std::fprintf(stderr, "bench_vision: Parallax did not find marker %zu in %dx%d\n", i + 1,
                     f.width, f.height);
        ok = false;
        continue;
      }
#ifdef PARALLAX_HAVE_OPENCV
      const double d = std::hypot(b.u - c[i][0], b.v - c[i][1]);
      std::printf(
          "bench_vision: %4dx%-4d marker %zu  Parallax (%.3f, %.3f) %d px  OpenCV (%.3f, %.3f)  "
          "|diff| %.3f px\n",
          f.width, f.height, i + 1, b.u, b.v, b.area, c[i][0], c[i][1], d);
      if (!found[i] || !(d <= 0.5)) ok = false;
#endif
    }
  }
  if (!ok) std::fprintf(stderr, "bench_vision: the detectors disagree; not timing\n");
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (!same_centroids()) return 1;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
