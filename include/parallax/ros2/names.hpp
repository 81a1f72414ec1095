/// @file
/// ROS 2's conventions on DDS that need no DDS library (docs/ros2.md): a ROS topic name and the
/// DDS topic it travels on, the ROS message name and its DDS type name, the domain from
/// `ROS_DOMAIN_ID`, and `builtin_interfaces/Time` from nanoseconds.
///
/// - Topic: a ROS name, absolute (`/parallax/twist`), is the DDS topic `rt` + name
///   (`rt/parallax/twist`), as rmw does for every topic a node publishes or subscribes.
/// - Type: `pkg/msg/Type` is the DDS type `pkg::msg::dds_::Type_`.
/// - Domain: `ROS_DOMAIN_ID` unset or empty is domain 0; otherwise a whole number in
///   [0, 232], the largest id whose ports fit below 65536 in the DDSI port mapping.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

namespace parallax::ros2 {

/// A ROS 2 convention violated: a bad topic name, message name or domain id (configuration
/// only; the message names what was refused).
class NameError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Why `name` is not a fully qualified ROS 2 topic name ("" if it is one): it starts with
/// '/', its tokens are separated by single '/', each token is [A-Za-z0-9_]+ and does not
/// start with a digit, no trailing '/', at most 247 characters (rmw's full topic name
/// validation, `RMW_TOPIC_MAX_NAME_LENGTH` = 255 − 8).
inline std::string topic_name_problem(std::string_view name) {
  if (name.empty()) return "is empty";
  if (name.size() > 247) return "is longer than 247 characters";
  if (name.front() != '/') return "must start with '/' (a fully qualified name)";
  if (name.size() > 1 && name.back() == '/') return "must not end with '/'";
  if (name == "/") return "has no token after '/'";
  bool token_start = true;
  for (std::size_t i = 1; i < name.size(); ++i) {
    const char c = name[i];
    if (c == '/') {
      if (token_start) return "has an empty token ('//')";
      token_start = true;
      continue;
    }
    const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
    const bool digit = c >= '0' && c <= '9';
    if (!alpha && !digit && c != '_')
      return std::string("has the character '") + c + "' (only A-Z, a-z, 0-9, '_' and '/')";
    if (token_start && digit) return "has a token starting with a digit";
    token_start = false;
  }
  return "";
}

/// The DDS topic a ROS 2 topic travels on: "rt" + `ros_name`. Throws `NameError` naming the
/// topic and the rule it breaks.
inline std::string dds_topic_name(std::string_view ros_name) {
  const std::string why = topic_name_problem(ros_name);
  if (!why.empty()) throw NameError("ROS 2 topic name '" + std::string(ros_name) + "' " + why);
  return "rt" + std::string(ros_name);
}

/// The DDS type name of a ROS 2 message: "pkg/msg/Type" → "pkg::msg::dds_::Type_". Throws
/// `NameError` unless the name has that three-part form.
inline std::string dds_type_name(std::string_view ros_type) {
  const std::size_t a = ros_type.find('/');
  const std::size_t b = a == std::string_view::npos ? a : ros_type.find('/', a + 1);
  if (a == std::string_view::npos || a == 0 || b == std::string_view::npos ||
      ros_type.substr(a + 1, b - a - 1) != "msg" || b + 1 >= ros_type.size() ||
      ros_type.find('/', b + 1) != std::string_view::npos)
    throw NameError("ROS 2 message name '" + std::string(ros_type) +
                    "' is not of the form pkg/msg/Type");
  return std::string(ros_type.substr(0, a)) +
         "::msg::dds_::" + std::string(ros_type.substr(b + 1)) + "_";
}

/// The largest DDS domain id whose DDSI ports (7400 + 250 × id + …) stay below 65536.
inline constexpr int kMaxDomainId = 232;

/// The domain of a `ROS_DOMAIN_ID` value: null or "" is 0; otherwise a decimal whole number in
/// [0, kMaxDomainId]. Throws `NameError` quoting the value.
inline int domain_id_from(const char* value) {
  if (value == nullptr || *value == '\0') return 0;
  int id = 0;
  for (const char* p = value; *p != '\0'; ++p) {
    if (*p < '0' || *p > '9' || id > kMaxDomainId)
      throw NameError(std::string("ROS_DOMAIN_ID='") + value + "' is not a domain id in [0, " +
                      std::to_string(kMaxDomainId) + "]");
    id = 10 * id + (*p - '0');
  }
  if (id > kMaxDomainId)
    throw NameError(std::string("ROS_DOMAIN_ID='") + value + "' is not a domain id in [0, " +
                    std::to_string(kMaxDomainId) + "]");
  return id;
}

/// The domain this process is in: `ROS_DOMAIN_ID` from the environment (see `domain_id_from`).
inline int domain_id_from_environment() { return domain_id_from(std::getenv("ROS_DOMAIN_ID")); }

/// `builtin_interfaces/Time` as numbers: seconds and nanoseconds in [0, 1e9), so that
/// sec + nanosec × 1e-9 is the time (sec is negative before the epoch, nanosec never is).
struct Stamp {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};

/// Nanoseconds → `Stamp` (floor division: -1 ns is sec −1, nanosec 999 999 999). Seconds that
/// do not fit `int32` (after 2038-01-19 on the system clock) saturate at its limits, with
/// nanosec 0 below and 999 999 999 above, so the stamp never wraps.
constexpr Stamp stamp_from_ns(std::int64_t ns) noexcept {
  std::int64_t sec = ns / 1'000'000'000;
  std::int64_t rem = ns % 1'000'000'000;
  if (rem < 0) {
    rem += 1'000'000'000;
    sec -= 1;
  }
  if (sec > INT32_MAX) return {INT32_MAX, 999'999'999u};
  if (sec < INT32_MIN) return {INT32_MIN, 0u};
  return {static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(rem)};
}

/// `Stamp` → nanoseconds (exact for every stamp; nanosec ≥ 1e9 is taken as it comes).
constexpr std::int64_t ns_from_stamp(Stamp s) noexcept {
  return std::int64_t{s.sec} * 1'000'000'000 + std::int64_t{s.nanosec};
}

}  // namespace parallax::ros2
