/// @file
/// Python bindings of the colour-marker detector (thesis §5.5, eqs 5.1–5.2;
/// parallax/vision/markers.hpp) on numpy images. An H × W × 3 uint8 array (RGB, or BGR as
/// OpenCV's cv2 gives) or an H × W grey one (numpy_image.hpp: read in place when each row's
/// pixels are packed, else copied once). `detect` releases the GIL while it runs.
#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "docstrings.hpp"
#include "numpy_image.hpp"
#include "parallax/vision/markers.hpp"

namespace parallax::python {

namespace {

using vision::Blob;
using vision::ColorMethod;
using vision::MarkerColor;
using vision::MarkerDetector;

/// The detector and a flag that refuses a second `detect` on it from another thread while
/// the first runs without the GIL.
struct PyDetector {
  MarkerDetector detector;
  std::atomic<bool> busy{false};
  PyDetector(int w, int h, std::vector<MarkerColor> colors, vision::DetectorConfig cfg)
      : detector(w, h, std::move(colors), cfg) {}

  Status detect(const py::array& image, const std::string& format) {
    const NumpyImage img = numpy_image(image, format);
    OneCaller one(busy, "MarkerDetector.detect");
    py::gil_scoped_release release;
    return detector.detect(img.view);
  }

  /// N × 2 float64: (u, v) of each colour's marker [px], NaN where not found.
  py::array_t<double> centroids(bool weighted) const {
    const std::vector<Blob>& b = detector.blobs();
    py::array_t<double> out({static_cast<py::ssize_t>(b.size()), py::ssize_t{2}});
    auto r = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < b.size(); ++i) {
      const auto k = static_cast<py::ssize_t>(i);
      r(k, 0) = weighted ? b[i].u_weighted : b[i].u;
      r(k, 1) = weighted ? b[i].v_weighted : b[i].v;
    }
    return out;
  }
};

ColorMethod method_of(const std::string& name) {
  if (name == "hsv") return ColorMethod::hsv;
  if (name == "rgb") return ColorMethod::rgb;
  throw py::value_error("parallax: method must be 'hsv' or 'rgb', got '" + name + "'");
}

}  // namespace

void bind_vision(py::module_& m) {
  py::class_<MarkerColor>(m, "MarkerColor", PARALLAX_DOC(parallax__vision__MarkerColor))
      .def(py::init([](std::string name, int r, int g, int b, int rgb_tolerance,
                       double hue_tolerance_deg, double min_saturation, double min_value) {
             if (r < 0 || r > 255 || g < 0 || g > 255 || b < 0 || b > 255)
               throw py::value_error("parallax: MarkerColor '" + name +
                                     "': r, g and b must be in [0, 255]");
             MarkerColor c;
             c.name = std::move(name);
             c.r = static_cast<std::uint8_t>(r);
             c.g = static_cast<std::uint8_t>(g);
             c.b = static_cast<std::uint8_t>(b);
             c.rgb_tolerance = rgb_tolerance;
             c.hue_tolerance_deg = hue_tolerance_deg;
             c.min_saturation = min_saturation;
             c.min_value = min_value;
             c.validate();
             return c;
           }),
           py::arg("name"), py::arg("r"), py::arg("g"), py::arg("b"), py::arg("rgb_tolerance") = 60,
           py::arg("hue_tolerance_deg") = 20.0, py::arg("min_saturation") = 0.5,
           py::arg("min_value") = 0.15)
      .def_readonly("name", &MarkerColor::name)
      .def_property_readonly("rgb",
                             [](const MarkerColor& c) { return py::make_tuple(c.r, c.g, c.b); })
      .def_readonly("rgb_tolerance", &MarkerColor::rgb_tolerance,
                    PARALLAX_DOC(parallax__vision__MarkerColor__rgb_tolerance))
      .def_readonly("hue_tolerance_deg", &MarkerColor::hue_tolerance_deg,
                    PARALLAX_DOC(parallax__vision__MarkerColor__hue_tolerance_deg))
      .def_readonly("min_saturation", &MarkerColor::min_saturation,
                    PARALLAX_DOC(parallax__vision__MarkerColor__min_saturation))
      .def_readonly("min_value", &MarkerColor::min_value,
                    PARALLAX_DOC(parallax__vision__MarkerColor__min_value))
      .def("__repr__", [](const MarkerColor& c) {
        return "MarkerColor('" + c.name + "', " + std::to_string(c.r) + ", " + std::to_string(c.g) +
               ", " + std::to_string(c.b) + ")";
      });
  m.def("default_markers", &vision::default_markers,
        PARALLAX_DOC(parallax__vision__default_markers));

  py::class_<Blob>(m, "Blob", PARALLAX_DOC(parallax__vision__Blob))
      .def_readonly("found", &Blob::found)
      .def_readonly("u", &Blob::u, PARALLAX_DOC(parallax__vision__Blob__u))
      .def_readonly("v", &Blob::v, PARALLAX_DOC(parallax__vision__Blob__v))
      .def_readonly("u_weighted", &Blob::u_weighted,
                    PARALLAX_DOC(parallax__vision__Blob__u_weighted))
      .def_readonly("v_weighted", &Blob::v_weighted,
                    PARALLAX_DOC(parallax__vision__Blob__u_weighted))
      .def_readonly("area", &Blob::area, PARALLAX_DOC(parallax__vision__Blob__area))
      .def_property_readonly(
          "box", [](const Blob& b) { return py::make_tuple(b.u_min, b.v_min, b.u_max, b.v_max); },
          "bounding box (u_min, v_min, u_max, v_max), inclusive [px]");

  py::class_<PyDetector>(m, "MarkerDetector",
                         doc_with(PARALLAX_DOC(parallax__vision__MarkerDetector),
                                  "images no larger than max_width x max_height.")
                             .c_str())
      .def(py::init([](int max_width, int max_height, py::object colors, const std::string& method,
                       int min_area, int max_labels) {
             std::vector<MarkerColor> c = colors.is_none()
                                              ? vision::default_markers()
                                              : colors.cast<std::vector<MarkerColor>>();
             vision::DetectorConfig cfg;
             cfg.method = method_of(method);
             cfg.min_area = min_area;
             cfg.max_labels = max_labels;
             return new PyDetector(max_width, max_height, std::move(c), cfg);
           }),
           py::arg("max_width"), py::arg("max_height"), py::arg("colors") = py::none(),
           py::arg("method") = "hsv", py::arg("min_area") = 1, py::arg("max_labels") = 1 << 16)
      .def("detect", &PyDetector::detect, py::arg("image"), py::arg("format") = "rgb",
           doc_with(PARALLAX_DOC(parallax__vision__MarkerDetector__detect),
                    "image is H x W x 3 uint8 RGB or BGR (format='rgb' or 'bgr'), or H x W "
                    "grey; read in place when each row's pixels are packed. Releases the GIL.")
               .c_str())
      .def_property_readonly(
          "blobs", [](const PyDetector& d) { return d.detector.blobs(); },
          PARALLAX_DOC(parallax__vision__MarkerDetector__blobs))
      .def("centroids", &PyDetector::centroids, py::arg("weighted") = false,
           "N x 2 float64 of the last frame's (u, v) per colour [px], NaN where not found; "
           "weighted=True: the chroma-weighted centroids.")
      .def_property_readonly(
          "colors", [](const PyDetector& d) { return d.detector.colors(); },
          "The marker colours, in order.")
      .def_property_readonly(
          "method", [](const PyDetector& d) { return to_string(d.detector.config().method); });
}

}  // namespace parallax::python
