/// @file
/// `StereoPoint3DServo3` (servo_units.hpp); one per unit (build cost).
#include "servo_units.hpp"

namespace parallax::python {

void bind_point3d_servo_3(py::module_& m) { bind_stereo_3d<3>(m); }

}  // namespace parallax::python
