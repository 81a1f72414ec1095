/// @file
/// `StereoPoint3DServo8` (servo_units.hpp); one per unit (build cost).
#include "servo_units.hpp"

namespace parallax::python {

void bind_point3d_servo_8(py::module_& m) { bind_stereo_3d<8>(m); }

}  // namespace parallax::python
