/// @file
/// The servo classes of the Python module: `MonoServoN` (N points seen by one camera at a fixed
/// depth Z, thesis eq 2.21) and `StereoServoN` (N points seen by a calibrated stereo rig, depth by
/// triangulation, thesis eqs 2.47–2.50, 2.78–2.82), for N = 3 … 8. Each of the units
/// servo_mono_*.cpp and servo_stereo_*.cpp registers three of them, so that no unit costs more to
/// compile than the heaviest program (docs/performance.md).
#pragma once

#include <string>
#include <utility>

#include "parallax/camera/stereo_rig.hpp"
#include "servo_common.hpp"

namespace parallax::python {

template <int N>
void bind_mono(py::module_& m) {
  using ServoT = servo::Servo<servo::MonoPoints<double, N>, depth::Fixed>;
  const std::string name = "MonoServo" + std::to_string(N);
  bind_servo<ServoT>(m, name.c_str(),
                     "A servo on mono image points (default policies); keyword 'depth': the "
                     "fixed Z [m] of every point (default 1).",
                     [](typename ServoT::Config& c, const py::kwargs& rest) {
                       refuse_unknown(rest, {"depth"});
                       if (rest.contains("depth")) c.depth.z = rest["depth"].cast<double>();
                     });
}

template <int N>
void bind_stereo(py::module_& m) {
  using ServoT = servo::Servo<servo::StereoPoints<double, N>, depth::Triangulated>;
  const std::string name = "StereoServo" + std::to_string(N);
  bind_servo<ServoT>(
      m, name.c_str(),
      "A servo on stereo image points (default policies); keywords 'rig' (StereoRig, required), "
      "'min_depth' [m] (0.01) and 'max_residual' (0.05) of the triangulation.",
      [](typename ServoT::Config& c, const py::kwargs& rest) {
        refuse_unknown(rest, {"rig", "min_depth", "max_residual"});
        if (!rest.contains("rig")) throw py::type_error("parallax: a stereo servo needs rig=");
        c.features.rig = rest["rig"].cast<StereoRig<double>>();
        if (rest.contains("min_depth")) c.depth.min_depth = rest["min_depth"].cast<double>();
        if (rest.contains("max_residual"))
          c.depth.max_residual = rest["max_residual"].cast<double>();
      });
}

}  // namespace parallax::python
