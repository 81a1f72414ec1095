/// @file
/// The feature channel of thesis §5.1: the vision PC sends each stereo feature set over UDP
/// (framed format, type 2), the robot PC receives it for the servo. The receiver acts only on
/// a packet that is well formed, newer than every packet it has acted on (by sequence number,
/// with wrap-around), and not late (capture time older than `max_age_ns`); it counts every
/// rejection by reason and gives the servo's watchdog the age of the newest accepted features.
///
/// Times are nanoseconds of one clock both ends share: `CLOCK_MONOTONIC` on one host, or a
/// clock synchronized by PTP/NTP across two (the sender stamps the capture time; the receiver
/// compares it with its `now_ns`). Sending and receiving are allocation-free and noexcept;
/// construction throws like `UdpSocket`.
#pragma once

#include <array>
#include <limits>
#include <stdexcept>

#include "parallax/io/framed.hpp"
#include "parallax/io/udp_socket.hpp"

namespace parallax::io {

/// Why the receiver did not act on a packet.
enum class Rejection : std::uint8_t {
  malformed,  ///< failed decoding (see `last_wire_status`)
  duplicate,  ///< the same sequence number as the newest accepted
  reordered,  ///< an older sequence number than the newest accepted
  late,       ///< captured more than `max_age_ns` before it was received
  truncated,  ///< larger than any valid packet
  count_      ///< (number of reasons)
};

constexpr const char* to_string(Rejection r) noexcept {
  switch (r) {
    case Rejection::malformed: return "malformed";
    case Rejection::duplicate: return "duplicate";
    case Rejection::reordered: return "reordered";
    case Rejection::late: return "late";
    case Rejection::truncated: return "truncated";
    case Rejection::count_: break;
  }
  return "unknown";
}

/// The acceptance rule alone (no socket): newer-than-newest by serial-number arithmetic
/// (RFC 1982 style on u32: `b` is newer than `a` when 0 < b − a < 2³¹), and not late.
class SequenceGate {
 public:
  explicit SequenceGate(std::int64_t max_age_ns = 100'000'000) : max_age_ns_(max_age_ns) {
    if (!(max_age_ns > 0)) throw std::invalid_argument("parallax::io::SequenceGate: max_age_ns must be > 0");
  }

  /// true: act on it (and it becomes the newest); false: `*why` says why not.
  bool admit(std::uint32_t sequence, std::int64_t capture_ns, std::int64_t now_ns,
             Rejection* why) noexcept {
    if (have_) {
      const std::uint32_t ahead = sequence - newest_;
      if (ahead == 0) {
        *why = Rejection::duplicate;
        return false;
      }
      if (ahead >= 0x80000000u) {
        *why = Rejection::reordered;
        return false;
      }
    }
    if (now_ns - capture_ns > max_age_ns_) {
      *why = Rejection::late;
      return false;
    }
    newest_ = sequence;
    newest_capture_ns_ = capture_ns;
    have_ = true;
    return true;
  }

  bool has_accepted() const noexcept { return have_; }
  std::uint32_t newest_sequence() const noexcept { return newest_; }
  std::int64_t newest_capture_ns() const noexcept { return newest_capture_ns_; }
  std::int64_t max_age_ns() const noexcept { return max_age_ns_; }

 private:
  std::int64_t max_age_ns_;
  std::uint32_t newest_ = 0;
  std::int64_t newest_capture_ns_ = 0;
  bool have_ = false;
};

/// Vision side: numbers and sends feature sets to the robot PC.
class FeatureSender {
 public:
  FeatureSender(const std::string& host, std::uint16_t port) : socket_(UdpSocket::connect(host, port)) {}

  /// Sends `m` with the next sequence number (the caller's `m.sequence` is overwritten) and
  /// `timestamp_ns` = `now_ns`. Returns the codec's status as an IoStatus::error if it
  /// refused the message (`last_wire_status` says why).
  IoStatus send(framed::StereoFeatures m, std::int64_t now_ns) noexcept {
    m.sequence = ++sequence_;
    m.timestamp_ns = static_cast<std::uint64_t>(now_ns);
    std::size_t n = 0;
    last_wire_ = framed::encode(m, buffer_.data(), buffer_.size(), &n);
    if (last_wire_ != WireStatus::ok) return IoStatus::error;
    return socket_.send(buffer_.data(), n, 0);
  }

  WireStatus last_wire_status() const noexcept { return last_wire_; }
  std::uint32_t sequence() const noexcept { return sequence_; }
  UdpSocket& socket() noexcept { return socket_; }

 private:
  UdpSocket socket_;
  std::array<std::uint8_t, framed::kMaxPacketSize> buffer_{};
  std::uint32_t sequence_ = 0;
  WireStatus last_wire_ = WireStatus::ok;
};

/// Robot side: receives, validates and gates feature sets.
class FeatureReceiver {
 public:
  FeatureReceiver(const std::string& host, std::uint16_t port, std::int64_t max_age_ns = 100'000'000)
      : socket_(UdpSocket::bind(host, port)), gate_(max_age_ns) {}

  /// Reads every datagram waiting (waiting up to `timeout_ms` for the first) and keeps the
  /// newest acceptable one in `latest()`. Returns how many were accepted in this call.
  int poll(int timeout_ms, std::int64_t now_ns) noexcept {
    int accepted = 0;
    for (;;) {
      std::size_t n = 0;
      const IoStatus st = socket_.receive(buffer_.data(), buffer_.size(), &n, timeout_ms);
      timeout_ms = 0;
      if (st == IoStatus::timeout || st == IoStatus::error) return accepted;
      if (st == IoStatus::truncated) {
        reject(Rejection::truncated);
        continue;
      }
      framed::StereoFeatures m;
      last_wire_ = framed::decode(buffer_.data(), n, m);
      if (last_wire_ != WireStatus::ok) {
        reject(Rejection::malformed);
        continue;
      }
      Rejection why{};
      if (!gate_.admit(m.sequence, static_cast<std::int64_t>(m.capture_ns), now_ns, &why)) {
        reject(why);
        continue;
      }
      latest_ = m;
      ++accepted;
      ++accepted_total_;
    }
  }

  /// The newest accepted feature set (valid once `has_features()`).
  const framed::StereoFeatures& latest() const noexcept { return latest_; }
  bool has_features() const noexcept { return gate_.has_accepted(); }
  /// Age [s] of the newest accepted features at `now_ns`, for the servo's watchdog
  /// (`Servo::Config::stale_timeout`); +inf before the first.
  double age_s(std::int64_t now_ns) const noexcept {
    return gate_.has_accepted() ? 1e-9 * static_cast<double>(now_ns - gate_.newest_capture_ns())
                                : std::numeric_limits<double>::infinity();
  }
  long accepted() const noexcept { return accepted_total_; }
  long rejected(Rejection r) const noexcept { return rejected_[static_cast<std::size_t>(r)]; }
  Rejection last_rejection() const noexcept { return last_rejection_; }
  WireStatus last_wire_status() const noexcept { return last_wire_; }
  std::uint16_t port() const noexcept { return socket_.local_port(); }

 private:
  void reject(Rejection r) noexcept {
    ++rejected_[static_cast<std::size_t>(r)];
    last_rejection_ = r;
  }

  UdpSocket socket_;
  SequenceGate gate_;
  std::array<std::uint8_t, framed::kMaxPacketSize> buffer_{};
  framed::StereoFeatures latest_{};
  std::array<long, static_cast<std::size_t>(Rejection::count_)> rejected_{};
  Rejection last_rejection_ = Rejection::malformed;
  WireStatus last_wire_ = WireStatus::ok;
  long accepted_total_ = 0;
};

}  // namespace parallax::io
