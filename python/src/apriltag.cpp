/// @file
/// Python bindings of the AprilTag detector (parallax/vision/apriltag.hpp, on the AprilTag
/// library) on numpy images (numpy_image.hpp: read in place when each row's pixels are
/// packed). Built only where the module is built with the `apriltag` component. `detect`
/// releases the GIL while it runs.
#include "parallax/vision/apriltag.hpp"

#include <atomic>
#include <memory>
#include <string>

#include "docstrings.hpp"
#include "numpy_image.hpp"

namespace parallax::python {

namespace {

using vision::TagDetection;
using vision::TagDetector;
using vision::TagDetectorConfig;

struct PyTagDetector {
  std::unique_ptr<TagDetector> detector;
  std::atomic<bool> busy{false};

  Status detect(const py::array& image, const std::string& format) {
    const NumpyImage img = numpy_image(image, format);
    OneCaller one(busy, "TagDetector.detect");
    py::gil_scoped_release release;
    return detector->detect(img.view);
  }
};

}  // namespace

void bind_apriltag(py::module_& m) {
  py::class_<TagDetection>(m, "TagDetection", PARALLAX_DOC(parallax__vision__TagDetection))
      .def_readonly("id", &TagDetection::id)
      .def_readonly("hamming", &TagDetection::hamming,
                    PARALLAX_DOC(parallax__vision__TagDetection__hamming))
      .def_readonly("decision_margin", &TagDetection::decision_margin,
                    PARALLAX_DOC(parallax__vision__TagDetection__decision_margin))
      .def_readonly("center", &TagDetection::center)
      .def_property_readonly(
          "corners",
          [](const TagDetection& t) {
            Eigen::Matrix<double, 4, 2, Eigen::RowMajor> c;
            for (int k = 0; k < 4; ++k) c.row(k) = t.corners[static_cast<std::size_t>(k)];
            return c;
          },
          "4 x 2: the black border's bottom-left, bottom-right, top-right and top-left corner "
          "as printed (the library's order)");

  py::class_<PyTagDetector>(m, "TagDetector", PARALLAX_DOC(parallax__vision__TagDetector))
      .def(py::init([](const std::string& family, float decimate, float sigma, bool refine_edges,
                       double decode_sharpening, int threads, int max_hamming, int max_tags) {
             TagDetectorConfig c;
             if (!vision::parse_tag_family(family, &c.family))
               throw py::value_error("parallax: unknown tag family '" + family +
                                     "' (tag36h11, tag25h9, tag16h5, tagStandard41h12)");
             if (max_tags < 1)
               throw py::value_error("parallax: TagDetector: max_tags must be in [1, 4096]");
             c.decimate = decimate;
             c.sigma = sigma;
             c.refine_edges = refine_edges;
             c.decode_sharpening = decode_sharpening;
             c.threads = threads;
             c.max_hamming = max_hamming;
             c.max_tags = static_cast<std::size_t>(max_tags);
             auto d = new PyTagDetector;
             d->detector = std::make_unique<TagDetector>(c);  // validates
             return d;
           }),
           py::arg("family") = "tag36h11", py::arg("decimate") = 2.0f, py::arg("sigma") = 0.0f,
           py::arg("refine_edges") = true, py::arg("decode_sharpening") = 0.25,
           py::arg("threads") = 1, py::arg("max_hamming") = 1, py::arg("max_tags") = 64)
      .def("detect", &PyTagDetector::detect, py::arg("image"), py::arg("format") = "rgb",
           doc_with(PARALLAX_DOC(parallax__vision__TagDetector__detect),
                    "image is H x W grey, or H x W x 3 RGB or BGR uint8 (turned grey by BT.601 "
                    "luma). Releases the GIL.")
               .c_str())
      .def_property_readonly(
          "detections", [](const PyTagDetector& d) { return d.detector->detections(); },
          PARALLAX_DOC(parallax__vision__TagDetector__detections))
      .def_property_readonly(
          "dropped", [](const PyTagDetector& d) { return d.detector->dropped(); },
          "tags of the last detect beyond max_tags, not kept");
  m.attr("has_apriltag") = true;
}

}  // namespace parallax::python
