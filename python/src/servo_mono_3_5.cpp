/// @file
/// `MonoServo3` … `MonoServo5` (servo_units.hpp).
#include "servo_units.hpp"

namespace parallax::python {

void bind_mono_servos_3_5(py::module_& m) {
  bind_mono<3>(m);
  bind_mono<4>(m);
  bind_mono<5>(m);
}

}  // namespace parallax::python
