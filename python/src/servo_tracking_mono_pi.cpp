/// @file
/// `MonoTrackingServoPI4`: 4 points, a constant-velocity Kalman filter per image point, the
/// `control::ProportionalIntegral` law (servo_units.hpp). One servo per unit (build cost).
#include "servo_units.hpp"

namespace parallax::python {

void bind_mono_tracking_servo_pi(py::module_& m) {
  bind_mono_tracking<control::ProportionalIntegral>(
      m, "MonoTrackingServoPI4",
      "As MonoTrackingServo4 with the thesis's integral law (eqs 2.7 + 2.8; keywords "
      "integral_gain [1/s²], max_integral).");
}

}  // namespace parallax::python
