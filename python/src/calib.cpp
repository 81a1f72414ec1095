/// @file
/// Python bindings of the calibration files (parallax/calib/files.hpp, on yaml-cpp): a
/// camera from and to ROS `camera_info` or OpenCV FileStorage YAML, and a stereo pair from
/// OpenCV's one-file or two-file stereo output, from ROS's stereo pair of `camera_info` files,
/// and back. Built only where the module is built with the `calib` component; a file that
/// cannot be read raises `parallax.CalibFileError` (a RuntimeError) with the C++ message,
/// which names the file, the key and the problem.
#include <string>

#include "docstrings.hpp"
#include "module.hpp"
#include "parallax/calib/files.hpp"

namespace parallax::python {

namespace {

calib::CameraFormat format_of(const std::string& name) {
  if (name == "ros") return calib::CameraFormat::ros;
  if (name == "opencv") return calib::CameraFormat::opencv;
  throw py::value_error("parallax: format must be 'ros' or 'opencv', got '" + name + "'");
}

}  // namespace

void bind_calib(py::module_& m) {
  py::register_exception<calib::FileError>(m, "CalibFileError", PyExc_RuntimeError);

  py::class_<calib::StereoCalibration>(m, "StereoCalibration",
                                       PARALLAX_DOC(parallax__calib__StereoCalibration))
      .def(py::init([](const PinholeCamera<double>& left, const PinholeCamera<double>& right,
                       const StereoRig<double>& rig) {
             return calib::StereoCalibration{left, right, rig};
           }),
           py::arg("left"), py::arg("right"), py::arg("rig"))
      .def_readonly("left", &calib::StereoCalibration::left)
      .def_readonly("right", &calib::StereoCalibration::right)
      .def_readonly("rig", &calib::StereoCalibration::rig);

  m.def("load_camera", &calib::load_camera, py::arg("path"),
        doc_with(PARALLAX_DOC(parallax__calib__load_camera),
                 "CalibFileError names the file, "
                 "the key and the problem.")
            .c_str());
  m.def(
      "save_camera",
      [](const std::string& path, const PinholeCamera<double>& camera, const std::string& format,
         const std::string& name) { calib::save_camera(path, camera, format_of(format), name); },
      py::arg("path"), py::arg("camera"), py::arg("format") = "ros", py::arg("name") = "camera",
      doc_with(PARALLAX_DOC(parallax__calib__save_camera), "format is 'ros' or 'opencv'.").c_str());
  m.def("load_stereo", py::overload_cast<const std::string&, double>(&calib::load_stereo),
        py::arg("path"), py::arg("metres_per_unit") = 1.0,
        doc_with(PARALLAX_DOC(parallax__calib__load_stereo),
                 "load_stereo(path) is the one-file form; load_stereo_opencv the two-file one.")
            .c_str());
  m.def("load_stereo_opencv",
        py::overload_cast<const std::string&, const std::string&, double>(&calib::load_stereo),
        py::arg("intrinsics_path"), py::arg("extrinsics_path"), py::arg("metres_per_unit") = 1.0,
        doc_with(PARALLAX_DOC(parallax__calib__load_stereo),
                 "load_stereo_opencv(intrinsics_path, extrinsics_path) is the two-file form.")
            .c_str());
  m.def("load_stereo_ros", &calib::load_stereo_ros, py::arg("left_path"), py::arg("right_path"),
        PARALLAX_DOC(parallax__calib__load_stereo_ros));
  m.def("save_stereo", &calib::save_stereo, py::arg("path"), py::arg("calibration"),
        PARALLAX_DOC(parallax__calib__save_stereo));
  m.attr("has_calib") = true;
}

}  // namespace parallax::python
