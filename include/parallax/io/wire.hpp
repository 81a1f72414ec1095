/// @file
/// Wire-format basics shared by the codecs: the decode status that names the first failure,
/// byte-order helpers (memcpy-based: no alignment or aliasing assumptions) and CRC-32
/// (IEEE 802.3 / zlib: reflected polynomial 0xEDB88320, initial and final XOR 0xFFFFFFFF;
/// check value of "123456789" is 0xCBF43926). Allocation-free and noexcept.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace parallax::io {

/// Why a packet was rejected: the first check that failed, in the order they are made.
enum class WireStatus : std::uint8_t {
  ok = 0,
  truncated,         ///< fewer bytes than the layout needs
  extended,          ///< more bytes than the layout says
  bad_magic,         ///< wrong magic number or start byte (SOH)
  bad_version,       ///< unknown protocol version
  bad_type,          ///< unknown message type, argument type or function id
  bad_length,        ///< a length field disagrees with the bytes or with the layout
  bad_count,         ///< an element count outside the accepted range
  bad_crc,           ///< CRC-32 mismatch
  bad_terminator,    ///< wrong end byte (EOT)
  non_finite,        ///< a NaN or an infinity in a payload that must be finite
  bad_value,         ///< a field outside its range (reserved not zero, serial 0, validity flags)
  buffer_too_small,  ///< encode: the caller's buffer cannot hold the packet
};

constexpr const char* to_string(WireStatus s) noexcept {
  switch (s) {
    case WireStatus::ok:
      return "ok";
    case WireStatus::truncated:
      return "truncated";
    case WireStatus::extended:
      return "extended";
    case WireStatus::bad_magic:
      return "bad_magic";
    case WireStatus::bad_version:
      return "bad_version";
    case WireStatus::bad_type:
      return "bad_type";
    case WireStatus::bad_length:
      return "bad_length";
    case WireStatus::bad_count:
      return "bad_count";
    case WireStatus::bad_crc:
      return "bad_crc";
    case WireStatus::bad_terminator:
      return "bad_terminator";
    case WireStatus::non_finite:
      return "non_finite";
    case WireStatus::bad_value:
      return "bad_value";
    case WireStatus::buffer_too_small:
      return "buffer_too_small";
  }
  return "unknown";
}

enum class ByteOrder : std::uint8_t { little, big };

namespace wire {

/// Writes the `n` low bytes of `v` at `p` in byte order `o`.
template <class U>
inline void put_uint(std::uint8_t* p, U v, ByteOrder o = ByteOrder::little) noexcept {
  constexpr std::size_t n = sizeof(U);
  for (std::size_t i = 0; i < n; ++i) {
    const auto byte = static_cast<std::uint8_t>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFFu);
    p[o == ByteOrder::little ? i : n - 1 - i] = byte;
  }
}

template <class U>
inline U get_uint(const std::uint8_t* p, ByteOrder o = ByteOrder::little) noexcept {
  constexpr std::size_t n = sizeof(U);
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i)
    v |= static_cast<std::uint64_t>(p[o == ByteOrder::little ? i : n - 1 - i]) << (8 * i);
  return static_cast<U>(v);
}

inline void put_f64(std::uint8_t* p, double d, ByteOrder o = ByteOrder::little) noexcept {
  std::uint64_t bits;
  std::memcpy(&bits, &d, sizeof bits);
  put_uint<std::uint64_t>(p, bits, o);
}

inline double get_f64(const std::uint8_t* p, ByteOrder o = ByteOrder::little) noexcept {
  const std::uint64_t bits = get_uint<std::uint64_t>(p, o);
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

inline void put_i32(std::uint8_t* p, std::int32_t v) noexcept {
  put_uint<std::uint32_t>(p, static_cast<std::uint32_t>(v));
}
inline std::int32_t get_i32(const std::uint8_t* p) noexcept {
  return static_cast<std::int32_t>(get_uint<std::uint32_t>(p));
}

/// True for a finite IEEE double (no NaN, no infinity), by its exponent bits: immune to
/// -ffast-math.
inline bool finite_f64(double d) noexcept {
  std::uint64_t bits;
  std::memcpy(&bits, &d, sizeof bits);
  return ((bits >> 52) & 0x7FFu) != 0x7FFu;
}

namespace detail {
constexpr std::array<std::uint32_t, 256> crc32_table() noexcept {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
inline constexpr std::array<std::uint32_t, 256> kCrc32Table = crc32_table();
}  // namespace detail

/// CRC-32 (IEEE) of `n` bytes.
inline std::uint32_t crc32(const std::uint8_t* p, std::size_t n) noexcept {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = detail::kCrc32Table[(c ^ p[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

}  // namespace wire
}  // namespace parallax::io
