/// @file
/// Overflow-safe time arithmetic on 64-bit nanosecond clocks (docs/conventions.md
/// "Time"). Every watchdog in the library measures age with these on its own monotonic clock;
/// a timestamp a sender supplied is only compared, never trusted to extend an age. Defined
/// for every pair of 64-bit inputs (no signed overflow), constexpr and noexcept.
#pragma once

#include <cstdint>
#include <limits>

namespace parallax {

/// `to − from` [ns], saturated to [INT64_MIN, INT64_MAX]: a difference that does not fit is
/// reported as the largest one of its sign, never wrapped.
constexpr std::int64_t elapsed_ns(std::int64_t from, std::int64_t to) noexcept {
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  if ((from < 0) == (to < 0)) return to - from;             // same sign: cannot overflow
  if (to >= 0) return to > kMax + from ? kMax : to - from;  // from < 0: can only overflow up
  return to < kMin + from ? kMin : to - from;               // from ≥ 0: can only overflow down
}

/// `t + d` [ns], saturated like `elapsed_ns`.
constexpr std::int64_t advance_ns(std::int64_t t, std::int64_t d) noexcept {
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  if (d > 0 && t > kMax - d) return kMax;
  if (d < 0 && t < kMin - d) return kMin;
  return t + d;
}

/// Seconds → nanoseconds, rounded toward zero and saturated (NaN gives 0).
constexpr std::int64_t seconds_to_ns(double s) noexcept {
  if (!(s == s)) return 0;
  if (s >= 9.2e9) return std::numeric_limits<std::int64_t>::max();
  if (s <= -9.2e9) return std::numeric_limits<std::int64_t>::min();
  return static_cast<std::int64_t>(s * 1e9);
}

/// A u64 time from the wire as a signed clock value: false (and `*out` untouched) when it
/// exceeds INT64_MAX, which no CLOCK_MONOTONIC or CLOCK_REALTIME reading does before 2262.
constexpr bool wire_time_ns(std::uint64_t wire, std::int64_t* out) noexcept {
  if (wire > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) return false;
  *out = static_cast<std::int64_t>(wire);
  return true;
}

}  // namespace parallax
