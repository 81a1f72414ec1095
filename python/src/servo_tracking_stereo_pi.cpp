/// @file
/// `StereoTrackingServoPI4`: 4 points, a constant-velocity Kalman filter per image point, the
/// `control::ProportionalIntegral` law (servo_units.hpp). One servo per unit (build cost).
#include "servo_units.hpp"

namespace parallax::python {

void bind_stereo_tracking_servo_pi(py::module_& m) {
  bind_stereo_tracking<control::ProportionalIntegral>(
      m, "StereoTrackingServoPI4",
      "As StereoTrackingServo4 with the thesis's integral law (eqs 2.7 + 2.8; keywords "
      "integral_gain [1/s²], max_integral).");
}

}  // namespace parallax::python
