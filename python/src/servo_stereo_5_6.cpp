/// @file
/// `StereoServo5` and `StereoServo6` (servo_units.hpp).
#include "servo_units.hpp"

namespace parallax::python {

void bind_stereo_servos_5_6(py::module_& m) {
  bind_stereo<5>(m);
  bind_stereo<6>(m);
}

}  // namespace parallax::python
