/// @file
/// Streams joint commands to a robot controller over UDP at a fixed period (thesis §5.1; the
/// DENSO RC8's slave mode takes a position every 8 ms), in any protocol: the writer is a
/// template over its codec type. It takes the servo's joint velocities (or positions) whenever
/// they come, and on every `tick` — which the caller runs at the period — integrates them into
/// the position it sends, starting from the measured position, within the joint position,
/// velocity and acceleration limits (`robot::JointLimits`). It never sends a non-finite
/// value: a NaN/inf command brakes to a hold and is reported. A watchdog brakes to a hold
/// (within the acceleration limit) and reports when no fresh command came within
/// `command_timeout`.
///
/// Time (docs/conventions.md, "Time"): the writer's clock is its `tick`. The age of a
/// command is the larger of (ticks begun since it arrived) × `period` and the tick time now
/// minus the tick time before it arrived, so neither the stamp a command carries nor a tick
/// time can keep a command fresh for more than `command_timeout`. The stamp is used only to
/// refuse a command: one stamped more than `max_clock_skew` after the tick that checks it
/// (a future or a foreign clock), older than `command_timeout`, or older than the last
/// accepted command. A tick time earlier than the last one (the clock went back) drops the
/// command. All time arithmetic saturates (`parallax/core/clock.hpp`). `command_*` and
/// `tick` are noexcept and allocation-free; construction validates and throws.
///
/// A codec type `C` (docs/extending.md) provides `kName`, `kMaxPacketSize` (bytes),
/// `void validate(int joints) const` (throws `std::invalid_argument`) and
/// `WireStatus encode(const double* q_rad, int joints, std::int64_t now_ns, std::uint8_t* out,
/// std::size_t cap, std::size_t* n) noexcept` (may update the codec's own state, e.g. a
/// sequence number). The library's: `RawCodec` (io/raw_doubles.hpp), `FramedCodec`
/// (io/framed.hpp), `BcapCodec` (io/bcap.hpp).
#pragma once

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "parallax/core/clock.hpp"
#include "parallax/io/udp_socket.hpp"
#include "parallax/io/wire.hpp"
#include "parallax/robot/joint_limits.hpp"

namespace parallax::io {

/// What one `tick` did.
struct TickResult {
  Status motion = Status::ok;        ///< ok; saturated (a limit acted); stale_input (watchdog);
                                     ///< non_finite_input (a bad command was replaced by braking)
  IoStatus io = IoStatus::ok;        ///< the send
  WireStatus wire = WireStatus::ok;  ///< the encoding (never fails for finite positions)
};

struct WriterStats {
  long ticks = 0, sent = 0, send_failures = 0;
  long watchdog_ticks = 0, non_finite_commands = 0, limited_ticks = 0;
  long future_commands = 0;     ///< refused: stamped beyond `max_clock_skew` after the tick
  long old_commands = 0;        ///< refused: stamped more than `command_timeout` before the tick
  long reordered_commands = 0;  ///< refused: stamped before the last accepted command
  long clock_faults = 0;        ///< ticks whose time was earlier than the previous tick's
};

template <class Codec, int N = 6>
class JointWriter {
  static_assert(N >= 1 && N <= 16, "parallax::io::JointWriter: 1 to 16 joints");

 public:
  static constexpr int kJoints = N;
  using Joints = Eigen::Matrix<double, N, 1>;

  struct Config {
    Codec codec{};                  ///< the protocol, with its own settings and state
    double period = 0.008;          ///< [s], the controller's cycle (RC8 slave mode: 8 ms)
    double command_timeout = 0.05;  ///< [s] without a fresh command → hold
    double max_clock_skew = 0.001;  ///< [s] a command stamp may lead the tick that checks it
    robot::JointLimits<double, N> limits{};  ///< position, velocity, acceleration limits
  };

  /// `socket` is connected to the controller; `measured_q` [rad] is where the arm is now.
  JointWriter(const Config& config, const Joints& measured_q, UdpSocket socket)
      : config_(config), socket_(std::move(socket)), q_(measured_q) {
    config_.limits.validate();
    if (!(std::isfinite(config_.period) && config_.period > 0 && config_.period <= 1))
      throw std::invalid_argument("parallax::io::JointWriter: period must be in (0, 1] s");
    if (!(std::isfinite(config_.command_timeout) && config_.command_timeout >= config_.period))
      throw std::invalid_argument(
          "parallax::io::JointWriter: command_timeout must be finite and >= period [s]");
    if (!(std::isfinite(config_.command_timeout) && config_.command_timeout <= 3600))
      throw std::invalid_argument("parallax::io::JointWriter: command_timeout must be <= 3600 s");
    if (!(std::isfinite(config_.max_clock_skew) && config_.max_clock_skew >= 0 &&
          config_.max_clock_skew <= 1))
      throw std::invalid_argument(
          "parallax::io::JointWriter: max_clock_skew must be finite and in [0, 1] s");
    timeout_ns_ = seconds_to_ns(config_.command_timeout);
    skew_ns_ = seconds_to_ns(config_.max_clock_skew);
    config_.codec.validate(N);
    if (!config_.limits.within(measured_q))
      throw std::invalid_argument(
          "parallax::io::JointWriter: the measured position must be finite and within the "
          "joint limits");
    qd_.setZero();
  }

  /// A joint-velocity command [rad/s] stamped `now_ns` on the clock the ticks run on. The next
  /// tick checks the stamp (see the file comment); a command stamped before the last accepted
  /// one is dropped at once (the previous command stays). Any other command replaces the previous
  /// one, even if the tick then refuses it: a sender that misbehaves gets a hold.
  void command_velocity(const Joints& qdot, std::int64_t now_ns) noexcept {
    set(qdot, now_ns, false);
  }

  /// A joint-position command [rad]: the writer moves toward it within the limits.
  void command_position(const Joints& q, std::int64_t now_ns) noexcept { set(q, now_ns, true); }

  /// One period: limits, integration, encoding, sending. Call it every `period` with the
  /// time of the caller's monotonic clock.
  TickResult tick(std::int64_t now_ns) noexcept {
    TickResult r = advance(now_ns);
    std::size_t n = 0;
    r.wire = encode(now_ns, &n);
    if (r.wire != WireStatus::ok) {
      r.io = IoStatus::error;
      ++stats_.send_failures;
      return r;
    }
    r.io = socket_.send(buffer_.data(), n, 0);
    if (r.io == IoStatus::ok)
      ++stats_.sent;
    else
      ++stats_.send_failures;
    return r;
  }

  /// `tick` without the encoding and the send: the limits, the watchdog and the integration.
  /// For a caller that sends `position()` itself, such as the b-CAP session, which
  /// must read the controller's reply to every point.
  TickResult advance(std::int64_t now_ns) noexcept {
    TickResult r;
    ++stats_.ticks;
    const double dt = config_.period;
    Joints want = Joints::Zero();
    const bool fresh = check_clock_and_command(now_ns);
    if (!fresh) {
      r.motion = Status::stale_input;
      ++stats_.watchdog_ticks;
    } else if (!all_finite(command_)) {
      r.motion = Status::non_finite_input;
    } else {
      want = position_mode_ ? Joints((command_ - q_) / dt) : command_;
    }
    Joints out;
    const Status lim = config_.limits.limit(q_, want, qd_, dt, out);
    if (r.motion == Status::ok) r.motion = lim;
    if (lim == Status::saturated) ++stats_.limited_ticks;
    const Joints next = q_ + out * dt;
    if (all_finite(next) && all_finite(out)) {
      q_ = next.cwiseMax(config_.limits.lower).cwiseMin(config_.limits.upper);
      qd_ = out;
    } else {  // cannot happen with finite limits; hold the last safe position
      qd_.setZero();
      r.motion = Status::non_finite_input;
    }
    return r;
  }

  const Joints& position() const noexcept { return q_; }  ///< what was last sent [rad]
  const Joints& velocity() const noexcept { return qd_; }
  const WriterStats& stats() const noexcept { return stats_; }
  const Config& config() const noexcept { return config_; }
  /// The codec and its state (e.g. `FramedCodec::sequence`, `BcapCodec::serial`).
  const Codec& codec() const noexcept { return config_.codec; }
  UdpSocket& socket() noexcept { return socket_; }

 private:
  void set(const Joints& v, std::int64_t stamp_ns, bool position) noexcept {
    if (have_accepted_ && stamp_ns < accepted_stamp_ns_) {  // ordering only
      ++stats_.reordered_commands;
      return;
    }
    command_ = v;
    pending_stamp_ns_ = stamp_ns;
    position_mode_ = position;
    pending_ = true;
    have_command_ = false;  // usable once the next tick has checked its stamp
    arrived_after_tick_ = stats_.ticks;
    arrived_clock_ns_ = clock_ns_;
    arrived_before_first_tick_ = !clock_started_;
    if (!all_finite(v)) ++stats_.non_finite_commands;
  }

  /// Advances the writer's clock to `now_ns`, checks a command that arrived since the last
  /// tick, and tells whether the current command is fresh (docs/conventions.md, "Time").
  bool check_clock_and_command(std::int64_t now_ns) noexcept {
    if (clock_started_ && now_ns < clock_ns_) {  // the clock went back: trust no age
      ++stats_.clock_faults;
      have_command_ = pending_ = false;
      have_accepted_ = false;  // stamps from before the jump order nothing after it
      clock_ns_ = now_ns;
      return false;
    }
    const std::int64_t before = clock_started_ ? clock_ns_ : now_ns;
    clock_ns_ = now_ns;
    clock_started_ = true;
    if (pending_) {
      pending_ = false;
      const std::int64_t lead = elapsed_ns(now_ns, pending_stamp_ns_);  // stamp − now
      if (lead > skew_ns_) {
        ++stats_.future_commands;
      } else if (elapsed_ns(pending_stamp_ns_, now_ns) > timeout_ns_) {
        ++stats_.old_commands;
      } else {
        have_command_ = true;
        have_accepted_ = true;
        accepted_stamp_ns_ = pending_stamp_ns_;
        command_ticks_ = arrived_after_tick_;
        command_clock_ns_ = arrived_before_first_tick_ ? before : arrived_clock_ns_;
      }
    }
    if (!have_command_) return false;
    // Age on the writer's own clocks: ticks begun since arrival, and tick time since the last
    // tick before arrival. Both only grow; the larger one counts.
    const double by_ticks = static_cast<double>(stats_.ticks - command_ticks_) * config_.period;
    const double by_clock = 1e-9 * static_cast<double>(elapsed_ns(command_clock_ns_, now_ns));
    return by_ticks <= config_.command_timeout && by_clock <= config_.command_timeout;
  }

  WireStatus encode(std::int64_t now_ns, std::size_t* n) noexcept {
    return config_.codec.encode(q_.data(), N, now_ns, buffer_.data(), buffer_.size(), n);
  }

  Config config_;
  UdpSocket socket_;
  Joints q_, qd_;
  Joints command_ = Joints::Zero();
  std::int64_t timeout_ns_ = 0, skew_ns_ = 0;
  std::int64_t clock_ns_ = 0;  // the last tick's time: the writer's clock
  bool clock_started_ = false;
  std::int64_t pending_stamp_ns_ = 0;  // a command not yet checked by a tick
  bool pending_ = false;
  long arrived_after_tick_ = 0;
  std::int64_t arrived_clock_ns_ = 0;
  bool arrived_before_first_tick_ = false;
  bool have_command_ = false;  // a checked command, fresh or not
  bool have_accepted_ = false;
  std::int64_t accepted_stamp_ns_ = 0;
  long command_ticks_ = 0;             // stats_.ticks when it arrived
  std::int64_t command_clock_ns_ = 0;  // the writer's clock when it arrived
  bool position_mode_ = false;
  WriterStats stats_;
  std::array<std::uint8_t, Codec::kMaxPacketSize> buffer_{};
};

}  // namespace parallax::io
