/// @file
/// `MonoServo6` … `MonoServo8` (servo_units.hpp).
#include "servo_units.hpp"

namespace parallax::python {

void bind_mono_servos_6_8(py::module_& m) {
  bind_mono<6>(m);
  bind_mono<7>(m);
  bind_mono<8>(m);
}

}  // namespace parallax::python
