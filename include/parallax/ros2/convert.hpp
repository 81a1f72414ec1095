/// @file
/// Parallax's values as ROS 2 samples and back, for the cyclic path: samples that own fixed
/// storage (filled `noexcept`, no allocation), and checks of received samples that refuse a
/// malformed one whole, naming what was wrong (docs/ros2.md).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "parallax/core/types.hpp"
#include "parallax/io/framed.hpp"
#include "parallax/ros2/messages.hpp"

namespace parallax::ros2 {

/// A `geometry_msgs/TwistStamped` of the servo's twist: linear = v.head<3>() [m/s],
/// angular = v.tail<3>() [rad/s], in the frame named at construction (the sensor frame).
class TwistStampedSample {
 public:
  explicit TwistStampedSample(std::string frame_id) : frame_(std::move(frame_id)) {
    msg_.header.frame_id = frame_.data();
  }
  TwistStampedSample(const TwistStampedSample&) = delete;
  TwistStampedSample& operator=(const TwistStampedSample&) = delete;

  /// The twist, stamped `stamp_ns` (the capture time of the features it was computed from).
  void set(const Twist<double>& v, std::int64_t stamp_ns) noexcept {
    msg_.header.stamp = to_time(stamp_ns);
    msg_.twist.linear = {v(0), v(1), v(2)};
    msg_.twist.angular = {v(3), v(4), v(5)};
  }
  const msg::TwistStamped& msg() const noexcept { return msg_; }

 private:
  std::string frame_;
  msg::TwistStamped msg_{};
};

/// The twist of a `TwistStamped` (linear, then angular).
inline Twist<double> twist_of(const msg::TwistStamped& m) noexcept {
  Twist<double> v;
  v << m.twist.linear.x, m.twist.linear.y, m.twist.linear.z, m.twist.angular.x, m.twist.angular.y,
      m.twist.angular.z;
  return v;
}

/// Why a received sample was refused: `Status::ok` with `what` null, or a status and a
/// static description of the first problem found.
struct SampleCheck {
  Status status = Status::ok;
  const char* what = nullptr;
  constexpr bool ok() const noexcept { return status == Status::ok; }
};

/// A `parallax_msgs/StereoPixels` with storage for `io::framed::kMaxPoints` points: the
/// features the vision process sends, as on the UDP link (`io::framed::StereoPixels`).
class StereoPixelsSample {
 public:
  explicit StereoPixelsSample(std::string frame_id) : frame_(std::move(frame_id)) {
    msg_.header.frame_id = frame_.data();
    msg_.pixels = {static_cast<std::uint32_t>(pixels_.size()), 0, pixels_.data(), false};
    msg_.left_valid = {static_cast<std::uint32_t>(left_.size()), 0, left_.data(), false};
    msg_.right_valid = {static_cast<std::uint32_t>(right_.size()), 0, right_.data(), false};
  }
  StereoPixelsSample(const StereoPixelsSample&) = delete;
  StereoPixelsSample& operator=(const StereoPixelsSample&) = delete;

  /// The sample of `f`: stamp = f.capture_ns, frame_number = f.sequence, its `count` points
  /// (at most kMaxPoints; more are cut). The wire struct's send time has no field here: DDS
  /// gives every sample its writer's source timestamp.
  void set(const io::framed::StereoPixels& f) noexcept {
    const std::uint32_t n = f.count < io::framed::kMaxPoints ? f.count : io::framed::kMaxPoints;
    msg_.header.stamp = to_time(static_cast<std::int64_t>(f.capture_ns));
    msg_.frame_number = f.sequence;
    for (std::uint32_t i = 0; i < n; ++i) {
      for (std::uint32_t c = 0; c < 4; ++c) pixels_[4 * i + c] = f.px[i][c];
      left_[i] = f.left_valid[i];
      right_[i] = f.right_valid[i];
    }
    msg_.pixels._length = 4 * n;
    msg_.left_valid._length = n;
    msg_.right_valid._length = n;
  }
  const msg::StereoPixels& msg() const noexcept { return msg_; }

 private:
  std::string frame_;
  std::array<double, 4 * io::framed::kMaxPoints> pixels_{};
  std::array<bool, io::framed::kMaxPoints> left_{}, right_{};
  msg::StereoPixels msg_{};
};

/// A received `StereoPixels` as the wire struct, checked whole first: left_valid and
/// right_valid have one entry per point, pixels four, at most kMaxPoints points, every pixel
/// of a valid point finite, the stamp not before the epoch. On any problem `out` is left as
/// it was and the check names the problem. `out.timestamp_ns` (the UDP link's send time) is
/// set to 0: over DDS the send time is the sample's source timestamp (`Reader::source_ns`).
inline SampleCheck stereo_pixels_from(const msg::StereoPixels& m,
                                      io::framed::StereoPixels& out) noexcept {
  const std::uint32_t n = m.left_valid._length;
  if (m.right_valid._length != n)
    return {Status::invalid_argument, "right_valid and left_valid differ in length"};
  if (m.pixels._length != 4 * static_cast<std::uint64_t>(n))
    return {Status::invalid_argument, "pixels is not 4 values per point"};
  if (n > io::framed::kMaxPoints) return {Status::invalid_argument, "more than 32 points"};
  if ((n > 0 && (m.pixels._buffer == nullptr || m.left_valid._buffer == nullptr ||
                 m.right_valid._buffer == nullptr)))
    return {Status::invalid_argument, "a sequence without its buffer"};
  if (m.header.stamp.sec < 0) return {Status::invalid_argument, "stamp before the epoch"};
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!m.left_valid._buffer[i] && !m.right_valid._buffer[i]) continue;
    for (std::uint32_t c = 0; c < 4; ++c)
      if (!std::isfinite(m.pixels._buffer[4 * i + c]))
        return {Status::non_finite_input, "a non-finite pixel of a valid point"};
  }
  out.sequence = m.frame_number;
  out.capture_ns = static_cast<std::uint64_t>(to_ns(m.header.stamp));
  out.timestamp_ns = 0;
  out.count = n;
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t c = 0; c < 4; ++c) out.px[i][c] = m.pixels._buffer[4 * i + c];
    out.left_valid[i] = m.left_valid._buffer[i];
    out.right_valid[i] = m.right_valid._buffer[i];
  }
  return {};
}

}  // namespace parallax::ros2
