// 07 — parallax_pixels: colour-marker detection from images (thesis §5.5).
//
//   parallax_pixels detect [--method rgb|hsv] [--markers FILE] [--centroid weighted|mean] IMAGE...
//       prints CSV to stdout, header image,marker,found,u_px,v_px,area_px, one row per image
//       and marker (markers numbered from 1 in their order; default red, green, blue, yellow).
//       Images: binary PPM (P6) or PGM (P5), and PNG, JPEG, … where OpenCV is installed. A file
//       that cannot be read exits 1 naming it.
//   parallax_pixels detect --target apriltag [--family F] IMAGE...
//       prints image,tag_id,corner,u_px,v_px: per tag found, its corners 0–3 in the AprilTag
//       library's order (counter-clockwise: the tag's bottom-left, bottom-right, top-right,
//       top-left) and its centre as corner c, in this library's pixel convention (a build with
//       the AprilTag component).
//   parallax_pixels evaluate --out DIR [--poses N] [--seed N]
//       renders four markers at N random poses in the thesis's C270 camera (Table 5.1, 320 ×
//       240) for method ∈ {rgb, hsv} × brightness ∈ {1.0, 0.6, 1.4} × noise ∈ {0, 2} and
//       writes DIR/detection.csv:
//       method,brightness,noise_px,mean_error_px,max_error_px,detected_fraction
//       (noise_px: σ of the Gaussian noise added to each pixel value, in grey levels).
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "cli.hpp"
#include "parallax/core/twist.hpp"
#include "parallax/sim/render.hpp"
#include "parallax/vision.hpp"
#ifdef PARALLAX_HAVE_OPENCV
#include "parallax/vision/opencv.hpp"
#endif
#ifdef PARALLAX_HAVE_APRILTAG
#include "parallax/vision/apriltag.hpp"
#endif

namespace {

using namespace parallax;
using namespace parallax::vision;

const char* kUsage =
    "detect [--target markers|apriltag] [--method rgb|hsv] [--markers FILE] [--centroid "
    "weighted|mean] [--family F] IMAGE... | evaluate --out DIR [--poses N] [--seed N]";
const char* kSummary =
    "Colour-marker detection (thesis 5.5): 'detect' prints the markers (or AprilTags) found in\n"
    "PPM/PGM images as CSV; 'evaluate' measures detection against the renderer's ground truth.";

/// Reads `path` into `img` (PNG, JPEG, … with OpenCV; PPM/PGM always); false, with the
/// reason on stderr, if it cannot.
bool read_any(const std::string& path, Image& img) {
  try {
#ifdef PARALLAX_HAVE_OPENCV
    img = read_image(path);  // the optional OpenCV component
#else
    img = read_pnm(path);
#endif
    return true;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "parallax_pixels: %s\n", e.what());
    return false;
  }
}

int detect_tags(const std::vector<std::string>& images, const std::string& family) {
#ifdef PARALLAX_HAVE_APRILTAG
  TagDetectorConfig cfg;
  if (!parse_tag_family(family, &cfg.family)) {
    std::fprintf(stderr,
                 "parallax_pixels detect: --family: '%s' is not one of tag36h11, tag25h9, "
                 "tag16h5, tagStandard41h12\n",
                 family.c_str());
    return 2;
  }
  TagDetector det(cfg);
  std::printf("image,tag_id,corner,u_px,v_px\n");
  for (const std::string& path : images) {
    Image img;
    if (!read_any(path, img)) return 1;
    if (const Status st = det.detect(img.view()); st != Status::ok) {
      std::fprintf(stderr, "parallax_pixels: %s: detection failed (%s)\n", path.c_str(),
                   to_string(st));
      return 1;
    }
    for (const TagDetection& t : det.detections()) {
      for (int k = 0; k < 4; ++k) {
        const Vec2<double>& c = t.corners[static_cast<std::size_t>(k)];
        std::printf("%s,%d,%d,%.4f,%.4f\n", path.c_str(), t.id, k, c.x(), c.y());
      }
      std::printf("%s,%d,c,%.4f,%.4f\n", path.c_str(), t.id, t.center.x(), t.center.y());
    }
  }
  return 0;
#else
  (void)images;
  (void)family;
  std::fprintf(stderr,
               "parallax_pixels detect: --target apriltag needs the AprilTag component, which "
               "this build does not have (Debian: libapriltag-dev)\n");
  return 2;
#endif
}

int detect(int argc, char** argv) {
  std::string method = "hsv", markers_file, centroid = "weighted", target = "markers",
              family = "tag36h11";
  std::vector<std::string> images;
  cli::Parser p("parallax_pixels detect",
                "[--target markers|apriltag] [--method rgb|hsv] [--markers FILE] [--centroid "
                "weighted|mean] [--family F] IMAGE...",
                "Prints image,marker,found,u_px,v_px,area_px for every image and marker; with\n"
                "--target apriltag, image,tag_id,corner,u_px,v_px for every tag's corners 0-3\n"
                "(the AprilTag library's counter-clockwise order) and centre c.");
  p.choice("--target", &target, {"markers", "apriltag"},
           "colour markers (thesis 5.5) or AprilTags");
  p.text("--family", &family, "F",
         "AprilTag family: tag36h11 (default), tag25h9, tag16h5, tagStandard41h12");
  p.choice("--method", &method, {"rgb", "hsv"},
           "colour test (thesis 5.5.1 RGB tolerance, 5.5.2 HSV band)");
  p.text("--markers", &markers_file, "FILE",
         "marker colours, one per line: name R G B [tolerances] (docs/vision.md)");
  p.choice("--centroid", &centroid, {"weighted", "mean"},
           "sub-pixel weighted centroid, or eqs 5.1-5.2's mean");
  p.positionals(&images);
  // (IMAGE: PPM/PGM; also PNG, JPEG, ... in a build with OpenCV.)
  if (const int rc = p.parse(argc, argv); rc >= 0) return rc;
  if (images.empty()) {
    std::fprintf(stderr, "parallax_pixels detect: no image given\n");
    return 2;
  }
  if (target == "apriltag") return detect_tags(images, family);
  std::vector<MarkerColor> colors = default_markers();
  try {
    if (!markers_file.empty()) colors = read_marker_colors(markers_file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "parallax_pixels: %s\n", e.what());
    return 2;
  }
  DetectorConfig cfg;
  cfg.method = method == "rgb" ? ColorMethod::rgb : ColorMethod::hsv;
  std::printf("image,marker,found,u_px,v_px,area_px\n");
  for (const std::string& path : images) {
    Image img;
    if (!read_any(path, img)) return 1;
    MarkerDetector det(img.width, img.height, colors, cfg);
    const Status st = det.detect(img.view());
    if (st != Status::ok) {
      std::fprintf(stderr, "parallax_pixels: %s: detection failed (%s)\n", path.c_str(),
                   to_string(st));
      return 1;
    }
    for (std::size_t i = 0; i < det.blobs().size(); ++i) {
      const Blob& b = det.blobs()[i];
      if (b.found) {
        const double u = centroid == "mean" ? b.u : b.u_weighted,
                     v = centroid == "mean" ? b.v : b.v_weighted;
        std::printf("%s,%zu,1,%.4f,%.4f,%d\n", path.c_str(), i + 1, u, v, b.area);
      } else {
        std::printf("%s,%zu,0,,,0\n", path.c_str(), i + 1);
      }
    }
  }
  return 0;
}

int evaluate(int argc, char** argv) {
  std::string out;
  int poses = 200;
  unsigned seed = 1;
  cli::Parser p("parallax_pixels evaluate", "--out DIR [--poses N] [--seed N]",
                "Renders four markers at random poses and measures detection for each method,\n"
                "brightness and noise; writes DIR/detection.csv.");
  p.text("--out", &out, "DIR", "output directory (parents created)");
  p.integer("--poses", &poses, "[1, 100000]", "random target poses per case");
  p.integer("--seed", &seed, "[0, 4294967295]", "seed of the poses and the noise");
  if (const int rc = p.parse(argc, argv); rc >= 0) return rc;
  if (out.empty()) {
    std::fprintf(stderr, "parallax_pixels evaluate: --out DIR is required\n");
    return 2;
  }
  if (!cli::make_dirs("parallax_pixels", out)) return 1;
  const PinholeCamera<double> cam = PinholeCamera<double>::logitech_c270();
  // A 6 cm square target with 6 mm markers in the default colours.
  const std::vector<MarkerColor> colors = default_markers();
  const std::vector<sim::Marker> markers = sim::square_markers(0.06, 0.006, colors);
  std::FILE* f = std::fopen((out + "/detection.csv").c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "parallax_pixels: cannot write %s/detection.csv\n", out.c_str());
    return 1;
  }
  std::fprintf(f, "method,brightness,noise_px,mean_error_px,max_error_px,detected_fraction\n");
  std::printf("method brightness noise  mean_err_px  max_err_px  detected\n");
  Image img(cam.width, cam.height, PixelFormat::rgb8);
  std::vector<sim::RenderedMarker> drawn;
  for (const char* method : {"rgb", "hsv"}) {
    DetectorConfig dc;
    dc.method = std::string(method) == "rgb" ? ColorMethod::rgb : ColorMethod::hsv;
    MarkerDetector det(cam.width, cam.height, colors, dc);
    for (double gain : {1.0, 0.6, 1.4}) {
      for (double noise : {0.0, 2.0}) {
        sim::RenderConfig rc;
        rc.gain = gain;
        rc.noise = noise;
        rc.seed = seed;
        sim::MarkerRenderer renderer(cam.width, cam.height, rc);
        std::mt19937_64 gen(seed);  // the same poses for every case
        std::uniform_real_distribution<double> uni(-1, 1);
        double sum = 0, worst = 0;
        long found = 0, whole = 0;
        for (int k = 0; k < poses; ++k) {
          Pose<double> pose = Pose<double>::Identity();
          pose.linear() = so3_exp(Vec3<double>(0.35 * uni(gen), 0.35 * uni(gen), 0.6 * uni(gen)));
          pose.translation() =
              Vec3<double>(0.03 * uni(gen), 0.02 * uni(gen), 0.28 + 0.07 * uni(gen));
          renderer.render(cam, pose, markers, img, &drawn);
          if (det.detect(img.view()) != Status::ok) continue;
          for (std::size_t i = 0; i < 4; ++i) {
            if (!drawn[i].whole) continue;
            ++whole;
            const Blob& b = det.blobs()[i];
            if (!b.found) continue;
            ++found;
            const double e =
                std::hypot(b.u_weighted - drawn[i].uv.x(), b.v_weighted - drawn[i].uv.y());
            sum += e;
            worst = std::max(worst, e);
          }
        }
        const double mean = found ? sum / static_cast<double>(found) : NAN;
        const double frac = whole ? static_cast<double>(found) / static_cast<double>(whole) : NAN;
        std::fprintf(f, "%s,%.1f,%.0f,%.4f,%.4f,%.4f\n", method, gain, noise, mean,
                     found ? worst : NAN, frac);
        std::printf("%-6s %10.1f %5.0f %12.4f %11.4f %9.4f\n", method, gain, noise, mean,
                    found ? worst : NAN, frac);
      }
    }
  }
  std::fclose(f);
  std::printf(
      "wrote %s/detection.csv (%d poses per case, markers whose whole disc is in the image)\n",
      out.c_str(), poses);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "detect") return detect(argc - 1, argv + 1);
  if (argc >= 2 && std::string(argv[1]) == "evaluate") return evaluate(argc - 1, argv + 1);
  cli::Parser p("parallax_pixels", kUsage, kSummary);
  if (const int rc = p.parse(argc, argv); rc >= 0) return rc;
  std::fprintf(
      stderr,
      "parallax_pixels: a command is needed: detect or evaluate\nusage: parallax_pixels %s\n",
      kUsage);
  return 2;
}
