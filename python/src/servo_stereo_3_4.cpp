/// @file
/// `StereoServo3` and `StereoServo4` (servo_units.hpp).
#include "servo_units.hpp"

namespace parallax::python {

void bind_stereo_servos_3_4(py::module_& m) {
  bind_stereo<3>(m);
  bind_stereo<4>(m);
}

}  // namespace parallax::python
