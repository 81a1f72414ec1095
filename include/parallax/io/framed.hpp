/// @file
/// Parallax's own framed UDP format, for both directions: joint commands (robot PC → robot)
/// and stereo feature sets (vision PC → robot PC, thesis §5.1). All fields little-endian:
///
/// | offset | size | field |
/// |---|---|---|
/// | 0 | 4 | magic "PLAX" (bytes 50 4C 41 58) |
/// | 4 | 1 | version (1) |
/// | 5 | 1 | type: 1 joint command, 2 stereo features |
/// | 6 | 2 | reserved, 0 |
/// | 8 | 4 | u32 sequence number |
/// | 12 | 8 | u64 timestamp [ns] (sender's clock, at sending) |
/// | 20 | 4 | u32 count: joints (1…16) or points (1…32) |
/// | 24 | … | payload |
/// | end − 4 | 4 | CRC-32 (IEEE) of every byte before it |
///
/// Joint-command payload: `count` float64. Stereo-feature payload: u64 capture time [ns]; one
/// validity byte per point (bit 0: seen in the left image, bit 1: in the right; other bits 0);
/// zero bytes up to a multiple of 8; then per point u_l, v_l, u_r, v_r as float64 [px] (all
/// finite; an unseen image point carries 0). Decoding checks, in this order: minimum size,
/// magic, version, type, reserved, count, exact size, CRC, payload (finiteness, validity
/// bits, padding); the status names the first that failed and the output is written only
/// for a valid packet. Allocation-free, noexcept.
#pragma once

#include <array>
#include <stdexcept>

#include "parallax/io/wire.hpp"

namespace parallax::io::framed {

inline constexpr std::uint32_t kMagic = 0x58414C50u;  // "PLAX" in little-endian byte order
inline constexpr std::uint8_t kVersion = 1;
inline constexpr std::size_t kHeaderSize = 24;
inline constexpr std::size_t kCrcSize = 4;
inline constexpr std::uint32_t kMaxJoints = 16;
inline constexpr std::uint32_t kMaxPoints = 32;

enum class Type : std::uint8_t { joint_command = 1, stereo_features = 2 };

struct JointCommand {
  std::uint32_t sequence = 0;
  std::uint64_t timestamp_ns = 0;
  std::uint32_t count = 6;
  std::array<double, kMaxJoints> q{};  ///< the first `count` are sent [rad, or rad/s]
};

/// A stereo frame's marker pixels on the wire: what the vision process sends and the servo
/// process receives (the servo's features are formed from them on arrival).
struct StereoPixels {
  std::uint32_t sequence = 0;
  std::uint64_t timestamp_ns = 0;  ///< when sent
  std::uint64_t capture_ns = 0;    ///< when the images were captured
  std::uint32_t count = 4;
  std::array<std::array<double, 4>, kMaxPoints> px{};  ///< u_l, v_l, u_r, v_r [px]
  std::array<bool, kMaxPoints> left_valid{};
  std::array<bool, kMaxPoints> right_valid{};
};
/// 0.1's name of `StereoPixels` (it collided with the Eigen vector `parallax::StereoFeatures`).
using StereoFeatures [[deprecated("parallax::io::framed::StereoFeatures is now StereoPixels")]] =
    StereoPixels;

constexpr std::size_t padded(std::size_t n) noexcept { return (n + 7) / 8 * 8; }

constexpr std::size_t packet_size(Type t, std::uint32_t count) noexcept {
  return kHeaderSize + kCrcSize +
         (t == Type::joint_command ? 8 * std::size_t(count)
                                   : 8 + padded(count) + 32 * std::size_t(count));
}
inline constexpr std::size_t kMaxPacketSize = packet_size(Type::stereo_features, kMaxPoints);

namespace detail {

inline void put_header(std::uint8_t* p, Type t, std::uint32_t seq, std::uint64_t ts,
                       std::uint32_t count) noexcept {
  wire::put_uint<std::uint32_t>(p, kMagic);
  p[4] = kVersion;
  p[5] = static_cast<std::uint8_t>(t);
  wire::put_uint<std::uint16_t>(p + 6, 0);
  wire::put_uint<std::uint32_t>(p + 8, seq);
  wire::put_uint<std::uint64_t>(p + 12, ts);
  wire::put_uint<std::uint32_t>(p + 20, count);
}

inline void put_crc(std::uint8_t* p, std::size_t size) noexcept {
  wire::put_uint<std::uint32_t>(p + size - kCrcSize, wire::crc32(p, size - kCrcSize));
}

/// Header and framing checks shared by both types; on ok `*count` holds the count.
inline WireStatus check_frame(const std::uint8_t* p, std::size_t size, Type want,
                              std::uint32_t max_count, std::uint32_t* count) noexcept {
  if (size < kHeaderSize + kCrcSize) return WireStatus::truncated;
  if (wire::get_uint<std::uint32_t>(p) != kMagic) return WireStatus::bad_magic;
  if (p[4] != kVersion) return WireStatus::bad_version;
  if (p[5] != static_cast<std::uint8_t>(want)) return WireStatus::bad_type;
  if (wire::get_uint<std::uint16_t>(p + 6) != 0) return WireStatus::bad_value;
  const std::uint32_t n = wire::get_uint<std::uint32_t>(p + 20);
  if (n == 0 || n > max_count) return WireStatus::bad_count;
  const std::size_t expected = packet_size(want, n);
  if (size < expected) return WireStatus::truncated;
  if (size > expected) return WireStatus::extended;
  if (wire::get_uint<std::uint32_t>(p + size - kCrcSize) != wire::crc32(p, size - kCrcSize))
    return WireStatus::bad_crc;
  *count = n;
  return WireStatus::ok;
}

}  // namespace detail

/// The message type of a packet that at least has a header with the right magic and version
/// (false otherwise): for a receiver that accepts both.
inline bool peek_type(const std::uint8_t* p, std::size_t size, Type* type) noexcept {
  if (size < kHeaderSize || wire::get_uint<std::uint32_t>(p) != kMagic || p[4] != kVersion)
    return false;
  if (p[5] != 1 && p[5] != 2) return false;
  *type = static_cast<Type>(p[5]);
  return true;
}

inline WireStatus encode(const JointCommand& m, std::uint8_t* out, std::size_t cap,
                         std::size_t* written) noexcept {
  if (written) *written = 0;
  if (m.count == 0 || m.count > kMaxJoints) return WireStatus::bad_count;
  const std::size_t size = packet_size(Type::joint_command, m.count);
  if (cap < size) return WireStatus::buffer_too_small;
  for (std::uint32_t i = 0; i < m.count; ++i)
    if (!wire::finite_f64(m.q[i])) return WireStatus::non_finite;
  detail::put_header(out, Type::joint_command, m.sequence, m.timestamp_ns, m.count);
  for (std::uint32_t i = 0; i < m.count; ++i) wire::put_f64(out + kHeaderSize + 8 * i, m.q[i]);
  detail::put_crc(out, size);
  if (written) *written = size;
  return WireStatus::ok;
}

inline WireStatus decode(const std::uint8_t* p, std::size_t size, JointCommand& m) noexcept {
  std::uint32_t n = 0;
  const WireStatus st = detail::check_frame(p, size, Type::joint_command, kMaxJoints, &n);
  if (st != WireStatus::ok) return st;
  for (std::uint32_t i = 0; i < n; ++i)
    if (!wire::finite_f64(wire::get_f64(p + kHeaderSize + 8 * i))) return WireStatus::non_finite;
  m.sequence = wire::get_uint<std::uint32_t>(p + 8);
  m.timestamp_ns = wire::get_uint<std::uint64_t>(p + 12);
  m.count = n;
  for (std::uint32_t i = 0; i < n; ++i) m.q[i] = wire::get_f64(p + kHeaderSize + 8 * i);
  for (std::uint32_t i = n; i < kMaxJoints; ++i) m.q[i] = 0.0;
  return WireStatus::ok;
}

inline WireStatus encode(const StereoPixels& m, std::uint8_t* out, std::size_t cap,
                         std::size_t* written) noexcept {
  if (written) *written = 0;
  if (m.count == 0 || m.count > kMaxPoints) return WireStatus::bad_count;
  const std::size_t size = packet_size(Type::stereo_features, m.count);
  if (cap < size) return WireStatus::buffer_too_small;
  for (std::uint32_t i = 0; i < m.count; ++i)
    for (double d : m.px[i])
      if (!wire::finite_f64(d)) return WireStatus::non_finite;
  detail::put_header(out, Type::stereo_features, m.sequence, m.timestamp_ns, m.count);
  std::uint8_t* q = out + kHeaderSize;
  wire::put_uint<std::uint64_t>(q, m.capture_ns);
  q += 8;
  for (std::size_t i = 0; i < padded(m.count); ++i)
    q[i] =
        i < m.count
            ? static_cast<std::uint8_t>((m.left_valid[i] ? 1u : 0u) | (m.right_valid[i] ? 2u : 0u))
            : 0;
  q += padded(m.count);
  for (std::uint32_t i = 0; i < m.count; ++i)
    for (int k = 0; k < 4; ++k) wire::put_f64(q + 32 * i + 8 * k, m.px[i][k]);
  detail::put_crc(out, size);
  if (written) *written = size;
  return WireStatus::ok;
}

inline WireStatus decode(const std::uint8_t* p, std::size_t size, StereoPixels& m) noexcept {
  std::uint32_t n = 0;
  const WireStatus st = detail::check_frame(p, size, Type::stereo_features, kMaxPoints, &n);
  if (st != WireStatus::ok) return st;
  const std::uint8_t* flags = p + kHeaderSize + 8;
  for (std::size_t i = 0; i < padded(n); ++i)
    if ((i < n && (flags[i] & ~3u) != 0) || (i >= n && flags[i] != 0)) return WireStatus::bad_value;
  const std::uint8_t* px = flags + padded(n);
  for (std::size_t i = 0; i < 4 * std::size_t(n); ++i)
    if (!wire::finite_f64(wire::get_f64(px + 8 * i))) return WireStatus::non_finite;
  m.sequence = wire::get_uint<std::uint32_t>(p + 8);
  m.timestamp_ns = wire::get_uint<std::uint64_t>(p + 12);
  m.capture_ns = wire::get_uint<std::uint64_t>(p + kHeaderSize);
  m.count = n;
  for (std::uint32_t i = 0; i < kMaxPoints; ++i) {
    const bool in = i < n;
    m.left_valid[i] = in && (flags[i] & 1u);
    m.right_valid[i] = in && (flags[i] & 2u);
    for (int k = 0; k < 4; ++k) m.px[i][k] = in ? wire::get_f64(px + 32 * i + 8 * k) : 0.0;
  }
  return WireStatus::ok;
}

}  // namespace parallax::io::framed

namespace parallax::io {

/// The framed protocol as a codec type for `io::JointWriter` (io/joint_writer.hpp): joint
/// positions [rad] with a sequence number (1, 2, … per packet) and the tick's time [ns].
struct FramedCodec {
  static constexpr const char* kName = "framed";
  static constexpr std::size_t kMaxPacketSize =
      framed::packet_size(framed::Type::joint_command, framed::kMaxJoints);
  std::uint32_t sequence = 0;  ///< the last packet's sequence number (0 before the first)
  void validate(int joints) const {
    if (joints < 1 || joints > static_cast<int>(framed::kMaxJoints))
      throw std::invalid_argument("parallax::io::FramedCodec: 1 to 16 joints");
  }
  WireStatus encode(const double* q_rad, int joints, std::int64_t now_ns, std::uint8_t* out,
                    std::size_t cap, std::size_t* n) noexcept {
    framed::JointCommand m;
    m.sequence = ++sequence;
    m.timestamp_ns = static_cast<std::uint64_t>(now_ns);
    m.count = static_cast<std::uint32_t>(joints);
    for (int i = 0; i < joints && i < static_cast<int>(framed::kMaxJoints); ++i)
      m.q[static_cast<std::size_t>(i)] = q_rad[i];
    return framed::encode(m, out, cap, n);
  }
};

}  // namespace parallax::io
