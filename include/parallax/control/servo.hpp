/// @file
/// Deprecated header (0.1): the servo host moved to `parallax/servo/servo.hpp` and its types
/// to `parallax::servo` (CHANGELOG.md). This header includes the new one and warns.
#pragma once

#ifndef PARALLAX_NO_DEPRECATED_HEADER_WARNINGS
#pragma GCC warning "parallax/control/servo.hpp is deprecated: include parallax/servo/servo.hpp"
#endif
#include "parallax/servo/servo.hpp"
