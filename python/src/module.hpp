/// @file
/// The pieces of the `parallax` Python module that its units share. Eigen ↔ numpy goes through
/// pybind11/eigen.h: fixed-size results are returned as new numpy arrays (a copy of at most a
/// few hundred doubles); inputs are read from any numpy array of the right shape (a copy when
/// its dtype or strides differ from Eigen's column-major double layout).
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "parallax/core/types.hpp"

/// The docstring of the C++ entity `name`, its qualified name with `::` written `__`
/// (`parallax__predict__FeatureBank__observe`): its `///` comment in the headers, which
/// python/docstrings.py writes into docstrings.hpp at build time. A binding whose C++ comment
/// is gone does not compile.
#define PARALLAX_DOC(name) ::parallax::python::doc::name

namespace parallax::python {

namespace py = pybind11;

/// A C++ comment followed by what the Python binding adds (its arguments and results).
inline std::string doc_with(const char* cpp, const char* python) {
  return std::string(cpp) + "\n\nPython: " + python;
}

void bind_geometry(py::module_& m);
void bind_vision(py::module_& m);
void bind_robots(py::module_& m);
void bind_limits(py::module_& m);
void bind_linear_filters(py::module_& m);
void bind_turn_filters(py::module_& m);
void bind_imm_filter(py::module_& m);
void bind_feature_bank(py::module_& m);
#ifdef PARALLAX_PYTHON_HAVE_URDF
void bind_urdf(py::module_& m);
#endif
#ifdef PARALLAX_PYTHON_HAVE_CALIB
void bind_calib(py::module_& m);
#endif
#ifdef PARALLAX_PYTHON_HAVE_APRILTAG
void bind_apriltag(py::module_& m);
#endif
#ifdef PARALLAX_PYTHON_HAVE_CATCH
void bind_catch(py::module_& m);
#endif
void bind_mono_servos_3_5(py::module_& m);
void bind_mono_servos_6_8(py::module_& m);
void bind_stereo_servos_3_4(py::module_& m);
void bind_stereo_servos_5_6(py::module_& m);
void bind_stereo_servos_7_8(py::module_& m);
/// One class per unit, N = 3 … 8: each unit python/CMakeLists.txt generates explicitly
/// instantiates one of these (servo_units.hpp) for one N.
template <int N>
void bind_point3d_servo(py::module_& m);
template <int N>
void bind_mono_tracking_servo(py::module_& m);
template <int N>
void bind_stereo_tracking_servo(py::module_& m);

/// Reads a 1-D numpy array (or sequence) of exactly `n` numbers; ValueError naming `what`
/// otherwise.
template <int N>
Eigen::Matrix<double, N, 1> vector_of(const py::handle& h, const char* what) {
  const py::array_t<double, py::array::forcecast> a =
      py::array_t<double, py::array::forcecast>::ensure(h);
  if (!a || a.ndim() != 1 || a.shape(0) != N)
    throw py::value_error(std::string("parallax: ") + what + " must be a 1-D array of " +
                          std::to_string(N) + " numbers");
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = a.at(i);
  return v;
}

/// A pose from a 4 x 4 matrix; ValueError naming `what` unless finite with last row 0 0 0 1.
inline Pose<double> pose_of(const Eigen::Matrix4d& m, const char* what) {
  if (!m.allFinite() || (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() != 0)
    throw py::value_error(std::string("parallax: ") + what +
                          " must be a finite 4 x 4 rigid transform with last row 0 0 0 1");
  Pose<double> p;
  p.matrix() = m;
  return p;
}

}  // namespace parallax::python
