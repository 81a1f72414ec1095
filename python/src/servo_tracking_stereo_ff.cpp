/// @file
/// `StereoTrackingServo4`: 4 points, a constant-velocity Kalman filter per image point, the
/// `control::PredictorFeedForward` law (servo_units.hpp). One servo per unit (build cost).
#include "servo_units.hpp"

namespace parallax::python {

void bind_stereo_tracking_servo_ff(py::module_& m) {
  bind_stereo_tracking<control::PredictorFeedForward>(
      m, "StereoTrackingServo4",
      "A servo on 4 stereo image points that tracks a moving target: a constant-velocity Kalman "
      "filter per image point and the predictor feed-forward law, v = L⁺(−λ e − ṡ_target).");
}

}  // namespace parallax::python
