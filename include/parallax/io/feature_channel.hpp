/// @file
/// The feature channel of thesis §5.1: the vision PC sends each stereo feature set over UDP
/// (framed format, type 2), the robot PC receives it for the servo. The receiver acts only on
/// a packet that is well formed, in sequence (`SequenceGate`), not late and not from the
/// future; it counts every rejection by reason and gives the servo's watchdog the age of the
/// newest accepted features.
///
/// Time (docs/conventions.md, "Time"). Capture stamps are nanoseconds of a clock
/// both ends share (`CLOCK_MONOTONIC` on one host, PTP/NTP across two). They are used only to
/// refuse a packet — captured more than `max_age_ns` before the receiver's `now_ns` (late),
/// or more than `max_skew_ns` after it (future, including any wire value above INT64_MAX) —
/// and for the latency at receipt. The age the watchdog sees is that latency (in
/// [0, max_age]) plus the time since receipt on the receiver's own clock, so no stamp can
/// make features look fresh; a receiver clock that went back gives age +inf.
///
/// Sequence (docs/conventions.md, "Sequence"). A packet is in sequence when its number is
/// 1 … `max_gap` ahead of the newest accepted (u32, wrapping). Anything else — behind, or far
/// ahead — is refused, but when it was captured after the newest accepted it counts toward a
/// resynchronisation: after `resync_packets` such packets in a row, each 1 … `max_gap` ahead
/// of the one before (a sender that restarted, or jumped), the gate follows the new numbering;
/// after a silence of `max_age_ns` on the receiver's clock the first timely packet is accepted
/// whatever its number. So a restart costs at most `resync_packets − 1` packets, and no single
/// number can lock the gate out. Sending and receiving are allocation-free and noexcept;
/// construction throws like `UdpSocket`.
#pragma once

#include <array>
#include <chrono>
#include <limits>
#include <stdexcept>

#include "parallax/core/clock.hpp"
#include "parallax/io/framed.hpp"
#include "parallax/io/udp_socket.hpp"

namespace parallax::io {

/// Why the receiver did not act on a packet.
enum class Rejection : std::uint8_t {
  malformed,      ///< failed decoding (see `last_wire_status`)
  duplicate,      ///< the same sequence number as the newest accepted
  reordered,      ///< an older sequence number than the newest accepted
  late,           ///< captured more than `max_age_ns` before it was received
  truncated,      ///< larger than any valid packet
  future,         ///< captured more than `max_skew_ns` after it was received
  out_of_window,  ///< more than `max_gap` ahead of the newest accepted (not yet resynchronised)
  count_          ///< (number of reasons)
};

constexpr const char* to_string(Rejection r) noexcept {
  switch (r) {
    case Rejection::malformed:
      return "malformed";
    case Rejection::duplicate:
      return "duplicate";
    case Rejection::reordered:
      return "reordered";
    case Rejection::late:
      return "late";
    case Rejection::truncated:
      return "truncated";
    case Rejection::future:
      return "future";
    case Rejection::out_of_window:
      return "out_of_window";
    case Rejection::count_:
      break;
  }
  return "unknown";
}

/// The acceptance rule alone (no socket): see the file comment.
class SequenceGate {
 public:
  struct Config {
    std::int64_t max_age_ns = 100'000'000;  ///< > 0: older captures are late
    std::int64_t max_skew_ns = 5'000'000;   ///< ≥ 0: captures this far after now are accepted
    std::uint32_t max_gap = 1000;  ///< 1 … 2³¹ − 1: the most packets that may be lost
    int resync_packets = 3;        ///< ≥ 1: consistent packets that adopt a new numbering
  };

  explicit SequenceGate(std::int64_t max_age_ns = 100'000'000)
      : SequenceGate(config_with_age(max_age_ns)) {}

  explicit SequenceGate(const Config& config) : config_(config) {
    if (!(config.max_age_ns > 0))
      throw std::invalid_argument("parallax::io::SequenceGate: max_age_ns must be > 0");
    if (!(config.max_skew_ns >= 0))
      throw std::invalid_argument("parallax::io::SequenceGate: max_skew_ns must be >= 0");
    if (!(config.max_gap >= 1 && config.max_gap < 0x80000000u))
      throw std::invalid_argument("parallax::io::SequenceGate: max_gap must be in [1, 2^31 - 1]");
    if (!(config.resync_packets >= 1 && config.resync_packets <= 1000))
      throw std::invalid_argument(
          "parallax::io::SequenceGate: resync_packets must be in [1, 1000]");
  }

  /// true: act on it (and it becomes the newest); false: `*why` says why not. `now_ns` is the
  /// receiver's clock at receipt.
  bool admit(std::uint32_t sequence, std::int64_t capture_ns, std::int64_t now_ns,
             Rejection* why) noexcept {
    const std::int64_t latency = elapsed_ns(capture_ns, now_ns);
    if (latency < -config_.max_skew_ns) return refuse(why, Rejection::future);
    if (latency > config_.max_age_ns) return refuse(why, Rejection::late);
    if (have_) {
      const bool silent =
          elapsed_ns(accepted_now_ns_, now_ns) > config_.max_age_ns || now_ns < accepted_now_ns_;
      const std::uint32_t ahead = sequence - newest_;
      if (ahead == 0 && !silent) return refuse(why, Rejection::duplicate);
      if (!(ahead >= 1 && ahead <= config_.max_gap) && !silent) {
        // A delayed packet of the current numbering was captured before the newest: it is
        // refused and never counts toward a resynchronisation.
        if (capture_ns <= newest_capture_ns_)
          return refuse(why,
                        ahead >= 0x80000000u ? Rejection::reordered : Rejection::out_of_window);
        const std::uint32_t step = sequence - candidate_;
        candidates_ =
            (candidates_ > 0 && step >= 1 && step <= config_.max_gap) ? candidates_ + 1 : 1;
        candidate_ = sequence;
        if (candidates_ < config_.resync_packets)
          return refuse(why,
                        ahead >= 0x80000000u ? Rejection::reordered : Rejection::out_of_window);
        ++resyncs_;
      } else if (!(ahead >= 1 && ahead <= config_.max_gap)) {
        ++resyncs_;
      }
    }
    candidates_ = 0;
    newest_ = sequence;
    newest_capture_ns_ = capture_ns;
    accepted_now_ns_ = now_ns;
    have_ = true;
    return true;
  }

  bool has_accepted() const noexcept { return have_; }
  std::uint32_t newest_sequence() const noexcept { return newest_; }
  std::int64_t newest_capture_ns() const noexcept { return newest_capture_ns_; }
  /// The receiver's clock when the newest was accepted.
  std::int64_t newest_receipt_ns() const noexcept { return accepted_now_ns_; }
  std::int64_t max_age_ns() const noexcept { return config_.max_age_ns; }
  const Config& config() const noexcept { return config_; }
  /// How many times the gate adopted a new numbering (sender restart or jump).
  long resynchronisations() const noexcept { return resyncs_; }

  /// Age [s] at `now_ns` of the newest accepted packet: its latency at receipt, clamped to
  /// [0, max_age], plus the receiver-clock time since receipt; +inf before the first or when
  /// `now_ns` is before the receipt (the receiver's clock went back).
  double age_s(std::int64_t now_ns) const noexcept {
    if (!have_ || now_ns < accepted_now_ns_) return std::numeric_limits<double>::infinity();
    std::int64_t latency = elapsed_ns(newest_capture_ns_, accepted_now_ns_);
    latency = latency < 0 ? 0 : latency;
    return 1e-9 * static_cast<double>(latency) +
           1e-9 * static_cast<double>(elapsed_ns(accepted_now_ns_, now_ns));
  }

 private:
  static Config config_with_age(std::int64_t max_age_ns) noexcept {
    Config c;
    c.max_age_ns = max_age_ns;
    return c;
  }
  static bool refuse(Rejection* why, Rejection r) noexcept {
    *why = r;
    return false;
  }

  Config config_;
  std::uint32_t newest_ = 0;
  std::int64_t newest_capture_ns_ = 0;
  std::int64_t accepted_now_ns_ = 0;
  bool have_ = false;
  std::uint32_t candidate_ = 0;
  int candidates_ = 0;
  long resyncs_ = 0;
};

/// Vision side: numbers and sends feature sets to the robot PC.
class FeatureSender {
 public:
  FeatureSender(const std::string& host, std::uint16_t port)
      : socket_(UdpSocket::connect(host, port)) {}

  /// Sends `m` with the next sequence number (the caller's `m.sequence` is overwritten) and
  /// `timestamp_ns` = `now_ns`. Returns the codec's status as an IoStatus::error if it
  /// refused the message (`last_wire_status` says why).
  IoStatus send(framed::StereoPixels m, std::int64_t now_ns) noexcept {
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
  FeatureReceiver(const std::string& host, std::uint16_t port,
                  std::int64_t max_age_ns = 100'000'000)
      : socket_(UdpSocket::bind(host, port)), gate_(max_age_ns) {}
  FeatureReceiver(const std::string& host, std::uint16_t port, const SequenceGate::Config& gate)
      : socket_(UdpSocket::bind(host, port)), gate_(gate) {}

  /// The receiver's own clock: `CLOCK_MONOTONIC` (std::chrono::steady_clock) [ns].
  static std::int64_t monotonic_ns() noexcept {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }

  /// Reads every datagram waiting (waiting up to `timeout_ms` for the first) and keeps the
  /// newest acceptable one in `latest()`; each is stamped at receipt with `monotonic_ns()`.
  /// Returns how many were accepted in this call.
  int poll(int timeout_ms) noexcept { return poll_impl(timeout_ms, 0, true); }

  /// As above with an injected clock (simulation, tests): every datagram of this call counts
  /// as received at `now_ns`. With `timeout_ms` > 0 a datagram captured during the wait may
  /// be refused as future if the wait exceeds `max_skew_ns`: poll with 0 or use `poll(ms)`.
  int poll(int timeout_ms, std::int64_t now_ns) noexcept {
    return poll_impl(timeout_ms, now_ns, false);
  }

 private:
  int poll_impl(int timeout_ms, std::int64_t now_ns, bool own_clock) noexcept {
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
      framed::StereoPixels m;
      last_wire_ = framed::decode(buffer_.data(), n, m);
      if (last_wire_ != WireStatus::ok) {
        reject(Rejection::malformed);
        continue;
      }
      Rejection why{};
      std::int64_t capture = 0;
      if (!wire_time_ns(m.capture_ns, &capture)) {  // beyond INT64_MAX: no clock reads that
        reject(Rejection::future);
        continue;
      }
      if (own_clock) now_ns = monotonic_ns();
      if (!gate_.admit(m.sequence, capture, now_ns, &why)) {
        reject(why);
        continue;
      }
      latest_ = m;
      ++accepted;
      ++accepted_total_;
    }
  }

 public:
  /// The newest accepted feature set (valid once `has_features()`).
  const framed::StereoPixels& latest() const noexcept { return latest_; }
  bool has_features() const noexcept { return gate_.has_accepted(); }
  /// Age [s] of the newest accepted features at `now_ns` on the receiver's clock, for the
  /// servo's watchdog (`Servo::Config::stale_timeout`): `SequenceGate::age_s`; +inf before
  /// the first.
  double age_s(std::int64_t now_ns) const noexcept { return gate_.age_s(now_ns); }
  /// As above on the receiver's own clock.
  double age_s() const noexcept { return gate_.age_s(monotonic_ns()); }
  const SequenceGate& gate() const noexcept { return gate_; }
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
  framed::StereoPixels latest_{};
  std::array<long, static_cast<std::size_t>(Rejection::count_)> rejected_{};
  Rejection last_rejection_ = Rejection::malformed;
  WireStatus last_wire_ = WireStatus::ok;
  long accepted_total_ = 0;
};

}  // namespace parallax::io
