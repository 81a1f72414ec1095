/// @file
/// `StereoServo7` and `StereoServo8` (servo_units.hpp).
#include "servo_units.hpp"

namespace parallax::python {

void bind_stereo_servos_7_8(py::module_& m) {
  bind_stereo<7>(m);
  bind_stereo<8>(m);
}

}  // namespace parallax::python
