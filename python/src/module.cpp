/// @file
/// The `parallax._parallax` extension module: the Status enum and the registration of every
/// unit (geometry.cpp, vision.cpp, robots.cpp, limits.cpp, filters.cpp, filters_ct.cpp,
/// urdf.cpp, calib.cpp and apriltag.cpp where built, and the servo
/// units of servo_units.hpp). docs/python.md describes the API.
#include "module.hpp"

#include <utility>

#include "parallax/version.hpp"

namespace parallax::python {
namespace {
/// The classes of one generated unit per point count N (module.hpp).
template <int... N>
void bind_per_point_count(py::module_& m, std::integer_sequence<int, N...>) {
  (bind_point3d_servo<N>(m), ...);
  (bind_mono_tracking_servo<N>(m), ...);
  (bind_stereo_tracking_servo<N>(m), ...);
}
}  // namespace
}  // namespace parallax::python

PYBIND11_MODULE(_parallax, m) {
  namespace py = pybind11;
  using parallax::Status;
  m.doc() = "Parallax: stereo image-based visual servoing (C++ header-only library on Eigen)";
  m.attr("__version__") = PARALLAX_VERSION_STRING;
  py::enum_<Status>(m, "Status", "The outcome of a real-time call (parallax::Status).")
      .value("ok", Status::ok)
      .value("invalid_depth", Status::invalid_depth)
      .value("degenerate", Status::degenerate)
      .value("non_finite_input", Status::non_finite_input)
      .value("saturated", Status::saturated)
      .value("stale_input", Status::stale_input)
      .value("outlier", Status::outlier)
      .value("not_converged", Status::not_converged)
      .value("behind_camera", Status::behind_camera)
      .value("outside_image", Status::outside_image)
      .value("invalid_argument", Status::invalid_argument);
  parallax::python::bind_geometry(m);
  parallax::python::bind_vision(m);
  parallax::python::bind_robots(m);
  parallax::python::bind_limits(m);
  parallax::python::bind_linear_filters(m);
  parallax::python::bind_turn_filters(m);
  parallax::python::bind_imm_filter(m);
  parallax::python::bind_feature_bank(m);
  m.attr("has_urdf") = false;  // robots from URDF: the module built with parallax::urdf
#ifdef PARALLAX_PYTHON_HAVE_URDF
  parallax::python::bind_urdf(m);
#endif
  m.attr("has_calib") = false;  // calibration files: the module built with parallax::calib
#ifdef PARALLAX_PYTHON_HAVE_CALIB
  parallax::python::bind_calib(m);
#endif
  m.attr("has_apriltag") = false;  // AprilTags: the module built with parallax::apriltag
#ifdef PARALLAX_PYTHON_HAVE_APRILTAG
  parallax::python::bind_apriltag(m);
#endif
  m.attr("has_catch") = false;  // the catch Monte Carlo: the module built with apps/catch
#ifdef PARALLAX_PYTHON_HAVE_CATCH
  parallax::python::bind_catch(m);
#endif
  parallax::python::bind_mono_servos_3_5(m);
  parallax::python::bind_mono_servos_6_8(m);
  parallax::python::bind_stereo_servos_3_4(m);
  parallax::python::bind_stereo_servos_5_6(m);
  parallax::python::bind_stereo_servos_7_8(m);
  parallax::python::bind_per_point_count(m, std::integer_sequence<int, 3, 4, 5, 6, 7, 8>());
}
