/// @file
/// The feature channel of the lab (thesis §5.1) over DDS: the vision side publishes each stereo
/// frame's marker pixels as `parallax_msgs/StereoPixels`, the robot side takes them through the
/// same acceptance rule as the UDP link (`io::SequenceGate`: in sequence, not late, not from
/// the future) after checking each sample whole (`stereo_pixels_from`). Docs: ros2.md, "The
/// lab over DDS".
///
/// Time. On the UDP link the capture stamps are `CLOCK_MONOTONIC`, shared by both ends on one
/// host. A ROS 2 stamp is the system clock (ROS time). So the publisher writes capture +
/// (system − monotonic), and the subscriber subtracts its own (system − monotonic). Each
/// offset is read at the call, and on one host the two agree to a few microseconds. Across
/// hosts, the system clocks must be synchronised (PTP or NTP), as ROS 2 assumes.
#pragma once

#include <time.h>

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "parallax/io/feature_channel.hpp"
#include "parallax/ros2/convert.hpp"
#include "parallax/ros2/dds.hpp"

namespace parallax::ros2 {

/// The system clock (`CLOCK_REALTIME`) minus the monotonic clock (`CLOCK_MONOTONIC`) [ns],
/// now: a monotonic time + this is its ROS time.
inline std::int64_t system_minus_monotonic_ns() noexcept {
  timespec m{}, r{};
  (void)clock_gettime(CLOCK_MONOTONIC, &m);
  (void)clock_gettime(CLOCK_REALTIME, &r);
  return (std::int64_t{r.tv_sec} - std::int64_t{m.tv_sec}) * 1'000'000'000 +
         (std::int64_t{r.tv_nsec} - std::int64_t{m.tv_nsec});
}

/// Vision side: numbers and publishes feature sets (sensor-data QoS, as the UDP link is best
/// effort too).
class FeaturePublisher {
 public:
  FeaturePublisher(Participant& p, std::string_view topic = "/parallax/features",
                   std::string frame_id = "left_camera_optical_frame")
      : writer_(p, topic, Qos::sensor_data()), sample_(std::move(frame_id)) {}

  /// Publishes `m` with the next sequence number (`m.sequence` is overwritten), its monotonic
  /// capture time as ROS time. False if DDS refused it.
  bool send(io::framed::StereoPixels m) noexcept {
    m.sequence = ++sequence_;
    m.capture_ns = static_cast<std::uint64_t>(static_cast<std::int64_t>(m.capture_ns) +
                                              system_minus_monotonic_ns());
    sample_.set(m);
    return writer_.write(sample_.msg());
  }
  std::uint32_t sequence() const noexcept { return sequence_; }
  Writer<msg::StereoPixels>& writer() noexcept { return writer_; }
  const Writer<msg::StereoPixels>& writer() const noexcept { return writer_; }

 private:
  Writer<msg::StereoPixels> writer_;
  StereoPixelsSample sample_;
  std::uint32_t sequence_ = 0;
};

/// Robot side: takes, checks and gates feature sets, with the interface and the rule of
/// `io::FeatureReceiver` (a malformed sample counts as `Rejection::malformed`, its problem in
/// `last_check()`).
class FeatureSubscriber {
 public:
  FeatureSubscriber(Participant& p, std::string_view topic = "/parallax/features",
                    std::int64_t max_age_ns = 100'000'000)
      : reader_(p, topic, Qos::sensor_data()), gate_(max_age_ns) {}

  /// Takes every sample waiting and keeps the newest acceptable one in `latest()`, all of
  /// this call counted as received at `now_ns` (monotonic). Does not wait. Returns how many
  /// were accepted.
  int poll(std::int64_t now_ns) noexcept {
    int accepted = 0;
    while (reader_.take_next()) {
      io::framed::StereoPixels m;
      const SampleCheck c = stereo_pixels_from(reader_.latest(), m);
      if (!c.ok()) {
        last_check_ = c;
        reject(io::Rejection::malformed);
        continue;
      }
      const std::int64_t stamp = static_cast<std::int64_t>(m.capture_ns);
      const std::int64_t capture = stamp - system_minus_monotonic_ns();
      m.capture_ns = static_cast<std::uint64_t>(capture < 0 ? 0 : capture);
      io::Rejection why{};
      if (!gate_.admit(m.sequence, capture, now_ns, &why)) {
        reject(why);
        continue;
      }
      latest_ = m;
      latest_stamp_ns_ = stamp;
      ++accepted;
      ++accepted_total_;
    }
    return accepted;
  }

  /// The newest accepted feature set, capture time monotonic (valid once `has_features()`).
  const io::framed::StereoPixels& latest() const noexcept { return latest_; }
  /// The header stamp `latest()` arrived with [ns, ROS time], as sent: a command computed
  /// from it carries this stamp exactly.
  std::int64_t latest_stamp_ns() const noexcept { return latest_stamp_ns_; }
  bool has_features() const noexcept { return gate_.has_accepted(); }
  /// Age [s] of the newest accepted features at `now_ns`: `io::SequenceGate::age_s`.
  double age_s(std::int64_t now_ns) const noexcept { return gate_.age_s(now_ns); }
  const io::SequenceGate& gate() const noexcept { return gate_; }
  long accepted() const noexcept { return accepted_total_; }
  long rejected(io::Rejection r) const noexcept { return rejected_[static_cast<std::size_t>(r)]; }
  /// The problem of the last malformed sample.
  SampleCheck last_check() const noexcept { return last_check_; }
  Reader<msg::StereoPixels>& reader() noexcept { return reader_; }
  const Reader<msg::StereoPixels>& reader() const noexcept { return reader_; }

 private:
  void reject(io::Rejection r) noexcept { ++rejected_[static_cast<std::size_t>(r)]; }

  Reader<msg::StereoPixels> reader_;
  io::SequenceGate gate_;
  io::framed::StereoPixels latest_{};
  std::int64_t latest_stamp_ns_ = 0;
  std::array<long, static_cast<std::size_t>(io::Rejection::count_)> rejected_{};
  SampleCheck last_check_{};
  long accepted_total_ = 0;
};

/// A `sensor_msgs/JointState` of N joint positions [rad] with fixed storage, names given at
/// construction (set `noexcept`, no allocation).
template <int N>
class JointStateSample {
 public:
  explicit JointStateSample(const std::array<std::string, N>& names) : names_(names) {
    for (int i = 0; i < N; ++i) name_ptrs_[i] = names_[i].data();
    msg_.header.frame_id = empty_;
    msg_.name = {N, N, name_ptrs_.data(), false};
    msg_.position = {N, N, position_.data(), false};
  }
  JointStateSample(const JointStateSample&) = delete;
  JointStateSample& operator=(const JointStateSample&) = delete;

  /// Positions `q` [rad], stamped `stamp_ns` (ROS time).
  template <class Vec>
  void set(const Vec& q, std::int64_t stamp_ns) noexcept {
    msg_.header.stamp = to_time(stamp_ns);
    for (int i = 0; i < N; ++i) position_[static_cast<std::size_t>(i)] = q(i);
  }
  const msg::JointState& msg() const noexcept { return msg_; }

 private:
  std::array<std::string, N> names_;
  std::array<char*, N> name_ptrs_{};
  std::array<double, N> position_{};
  char empty_[1] = {'\0'};
  msg::JointState msg_{};
};

/// The positions of a received `JointState` in the order of `names`: each name looked up in
/// the message (ROS does not fix the order). Refused whole, `q` untouched, when a name is
/// missing, the positions are fewer than the names, or a position is not finite.
template <int N, class Vec>
SampleCheck joint_positions_from(const msg::JointState& m, const std::array<std::string, N>& names,
                                 Vec& q) noexcept {
  if (m.position._length != m.name._length)
    return {Status::invalid_argument, "position and name differ in length"};
  if (m.name._length > 0 && (m.name._buffer == nullptr || m.position._buffer == nullptr))
    return {Status::invalid_argument, "a sequence without its buffer"};
  std::array<double, N> found{};
  for (int i = 0; i < N; ++i) {
    bool have = false;
    for (std::uint32_t k = 0; k < m.name._length && !have; ++k) {
      const char* n = m.name._buffer[k];
      if (n != nullptr && names[static_cast<std::size_t>(i)] == n) {
        found[static_cast<std::size_t>(i)] = m.position._buffer[k];
        have = true;
      }
    }
    if (!have) return {Status::invalid_argument, "a joint name is missing"};
    if (!std::isfinite(found[static_cast<std::size_t>(i)]))
      return {Status::non_finite_input, "a non-finite position"};
  }
  for (int i = 0; i < N; ++i) q(i) = found[static_cast<std::size_t>(i)];
  return {};
}

}  // namespace parallax::ros2
