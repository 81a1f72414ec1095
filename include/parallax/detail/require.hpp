/// @file
/// The validation helper of configuration code (never of the control path): throws
/// `std::invalid_argument` unless `ok`, with the message `scope` + `what`, e.g.
/// "parallax::robot::JointLimits: max_velocity must be finite and > 0", and with the offending
/// value appended (", got 0") when it is given.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace parallax::detail {

inline void require(std::string_view scope, bool ok, std::string_view what) {
  if (!ok) throw std::invalid_argument(std::string(scope) + std::string(what));
}

inline void require(std::string_view scope, bool ok, std::string_view what, double value) {
  if (!ok) {
    std::ostringstream m;
    m << scope << what << ", got " << value;
    throw std::invalid_argument(m.str());
  }
}

}  // namespace parallax::detail
