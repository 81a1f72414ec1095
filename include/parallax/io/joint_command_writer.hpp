/// @file
/// The joint-command writer with its protocol chosen at run time among the library's three
/// (raw doubles, framed, b-CAP slvMove), for a program whose user picks one (`--codec`). It is
/// `io::JointWriter` (io/joint_writer.hpp) over `BuiltinCodec`, with the settings of all three
/// codecs in one `Config`, as in 0.1. A program that knows its protocol at compile time, or
/// speaks one of its own, uses `JointWriter<ItsCodec, N>` directly (docs/extending.md).
///
/// Any joint count N in 1…16: `BasicJointCommandWriter<N>`; `JointCommandWriter` is the
/// 6-joint one. Raw doubles and framed packets carry N values. b-CAP's slvMove carries 6, 8 or
/// 9 (what the RC8 takes), so `bcap_joints` must be one of them and at least N; the values
/// after the N joints are 0.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>

#include "parallax/io/bcap.hpp"
#include "parallax/io/framed.hpp"
#include "parallax/io/joint_writer.hpp"
#include "parallax/io/raw_doubles.hpp"

namespace parallax::io {

/// Which of the library's protocols a `BuiltinCodec` speaks.
enum class Codec : std::uint8_t { raw, framed, bcap };

/// 0.1's codec names; a program's `--codec` option now spells its own.
[[deprecated("name codecs in the program (each codec type has kName)")]] constexpr const char*
to_string(Codec c) noexcept {
  return c == Codec::raw ? "raw" : c == Codec::framed ? "framed" : "bcap";
}

[[deprecated("parse codec names in the program (each codec type has kName)")]] inline bool
parse_codec(const std::string& s, Codec* c) noexcept {
  if (s == RawCodec::kName)
    *c = Codec::raw;
  else if (s == FramedCodec::kName)
    *c = Codec::framed;
  else if (s == BcapCodec::kName)
    *c = Codec::bcap;
  else
    return false;
  return true;
}

/// One of the library's three codecs, chosen at run time by `kind`.
struct BuiltinCodec {
  static constexpr std::size_t kMaxPacketSize =
      std::max({RawCodec::kMaxPacketSize, FramedCodec::kMaxPacketSize, BcapCodec::kMaxPacketSize});
  Codec kind = Codec::framed;
  RawCodec raw{};
  FramedCodec framed{};
  BcapCodec bcap{};
  void validate(int joints) const {
    switch (kind) {
      case Codec::raw:
        return raw.validate(joints);
      case Codec::framed:
        return framed.validate(joints);
      case Codec::bcap:
        return bcap.validate(joints);
    }
    throw std::invalid_argument("parallax::io::BuiltinCodec: unknown codec");
  }
  WireStatus encode(const double* q, int joints, std::int64_t now_ns, std::uint8_t* out,
                    std::size_t cap, std::size_t* n) noexcept {
    switch (kind) {
      case Codec::raw:
        return raw.encode(q, joints, now_ns, out, cap, n);
      case Codec::framed:
        return framed.encode(q, joints, now_ns, out, cap, n);
      case Codec::bcap:
        return bcap.encode(q, joints, now_ns, out, cap, n);
    }
    return WireStatus::bad_type;
  }
};

/// `JointWriter<BuiltinCodec, N>` with 0.1's flat `Config`.
template <int N>
class BasicJointCommandWriter {
 public:
  using Writer = JointWriter<BuiltinCodec, N>;
  static constexpr int kJoints = N;
  using Joints = typename Writer::Joints;

  struct Config {
    Codec codec = Codec::framed;
    double period = 0.008;          ///< [s], the controller's cycle (RC8 slave mode: 8 ms)
    double command_timeout = 0.05;  ///< [s] without a fresh command → hold
    double max_clock_skew = 0.001;  ///< [s] a command stamp may lead the tick that checks it
    robot::JointLimits<double, N> limits{};  ///< position, velocity, acceleration limits
    ByteOrder raw_order = ByteOrder::little;
    std::int32_t bcap_handle = 0;  ///< from the controller's Controller_GetRobot
    int bcap_joints =
        N <= 6 ? 6 : 8;  ///< 6, 8 or 9, ≥ N (extra values 0; DENSO's driver sends 8 or 9)
  };

  /// `socket` is connected to the controller; `measured_q` [rad] is where the arm is now.
  BasicJointCommandWriter(const Config& config, const Joints& measured_q, UdpSocket socket)
      : config_(checked(config)), writer_(writer_config(config), measured_q, std::move(socket)) {}

  void command_velocity(const Joints& qdot, std::int64_t now_ns) noexcept {
    writer_.command_velocity(qdot, now_ns);
  }
  void command_position(const Joints& q, std::int64_t now_ns) noexcept {
    writer_.command_position(q, now_ns);
  }
  /// One period: limits, integration, encoding, sending (`JointWriter::tick`).
  TickResult tick(std::int64_t now_ns) noexcept { return writer_.tick(now_ns); }
  /// `tick` without the encoding and the send (`JointWriter::advance`).
  TickResult advance(std::int64_t now_ns) noexcept { return writer_.advance(now_ns); }
  const Joints& position() const noexcept { return writer_.position(); }
  const Joints& velocity() const noexcept { return writer_.velocity(); }
  const WriterStats& stats() const noexcept { return writer_.stats(); }
  const Config& config() const noexcept { return config_; }
  std::uint32_t sequence() const noexcept { return writer_.codec().framed.sequence; }
  std::uint16_t bcap_serial() const noexcept { return writer_.codec().bcap.serial; }
  UdpSocket& socket() noexcept { return writer_.socket(); }
  Writer& writer() noexcept { return writer_; }

 private:
  static const Config& checked(const Config& c) {
    if (!bcap::valid_joint_count(static_cast<std::size_t>(c.bcap_joints)))
      throw std::invalid_argument(
          "parallax::io::JointCommandWriter: bcap_joints must be 6, 8 or 9");
    if (c.codec == Codec::bcap && c.bcap_joints < N)
      throw std::invalid_argument("parallax::io::JointCommandWriter: bcap_joints (" +
                                  std::to_string(c.bcap_joints) + ") must be at least the " +
                                  std::to_string(N) + " joints; slvMove takes 6, 8 or 9");
    return c;
  }
  static typename Writer::Config writer_config(const Config& c) {
    typename Writer::Config w;
    w.codec.kind = c.codec;
    w.codec.raw.order = c.raw_order;
    w.codec.bcap.handle = c.bcap_handle;
    w.codec.bcap.joints = c.bcap_joints;
    w.period = c.period;
    w.command_timeout = c.command_timeout;
    w.max_clock_skew = c.max_clock_skew;
    w.limits = c.limits;
    return w;
  }

  Config config_;
  Writer writer_;
};

using JointCommandWriter = BasicJointCommandWriter<6>;

}  // namespace parallax::io
