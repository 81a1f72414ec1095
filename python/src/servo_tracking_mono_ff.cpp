/// @file
/// `MonoTrackingServo4`: 4 points, a constant-velocity Kalman filter per image point, the
/// `control::PredictorFeedForward` law (servo_units.hpp). One servo per unit (build cost).
#include "servo_units.hpp"

namespace parallax::python {

void bind_mono_tracking_servo_ff(py::module_& m) {
  bind_mono_tracking<control::PredictorFeedForward>(
      m, "MonoTrackingServo4",
      "A servo on 4 mono image points that tracks a moving target: a constant-velocity Kalman "
      "filter per image point and the predictor feed-forward law, v = L⁺(−λ e − ṡ_target).");
}

}  // namespace parallax::python
