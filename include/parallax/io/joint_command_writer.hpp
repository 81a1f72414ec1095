/// @file
/// Streams joint commands to a robot controller over UDP at a fixed period (thesis §5.1; the
/// DENSO RC8's slave mode takes a position every 8 ms). It takes the servo's joint velocities
/// (or positions) whenever they come, and on every `tick` — which the caller runs at the
/// period — integrates them into the position it sends, starting from the measured position,
/// within the joint position, velocity and acceleration limits (`control::JointLimits`). It
/// never sends a non-finite value: a NaN/inf command brakes to a hold and is reported. A
/// watchdog brakes to a hold (within the acceleration limit) and reports when no fresh command
/// came within `command_timeout`. Codecs: raw doubles (positions in rad), framed (positions in
/// rad, sequence number, timestamp), b-CAP slvMove (positions in degrees, serial 1…65535).
/// `command_*` and `tick` are noexcept and allocation-free; construction validates and throws.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "parallax/control/limits.hpp"
#include "parallax/io/bcap.hpp"
#include "parallax/io/framed.hpp"
#include "parallax/io/raw_doubles.hpp"
#include "parallax/io/udp_socket.hpp"

namespace parallax::io {

enum class Codec : std::uint8_t { raw, framed, bcap };

constexpr const char* to_string(Codec c) noexcept {
  return c == Codec::raw ? "raw" : c == Codec::framed ? "framed" : "bcap";
}

inline bool parse_codec(const std::string& s, Codec* c) noexcept {
  if (s == "raw") *c = Codec::raw;
  else if (s == "framed") *c = Codec::framed;
  else if (s == "bcap") *c = Codec::bcap;
  else return false;
  return true;
}

/// What one `tick` did.
struct TickResult {
  Status motion = Status::ok;  ///< ok; saturated (a limit acted); stale_input (watchdog);
                               ///< non_finite_input (a bad command was replaced by braking)
  IoStatus io = IoStatus::ok;  ///< the send
  WireStatus wire = WireStatus::ok;  ///< the encoding (never fails for finite positions)
};

struct WriterStats {
  long ticks = 0, sent = 0, send_failures = 0;
  long watchdog_ticks = 0, non_finite_commands = 0, limited_ticks = 0;
};

class JointCommandWriter {
 public:
  using Joints = Eigen::Matrix<double, 6, 1>;

  struct Config {
    Codec codec = Codec::framed;
    double period = 0.008;           ///< [s], the controller's cycle (RC8 slave mode: 8 ms)
    double command_timeout = 0.05;   ///< [s] without a fresh command → hold
    control::JointLimits<double, 6> limits{};  ///< position, velocity, acceleration limits
    ByteOrder raw_order = ByteOrder::little;
    std::int32_t bcap_handle = 0;    ///< from the controller's Controller_GetRobot
    int bcap_joints = 6;             ///< 6, 8 or 9 (extra values 0; DENSO's driver sends 8 or 9)
  };

  /// `socket` is connected to the controller; `measured_q` [rad] is where the arm is now.
  JointCommandWriter(const Config& config, const Joints& measured_q, UdpSocket socket)
      : config_(config), socket_(std::move(socket)), q_(measured_q) {
    config_.limits.validate();
    if (!(std::isfinite(config_.period) && config_.period > 0 && config_.period <= 1))
      throw std::invalid_argument("parallax::io::JointCommandWriter: period must be in (0, 1] s");
    if (!(std::isfinite(config_.command_timeout) && config_.command_timeout >= config_.period))
      throw std::invalid_argument(
          "parallax::io::JointCommandWriter: command_timeout must be finite and >= period [s]");
    if (!bcap::valid_joint_count(static_cast<std::size_t>(config_.bcap_joints)))
      throw std::invalid_argument("parallax::io::JointCommandWriter: bcap_joints must be 6, 8 or 9");
    if (!config_.limits.within(measured_q))
      throw std::invalid_argument(
          "parallax::io::JointCommandWriter: the measured position must be finite and within the "
          "joint limits");
    qd_.setZero();
  }

  /// A joint-velocity command [rad/s] at `now_ns` (the caller's monotonic clock).
  void command_velocity(const Joints& qdot, std::int64_t now_ns) noexcept { set(qdot, now_ns, false); }

  /// A joint-position command [rad]: the writer moves toward it within the limits.
  void command_position(const Joints& q, std::int64_t now_ns) noexcept { set(q, now_ns, true); }

  /// One period: limits, integration, encoding, sending. Call it every `period`.
  TickResult tick(std::int64_t now_ns) noexcept {
    TickResult r;
    ++stats_.ticks;
    const double dt = config_.period;
    Joints want = Joints::Zero();
    const bool fresh =
        have_command_ && 1e-9 * static_cast<double>(now_ns - command_ns_) <= config_.command_timeout;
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
    std::size_t n = 0;
    r.wire = encode(now_ns, &n);
    if (r.wire != WireStatus::ok) {
      r.io = IoStatus::error;
      ++stats_.send_failures;
      return r;
    }
    r.io = socket_.send(buffer_.data(), n, 0);
    if (r.io == IoStatus::ok) ++stats_.sent;
    else ++stats_.send_failures;
    return r;
  }

  const Joints& position() const noexcept { return q_; }  ///< what was last sent [rad]
  const Joints& velocity() const noexcept { return qd_; }
  const WriterStats& stats() const noexcept { return stats_; }
  const Config& config() const noexcept { return config_; }
  std::uint32_t sequence() const noexcept { return sequence_; }
  std::uint16_t bcap_serial() const noexcept { return serial_; }
  UdpSocket& socket() noexcept { return socket_; }

 private:
  void set(const Joints& v, std::int64_t now_ns, bool position) noexcept {
    command_ = v;
    command_ns_ = now_ns;
    position_mode_ = position;
    have_command_ = true;
    if (!all_finite(v)) ++stats_.non_finite_commands;
  }

  WireStatus encode(std::int64_t now_ns, std::size_t* n) noexcept {
    switch (config_.codec) {
      case Codec::raw:
        return raw::encode(q_.data(), 6, buffer_.data(), buffer_.size(), n, config_.raw_order);
      case Codec::framed: {
        framed::JointCommand m;
        m.sequence = ++sequence_;
        m.timestamp_ns = static_cast<std::uint64_t>(now_ns);
        m.count = 6;
        for (int i = 0; i < 6; ++i) m.q[static_cast<std::size_t>(i)] = q_(i);
        return framed::encode(m, buffer_.data(), buffer_.size(), n);
      }
      case Codec::bcap: {
        double deg[bcap::kMaxJoints] = {};
        for (int i = 0; i < 6; ++i) deg[i] = q_(i) * (180.0 / M_PI);
        serial_ = bcap::next_serial(serial_);
        return bcap::encode_slv_move(serial_, config_.bcap_handle, deg,
                                     static_cast<std::size_t>(config_.bcap_joints), buffer_.data(),
                                     buffer_.size(), n);
      }
    }
    return WireStatus::bad_type;
  }

  Config config_;
  UdpSocket socket_;
  Joints q_, qd_;
  Joints command_ = Joints::Zero();
  std::int64_t command_ns_ = 0;
  bool have_command_ = false;
  bool position_mode_ = false;
  std::uint32_t sequence_ = 0;
  std::uint16_t serial_ = 0;  // next_serial(0) = 1: the first b-CAP serial is 1
  WriterStats stats_;
  std::array<std::uint8_t, framed::kMaxPacketSize> buffer_{};
};

}  // namespace parallax::io
