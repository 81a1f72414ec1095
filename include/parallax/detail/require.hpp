/// @file
/// The validation helper of configuration code (never of the control path): throws
/// `std::invalid_argument` unless `ok`, with the message `scope` + `what`, e.g.
/// "parallax::robot::JointLimits: max_velocity must be finite and > 0".
#pragma once

#include <stdexcept>
#include <string>

namespace parallax::detail {

inline void require(const char* scope, bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(std::string(scope) + what);
}

}  // namespace parallax::detail
