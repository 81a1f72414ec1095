/// @file
/// `StereoServo3` … `StereoServo5` (servo_units.hpp).
#include "servo_units.hpp"

namespace parallax::python {

void bind_stereo_servos_3_5(py::module_& m) {
  bind_stereo<3>(m);
  bind_stereo<4>(m);
  bind_stereo<5>(m);
}

}  // namespace parallax::python
