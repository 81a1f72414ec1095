/// @file
/// DENSO b-CAP over UDP: the `Robot_Execute(handle, "slvMove", joints)` request that streams
/// joint positions to an RC8 controller in slave mode, and the controller's reply. Layout, all
/// little-endian:
///
///   SOH 0x01 | u32 total packet length | u16 serial (1…65535, wraps to 1) | u16 reserved |
///   i32 function id (64 = Robot_Execute; in a reply: the HRESULT) | u16 argument count |
///   per argument: u32 length (of what follows: type, count, data) | u16 VARIANT type |
///   u32 element count | data | EOT 0x04
///
/// Request arguments: VT_I4 (3) the robot handle; VT_BSTR (8) "slvMove" as u32 byte length
/// then UTF-16LE; VT_R8 | VT_ARRAY (0x2005) the joint angles in **degrees**, 6, 8 or 9 doubles
/// (DENSO's own driver sends 8 or 9; the 9th is a mode word). A 6-joint packet is 116 bytes.
/// Reply: the same frame; HRESULT 0 = done, 0x900 = still executing (S_EXECUTING), 0x83201483
/// = E_BUF_FULL (resend the same point), other negative values are errors; its arguments (if
/// any, e.g. the current joints as a VT_R8 array) are read when they are an R8 array.
/// The reserved word is 0 over TCP; over UDP DENSO's client writes the serial of the request's
/// first attempt there and keeps it on every retry, while each retry takes a new serial
/// (bcap_client.c, `send_receive`), so a controller can tell a retry from a new request.
/// `encode_slv_move` writes 0 unless told otherwise (the bare stream); the session
/// (bcap_session.hpp) follows the UDP rule. Decoders accept any reserved value and report it.
/// Encoding into a caller's buffer and decoding are allocation-free and noexcept;
/// `slv_move_packet` (design.md §3) returns a vector for convenience.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "parallax/io/wire.hpp"

namespace parallax::io::bcap {

inline constexpr std::uint8_t kSoh = 0x01;
inline constexpr std::uint8_t kEot = 0x04;
inline constexpr std::int32_t kRobotExecute = 64;
inline constexpr std::uint16_t kVtI4 = 3;
inline constexpr std::uint16_t kVtR8 = 5;
inline constexpr std::uint16_t kVtBstr = 8;
inline constexpr std::uint16_t kVtArray = 0x2000;
inline constexpr std::int32_t kSOk = 0;
inline constexpr std::int32_t kSExecuting = 0x900;
inline constexpr std::int32_t kEBufFull = static_cast<std::int32_t>(0x83201483u);
inline constexpr std::size_t kMaxJoints = 9;
inline constexpr std::size_t kMaxArrayInReply = 32;

/// "slvMove" as UTF-16LE: 7 characters, 14 bytes.
inline constexpr char kSlvMove[] = "slvMove";
inline constexpr std::size_t kSlvMoveChars = 7;

/// Bytes of a slvMove request with `count` joints: 68 + 8 count.
constexpr std::size_t slv_move_size(std::size_t count) noexcept {
  return 1 + 4 + 2 + 2 + 4 + 2                  // SOH, length, serial, reserved, function id, argc
         + (4 + 2 + 4 + 4)                      // handle: length, VT_I4, count 1, i32
         + (4 + 2 + 4 + 4 + 2 * kSlvMoveChars)  // BSTR: length, type, count 1, byte length, chars
         + (4 + 2 + 4 + 8 * count)              // joints
         + 1;                                   // EOT
}

/// The serial after `s`: 1…65535, then 1 again (0 is never used).
constexpr std::uint16_t next_serial(std::uint16_t s) noexcept {
  return s == 0xFFFFu ? std::uint16_t(1) : static_cast<std::uint16_t>(s + 1);
}

/// True for the counts the RC8 accepts in slvMove: 6, 8 or 9.
constexpr bool valid_joint_count(std::size_t n) noexcept { return n == 6 || n == 8 || n == 9; }

namespace detail {
/// SOH, length, serial, reserved, function id (or HRESULT), argument count; returns the
/// position of the first argument.
inline std::uint8_t* put_frame_header(std::uint8_t* p, std::size_t size, std::uint16_t serial,
                                      std::int32_t function, std::uint16_t argc) noexcept {
  p[0] = kSoh;
  wire::put_uint<std::uint32_t>(p + 1, static_cast<std::uint32_t>(size));
  wire::put_uint<std::uint16_t>(p + 5, serial);
  wire::put_uint<std::uint16_t>(p + 7, 0);
  wire::put_i32(p + 9, function);
  wire::put_uint<std::uint16_t>(p + 13, argc);
  return p + 15;
}
}  // namespace detail

/// Encodes the request into `out` (capacity `cap`); `*written` gets its size.
/// `reserved`: 0 (the bare stream) or, over UDP as DENSO's client does, the serial of the
/// request's first attempt.
inline WireStatus encode_slv_move(std::uint16_t serial, std::int32_t robot_handle,
                                  const double* joints_deg, std::size_t count, std::uint8_t* out,
                                  std::size_t cap, std::size_t* written,
                                  std::uint16_t reserved = 0) noexcept {
  if (written) *written = 0;
  if (!valid_joint_count(count)) return WireStatus::bad_count;
  if (serial == 0) return WireStatus::bad_value;
  const std::size_t size = slv_move_size(count);
  if (cap < size) return WireStatus::buffer_too_small;
  for (std::size_t i = 0; i < count; ++i)
    if (!wire::finite_f64(joints_deg[i])) return WireStatus::non_finite;
  std::uint8_t* p = detail::put_frame_header(out, size, serial, kRobotExecute, 3);
  wire::put_uint<std::uint16_t>(out + 7, reserved);
  // argument 1: VT_I4 handle
  wire::put_uint<std::uint32_t>(p, 2 + 4 + 4);
  p += 4;
  wire::put_uint<std::uint16_t>(p, kVtI4);
  p += 2;
  wire::put_uint<std::uint32_t>(p, 1);
  p += 4;
  wire::put_i32(p, robot_handle);
  p += 4;
  // argument 2: VT_BSTR "slvMove"
  wire::put_uint<std::uint32_t>(p, static_cast<std::uint32_t>(2 + 4 + 4 + 2 * kSlvMoveChars));
  p += 4;
  wire::put_uint<std::uint16_t>(p, kVtBstr);
  p += 2;
  wire::put_uint<std::uint32_t>(p, 1);
  p += 4;
  wire::put_uint<std::uint32_t>(p, static_cast<std::uint32_t>(2 * kSlvMoveChars));
  p += 4;
  for (std::size_t i = 0; i < kSlvMoveChars; ++i) {
    wire::put_uint<std::uint16_t>(p, static_cast<std::uint16_t>(kSlvMove[i]));
    p += 2;
  }
  // argument 3: VT_R8 | VT_ARRAY joints [deg]
  wire::put_uint<std::uint32_t>(p, static_cast<std::uint32_t>(2 + 4 + 8 * count));
  p += 4;
  wire::put_uint<std::uint16_t>(p, kVtR8 | kVtArray);
  p += 2;
  wire::put_uint<std::uint32_t>(p, static_cast<std::uint32_t>(count));
  p += 4;
  for (std::size_t i = 0; i < count; ++i) {
    wire::put_f64(p, joints_deg[i]);
    p += 8;
  }
  *p++ = kEot;
  if (written) *written = size;
  return WireStatus::ok;
}

/// design.md §3: the whole request packet, or an empty vector if the arguments are invalid
/// (count not 6, 8 or 9; serial 0; a non-finite joint).
inline std::vector<std::uint8_t> slv_move_packet(std::uint16_t serial, std::int32_t robot_handle,
                                                 const double* joints_deg, std::size_t count) {
  std::vector<std::uint8_t> out(valid_joint_count(count) ? slv_move_size(count) : 0);
  std::size_t n = 0;
  if (out.empty() || encode_slv_move(serial, robot_handle, joints_deg, count, out.data(),
                                     out.size(), &n) != WireStatus::ok)
    return {};
  return out;
}

/// A decoded slvMove request (for tests, relays and fuzzing).
struct SlvMove {
  std::uint16_t serial = 0;
  std::uint16_t reserved = 0;  ///< 0, or the first attempt's serial (UDP retries)
  std::int32_t robot_handle = 0;
  std::size_t count = 0;
  double joints_deg[kMaxJoints] = {};
};

namespace detail {

/// The frame checks shared by requests and replies; on ok, `*argc` and `*function` are set
/// and `*body` points at the first argument.
inline WireStatus check_frame(const std::uint8_t* p, std::size_t size, std::uint16_t* serial,
                              std::int32_t* function, std::uint16_t* argc,
                              std::uint16_t* reserved = nullptr) noexcept {
  constexpr std::size_t kMin = 1 + 4 + 2 + 2 + 4 + 2 + 1;
  if (size < kMin) return WireStatus::truncated;
  if (p[0] != kSoh) return WireStatus::bad_magic;
  const std::uint32_t len = wire::get_uint<std::uint32_t>(p + 1);
  if (len > size) return WireStatus::truncated;
  if (len < size) return WireStatus::extended;
  if (p[size - 1] != kEot) return WireStatus::bad_terminator;
  *serial = wire::get_uint<std::uint16_t>(p + 5);
  if (*serial == 0) return WireStatus::bad_value;
  if (reserved) *reserved = wire::get_uint<std::uint16_t>(p + 7);  // 0 (TCP) or a serial (UDP)
  *function = wire::get_i32(p + 9);
  *argc = wire::get_uint<std::uint16_t>(p + 13);
  return WireStatus::ok;
}

/// One argument at `p` with `avail` bytes before the EOT: its type, count and data span.
struct Arg {
  std::uint16_t type = 0;
  std::uint32_t count = 0;
  const std::uint8_t* data = nullptr;
  std::size_t data_size = 0;
  std::size_t total = 0;  ///< bytes the argument occupies, its length field included
};

inline WireStatus read_arg(const std::uint8_t* p, std::size_t avail, Arg* a) noexcept {
  if (avail < 4 + 2 + 4) return WireStatus::truncated;
  const std::uint32_t len = wire::get_uint<std::uint32_t>(p);
  if (len < 2 + 4) return WireStatus::bad_length;
  if (len > avail - 4) return WireStatus::bad_length;
  a->type = wire::get_uint<std::uint16_t>(p + 4);
  a->count = wire::get_uint<std::uint32_t>(p + 6);
  a->data = p + 10;
  a->data_size = len - 6;
  a->total = 4 + std::size_t(len);
  return WireStatus::ok;
}

}  // namespace detail

/// Decodes and validates a slvMove request completely.
inline WireStatus decode_slv_move(const std::uint8_t* p, std::size_t size, SlvMove& m) noexcept {
  std::uint16_t serial = 0, argc = 0, reserved = 0;
  std::int32_t function = 0;
  WireStatus st = detail::check_frame(p, size, &serial, &function, &argc, &reserved);
  if (st != WireStatus::ok) return st;
  if (function != kRobotExecute) return WireStatus::bad_type;
  if (argc != 3) return WireStatus::bad_count;
  const std::uint8_t* q = p + 15;
  std::size_t avail = size - 15 - 1;
  detail::Arg a[3];
  for (int i = 0; i < 3; ++i) {
    st = detail::read_arg(q, avail, &a[i]);
    if (st != WireStatus::ok) return st;
    q += a[i].total;
    avail -= a[i].total;
  }
  if (avail != 0) return WireStatus::bad_length;  // bytes between the last argument and EOT
  if (a[0].type != kVtI4) return WireStatus::bad_type;
  if (a[0].count != 1 || a[0].data_size != 4) return WireStatus::bad_length;
  if (a[1].type != kVtBstr) return WireStatus::bad_type;
  if (a[1].count != 1 || a[1].data_size != 4 + 2 * kSlvMoveChars ||
      wire::get_uint<std::uint32_t>(a[1].data) != 2 * kSlvMoveChars)
    return WireStatus::bad_length;
  for (std::size_t i = 0; i < kSlvMoveChars; ++i)
    if (wire::get_uint<std::uint16_t>(a[1].data + 4 + 2 * i) !=
        static_cast<std::uint16_t>(kSlvMove[i]))
      return WireStatus::bad_value;
  if (a[2].type != (kVtR8 | kVtArray)) return WireStatus::bad_type;
  if (!valid_joint_count(a[2].count)) return WireStatus::bad_count;
  if (a[2].data_size != 8 * std::size_t(a[2].count)) return WireStatus::bad_length;
  for (std::size_t i = 0; i < a[2].count; ++i)
    if (!wire::finite_f64(wire::get_f64(a[2].data + 8 * i))) return WireStatus::non_finite;
  m.serial = serial;
  m.reserved = reserved;
  m.robot_handle = wire::get_i32(a[0].data);
  m.count = a[2].count;
  for (std::size_t i = 0; i < kMaxJoints; ++i)
    m.joints_deg[i] = i < m.count ? wire::get_f64(a[2].data + 8 * i) : 0.0;
  return WireStatus::ok;
}

/// What the controller's answer means for the streamer.
enum class ReplyKind : std::uint8_t {
  done,       ///< S_OK: the point was accepted
  executing,  ///< 0x900: still executing, go on
  resend,     ///< E_BUF_FULL: the buffer was full, send the same point again
  error,      ///< any other HRESULT: stop and report `hresult`
};

inline constexpr std::uint16_t kVtUi4 = 19;

struct Reply {
  std::uint16_t serial = 0;
  std::int32_t hresult = 0;
  ReplyKind kind = ReplyKind::error;
  std::size_t count = 0;  ///< elements of an R8 array argument (0 if none)
  double values[kMaxArrayInReply] = {};
  bool has_i4 = false;  ///< a VT_I4 / VT_UI4 scalar came back (a handle, a mode)
  std::int32_t i4 = 0;
};

inline ReplyKind classify(std::int32_t hresult) noexcept {
  if (hresult == kSOk) return ReplyKind::done;
  if (hresult == kSExecuting) return ReplyKind::executing;
  if (hresult == kEBufFull) return ReplyKind::resend;
  return hresult >= 0 ? ReplyKind::done : ReplyKind::error;  // other S_ codes are successes
}

/// Decodes a reply: the frame, then its arguments (0 or more; an R8 or R8-array argument is
/// read into `values`, others are checked for framing and skipped).
inline WireStatus decode_reply(const std::uint8_t* p, std::size_t size, Reply& r) noexcept {
  std::uint16_t serial = 0, argc = 0;
  std::int32_t hresult = 0;
  WireStatus st = detail::check_frame(p, size, &serial, &hresult, &argc);
  if (st != WireStatus::ok) return st;
  const std::uint8_t* q = p + 15;
  std::size_t avail = size - 15 - 1;
  std::size_t count = 0;
  double values[kMaxArrayInReply] = {};
  bool has_i4 = false;
  std::int32_t i4 = 0;
  for (std::uint16_t i = 0; i < argc; ++i) {
    detail::Arg a;
    st = detail::read_arg(q, avail, &a);
    if (st != WireStatus::ok) return st;
    if ((a.type == kVtI4 || a.type == kVtUi4) && a.count == 1 && a.data_size == 4 && !has_i4) {
      has_i4 = true;
      i4 = wire::get_i32(a.data);
    }
    if (a.type == kVtR8 || a.type == (kVtR8 | kVtArray)) {
      if (a.data_size != 8 * std::size_t(a.count)) return WireStatus::bad_length;
      if (count + a.count > kMaxArrayInReply) return WireStatus::bad_count;
      for (std::uint32_t k = 0; k < a.count; ++k) {
        const double d = wire::get_f64(a.data + 8 * k);
        if (!wire::finite_f64(d)) return WireStatus::non_finite;
        values[count++] = d;
      }
    }
    q += a.total;
    avail -= a.total;
  }
  if (avail != 0) return WireStatus::bad_length;
  r.serial = serial;
  r.hresult = hresult;
  r.kind = classify(hresult);
  r.count = count;
  for (std::size_t k = 0; k < kMaxArrayInReply; ++k) r.values[k] = values[k];
  r.has_i4 = has_i4;
  r.i4 = i4;
  return WireStatus::ok;
}

/// Encodes a reply (for tests, simulators of the controller and fuzz seeds): HRESULT and an
/// optional R8 array argument of `count` values (0: no argument).
inline WireStatus encode_reply(std::uint16_t serial, std::int32_t hresult, const double* values,
                               std::size_t count, std::uint8_t* out, std::size_t cap,
                               std::size_t* written) noexcept {
  if (written) *written = 0;
  if (serial == 0) return WireStatus::bad_value;
  if (count > kMaxArrayInReply) return WireStatus::bad_count;
  const std::size_t size = 15 + (count ? 10 + 8 * count : 0) + 1;
  if (cap < size) return WireStatus::buffer_too_small;
  for (std::size_t i = 0; i < count; ++i)
    if (!wire::finite_f64(values[i])) return WireStatus::non_finite;
  std::uint8_t* p = detail::put_frame_header(out, size, serial, hresult, count ? 1 : 0);
  if (count) {
    wire::put_uint<std::uint32_t>(p, static_cast<std::uint32_t>(6 + 8 * count));
    p += 4;
    wire::put_uint<std::uint16_t>(p, kVtR8 | kVtArray);
    p += 2;
    wire::put_uint<std::uint32_t>(p, static_cast<std::uint32_t>(count));
    p += 4;
    for (std::size_t i = 0; i < count; ++i) {
      wire::put_f64(p, values[i]);
      p += 8;
    }
  }
  *p++ = kEot;
  if (written) *written = size;
  return WireStatus::ok;
}

}  // namespace parallax::io::bcap

namespace parallax::io {

/// b-CAP's slvMove as a codec type for `io::JointWriter` (io/joint_writer.hpp): the joints in
/// degrees, padded with zeros to the `joints` (6, 8 or 9) the RC8 takes, with the robot handle
/// and a serial 1…65535 (wrapping past 0). For the bare stream; the whole session
/// (io/bcap_session.hpp) reads every reply and sends the writer's `position()` itself.
struct BcapCodec {
  static constexpr const char* kName = "bcap";
  static constexpr std::size_t kMaxPacketSize = bcap::slv_move_size(bcap::kMaxJoints);
  std::int32_t handle = 0;   ///< from the controller's Controller_GetRobot
  int joints = 6;            ///< values in each slvMove: 6, 8 or 9, at least the joints streamed
  std::uint16_t serial = 0;  ///< the last packet's serial (0 before the first)
  void validate(int streamed) const {
    if (!bcap::valid_joint_count(static_cast<std::size_t>(joints)))
      throw std::invalid_argument("parallax::io::BcapCodec: joints must be 6, 8 or 9");
    if (joints < streamed)
      throw std::invalid_argument("parallax::io::BcapCodec: joints (" + std::to_string(joints) +
                                  ") must be at least the " + std::to_string(streamed) +
                                  " joints streamed; slvMove takes 6, 8 or 9");
  }
  WireStatus encode(const double* q_rad, int streamed, std::int64_t /*now_ns*/, std::uint8_t* out,
                    std::size_t cap, std::size_t* n) noexcept {
    double deg[bcap::kMaxJoints] = {};
    for (int i = 0; i < streamed && i < static_cast<int>(bcap::kMaxJoints); ++i)
      deg[i] = q_rad[i] * (180.0 / 3.14159265358979323846);  // M_PI
    serial = bcap::next_serial(serial);
    return bcap::encode_slv_move(serial, handle, deg, static_cast<std::size_t>(joints), out, cap,
                                 n);
  }
};

}  // namespace parallax::io
