/// @file
/// The raw-doubles codec: a packet is exactly N IEEE-754 float64 values and nothing else,
/// little-endian by default, big-endian by option — the layout Simulink's *UDP Receive* block
/// (data type double, N elements) and QUARC's stream blocks expect (thesis §5.1: the robot PC
/// ran Simulink with QUARC). There is no header, so the receiver must know N and the byte
/// order; validation is the size (8 N bytes exactly) and finiteness. Allocation-free, noexcept.
#pragma once

#include <cstdint>
#include <stdexcept>

#include "parallax/io/wire.hpp"

namespace parallax::io::raw {

/// Bytes of a packet of `n` doubles; SIZE_MAX when 8·n does not fit in a size_t (no buffer
/// or datagram is that large, so such an n is refused as buffer_too_small / truncated).
constexpr std::size_t packet_size(std::size_t n) noexcept {
  return n > SIZE_MAX / 8 ? SIZE_MAX : 8 * n;
}

/// Writes `n` doubles into `out` (capacity `cap` bytes); `*written` gets the size. Refuses
/// (non_finite, nothing meaningful written) a NaN or infinity: a raw packet has no way to
/// mark a value invalid, and a receiver would act on it.
inline WireStatus encode(const double* values, std::size_t n, std::uint8_t* out, std::size_t cap,
                         std::size_t* written, ByteOrder order = ByteOrder::little) noexcept {
  if (written) *written = 0;
  if (n == 0) return WireStatus::bad_count;
  if (cap < packet_size(n)) return WireStatus::buffer_too_small;
  for (std::size_t i = 0; i < n; ++i)
    if (!wire::finite_f64(values[i])) return WireStatus::non_finite;
  for (std::size_t i = 0; i < n; ++i) wire::put_f64(out + 8 * i, values[i], order);
  if (written) *written = packet_size(n);
  return WireStatus::ok;
}

/// Reads exactly `n` doubles from a packet of `size` bytes into `values`. `values` is written
/// only when the whole packet is valid.
inline WireStatus decode(const std::uint8_t* packet, std::size_t size, double* values,
                         std::size_t n, ByteOrder order = ByteOrder::little) noexcept {
  if (n == 0) return WireStatus::bad_count;
  if (size < packet_size(n)) return WireStatus::truncated;
  if (size > packet_size(n)) return WireStatus::extended;
  for (std::size_t i = 0; i < n; ++i)
    if (!wire::finite_f64(wire::get_f64(packet + 8 * i, order))) return WireStatus::non_finite;
  for (std::size_t i = 0; i < n; ++i) values[i] = wire::get_f64(packet + 8 * i, order);
  return WireStatus::ok;
}

}  // namespace parallax::io::raw

namespace parallax::io {

/// The raw-doubles protocol as a codec type for `io::JointWriter` (io/joint_writer.hpp): the
/// joint positions [rad], nothing else, in `order`.
struct RawCodec {
  static constexpr const char* kName = "raw";
  static constexpr std::size_t kMaxPacketSize = 8 * 16;  ///< 16 joints
  ByteOrder order = ByteOrder::little;
  /// Throws `std::invalid_argument` if `joints` cannot be streamed.
  void validate(int joints) const {
    if (joints < 1 || joints > 16)
      throw std::invalid_argument("parallax::io::RawCodec: 1 to 16 joints");
  }
  WireStatus encode(const double* q_rad, int joints, std::int64_t /*now_ns*/, std::uint8_t* out,
                    std::size_t cap, std::size_t* n) noexcept {
    return raw::encode(q_rad, static_cast<std::size_t>(joints), out, cap, n, order);
  }
};

}  // namespace parallax::io
