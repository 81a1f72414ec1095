/// @file
/// The whole DENSO b-CAP session over UDP: any request built into a caller's
/// buffer, any request decoded (for the controller simulator), the UDP client with DENSO's
/// serial/reserved retry rule, and the session that takes an RC8 into slave mode, streams
/// slvMove with every reply read, and always leaves it in order.
///
/// Facts from DENSO's published b-CAP sources (bcap_client.c / bcap_funcid.h in
/// DENSORobot/denso_robot_ros, bcapclient.py in DENSORobot/orin_bcap), read, not copied:
/// - function ids: Service_Start 1 (BSTR option), Service_Stop 2, Controller_Connect 3 (BSTR
///   name, provider, machine, option → I4 handle), Controller_Disconnect 4 (handle),
///   Controller_GetRobot 7 (handle, BSTR name, option → I4 handle), Robot_Execute 64 (handle,
///   BSTR command, VARIANT parameter), Robot_Release 84 (handle);
/// - Robot_Execute commands: "TakeArm" [I4 arm group, I4 keep = 1], "Motor" I4 1/0,
///   "slvRecvFormat" I4 (0x0002: joints back), "slvChangeMode" I4 (0x202: slave mode 2, J type;
///   0x102 mode 1; 0 leaves slave mode), "slvMove" R8 array [deg], "GiveArm" no parameter;
/// - UDP: the reserved word carries the serial of the request's first attempt, each retry takes
///   the next serial, 1 to 7 attempts; a reply with another serial or S_EXECUTING (0x900) is
///   not the answer and the client goes on waiting; default port 5007;
/// - HRESULTs: E_BUF_FULL 0x83201483 (the slave buffer is full: send the same point again),
///   S_BUF_FULL 0x0F200501 (accepted, the buffer is now full).
/// What DENSO's sources leave open and this file decides is in docs/io.md, "The b-CAP session".
///
/// The cyclic part (`Session::move`) and every encoder and decoder are noexcept and
/// allocation-free; `Session::open` takes strings and may allocate.
#pragma once

#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "parallax/io/bcap.hpp"
#include "parallax/io/tcp_socket.hpp"
#include "parallax/io/udp_socket.hpp"

namespace parallax::io::bcap {

inline constexpr std::uint16_t kDefaultPort = 5007;

inline constexpr std::int32_t kServiceStart = 1;
inline constexpr std::int32_t kServiceStop = 2;
inline constexpr std::int32_t kControllerConnect = 3;
inline constexpr std::int32_t kControllerDisconnect = 4;
inline constexpr std::int32_t kControllerGetRobot = 7;
inline constexpr std::int32_t kRobotRelease = 84;

inline constexpr std::uint16_t kVtEmpty = 0;
inline constexpr std::uint16_t kVtI2 = 2;
inline constexpr std::uint16_t kVtBool = 11;
inline constexpr std::uint16_t kVtVariant = 12;

inline constexpr std::int32_t kSlaveModeJ2 = 0x202;  ///< slave mode 2 (sync), joint positions
inline constexpr std::int32_t kRecvFormatJoints = 0x0002;
/// slvRecvFormat's values (DENSO's denso_robot_core: RECVFMT_*): the pose part (low 4 bits)
/// and the extra words.
inline constexpr std::int32_t kRecvPoseP = 0x0001, kRecvPoseJ = 0x0002, kRecvPoseT = 0x0003,
                              kRecvPosePJ = 0x0004, kRecvPoseTJ = 0x0005, kRecvTime = 0x0010,
                              kRecvHandIo = 0x0020, kRecvCurrent = 0x0040, kRecvMiniIo = 0x0100,
                              kRecvUserIo = 0x0200;

constexpr std::int32_t hr(std::uint32_t v) noexcept { return static_cast<std::int32_t>(v); }
inline constexpr std::int32_t kSBufFull = hr(0x0F200501u);
inline constexpr std::int32_t kENotImpl = hr(0x80004001u);
inline constexpr std::int32_t kEFail = hr(0x80004005u);
inline constexpr std::int32_t kEAccessDenied = hr(0x80070005u);
inline constexpr std::int32_t kEHandle = hr(0x80070006u);
inline constexpr std::int32_t kEInvalidArg = hr(0x80070057u);
// The controller simulator's own errors (parallax_rc8_sim). The real RC8 reports these cases with
// codes from DENSO's error table, which this project does not have; these carry the HRESULT
// customer bit (0x20000000) so that they cannot be taken for DENSO's.
inline constexpr std::int32_t kESimNotSlave = hr(0xA0000101u);    ///< slvMove outside slave mode
inline constexpr std::int32_t kESimNoArm = hr(0xA0000102u);       ///< needs TakeArm first
inline constexpr std::int32_t kESimMotorOff = hr(0xA0000103u);    ///< slave mode with the motor off
inline constexpr std::int32_t kESimJointLimit = hr(0xA0000104u);  ///< a point beyond a joint limit
inline constexpr std::int32_t kESimSpeedLimit =
    hr(0xA0000105u);  ///< a step faster than the joint speed
inline constexpr std::int32_t kESimMissedCycle = hr(0xA0000106u);  ///< no point for too many cycles
inline constexpr std::int32_t kESimInjected = hr(0xA0000107u);     ///< an error injected for a test
inline constexpr std::int32_t kESimInError =
    hr(0xA0000108u);  ///< refused: the controller is in error

/// The name of an HRESULT this project knows, or nullptr.
constexpr const char* hresult_name(std::int32_t h) noexcept {
  switch (h) {
    case kSOk:
      return "S_OK";
    case kSExecuting:
      return "S_EXECUTING";
    case kSBufFull:
      return "S_BUF_FULL";
    case kEBufFull:
      return "E_BUF_FULL";
    case kENotImpl:
      return "E_NOTIMPL";
    case kEFail:
      return "E_FAIL";
    case kEAccessDenied:
      return "E_ACCESSDENIED";
    case kEHandle:
      return "E_HANDLE";
    case kEInvalidArg:
      return "E_INVALIDARG";
    case kESimNotSlave:
      return "E_SIM_NOT_IN_SLAVE_MODE";
    case kESimNoArm:
      return "E_SIM_ARM_NOT_TAKEN";
    case kESimMotorOff:
      return "E_SIM_MOTOR_OFF";
    case kESimJointLimit:
      return "E_SIM_JOINT_LIMIT";
    case kESimSpeedLimit:
      return "E_SIM_JOINT_SPEED";
    case kESimMissedCycle:
      return "E_SIM_MISSED_CYCLE";
    case kESimInjected:
      return "E_SIM_INJECTED";
    case kESimInError:
      return "E_SIM_CONTROLLER_IN_ERROR";
    default:
      return nullptr;
  }
}

/// "NAME (0x........)" or "0x........" into `out` (at least 48 bytes).
inline const char* describe_hresult(std::int32_t h, char* out, std::size_t cap) noexcept {
  const char* name = hresult_name(h);
  if (name)
    std::snprintf(out, cap, "%s (0x%08X)", name, static_cast<unsigned>(h));
  else
    std::snprintf(out, cap, "0x%08X", static_cast<unsigned>(h));
  return out;
}

/// Builds one b-CAP packet (a request, or a reply when `function` is an HRESULT) in a caller's
/// buffer. Any argument that does not fit, or a non-finite double, makes `finish` fail.
class PacketWriter {
 public:
  PacketWriter(std::uint8_t* out, std::size_t cap) noexcept : out_(out), cap_(cap) {}

  void begin(std::uint16_t serial, std::uint16_t reserved, std::int32_t function) noexcept {
    pos_ = 0;
    argc_ = 0;
    variant_at_ = 0;
    status_ = cap_ < 16 ? WireStatus::buffer_too_small : WireStatus::ok;
    if (serial == 0) status_ = WireStatus::bad_value;
    if (status_ != WireStatus::ok) return;
    (void)detail::put_frame_header(out_, 0, serial, function, 0);
    wire::put_uint<std::uint16_t>(out_ + 7, reserved);
    pos_ = 15;
  }
  void empty() noexcept { header(kVtEmpty, 1, 0); }
  void i4(std::int32_t v) noexcept {
    if (header(kVtI4, 1, 4)) put_i32(v);
  }
  void i4_array(const std::int32_t* v, std::size_t n) noexcept {
    if (header(kVtI4 | kVtArray, n, 4 * n))
      for (std::size_t i = 0; i < n; ++i) put_i32(v[i]);
  }
  void r8_array(const double* v, std::size_t n) noexcept {
    for (std::size_t i = 0; i < n; ++i)
      if (!wire::finite_f64(v[i])) status_ = WireStatus::non_finite;
    if (header(kVtR8 | kVtArray, n, 8 * n))
      for (std::size_t i = 0; i < n; ++i) {
        wire::put_f64(out_ + pos_, v[i]);
        pos_ += 8;
      }
  }
  /// An ASCII string as a BSTR: u32 byte length, then UTF-16LE.
  void bstr(const char* ascii) noexcept {
    const std::size_t chars = std::strlen(ascii);
    if (!header(kVtBstr, 1, 4 + 2 * chars)) return;
    wire::put_uint<std::uint32_t>(out_ + pos_, static_cast<std::uint32_t>(2 * chars));
    pos_ += 4;
    for (std::size_t i = 0; i < chars; ++i) {
      wire::put_uint<std::uint16_t>(out_ + pos_, static_cast<std::uint8_t>(ascii[i]));
      pos_ += 2;
    }
  }
  /// A VT_VARIANT array of `n` elements, written next by `variant_i4` / `variant_r8_array`
  /// (each element its type, count and data, as DENSO's clients lay them out). Its length is
  /// set when the next argument starts or the packet finishes.
  void variant_array(std::size_t n) noexcept {
    if (header(kVtVariant | kVtArray, n, 0)) variant_at_ = pos_ - 10;
  }
  void variant_i4(std::int32_t v) noexcept {
    if (element(kVtI4, 1, 4)) put_i32(v);
  }
  void variant_r8_array(const double* v, std::size_t n) noexcept {
    for (std::size_t i = 0; i < n; ++i)
      if (!wire::finite_f64(v[i])) status_ = WireStatus::non_finite;
    if (element(kVtR8 | kVtArray, n, 8 * n))
      for (std::size_t i = 0; i < n; ++i) {
        wire::put_f64(out_ + pos_, v[i]);
        pos_ += 8;
      }
  }
  WireStatus finish(std::size_t* written) noexcept {
    if (written) *written = 0;
    close_variant();
    if (status_ == WireStatus::ok && pos_ + 1 > cap_) status_ = WireStatus::buffer_too_small;
    if (status_ != WireStatus::ok) return status_;
    out_[pos_++] = kEot;
    wire::put_uint<std::uint32_t>(out_ + 1, static_cast<std::uint32_t>(pos_));
    wire::put_uint<std::uint16_t>(out_ + 13, argc_);
    if (written) *written = pos_;
    return WireStatus::ok;
  }

 private:
  bool element(std::uint16_t type, std::size_t count, std::size_t data) noexcept {
    if (status_ != WireStatus::ok) return false;
    if (variant_at_ == 0 || pos_ + 6 + data + 1 > cap_) {
      status_ = variant_at_ == 0 ? WireStatus::bad_type : WireStatus::buffer_too_small;
      return false;
    }
    wire::put_uint<std::uint16_t>(out_ + pos_, type);
    wire::put_uint<std::uint32_t>(out_ + pos_ + 2, static_cast<std::uint32_t>(count));
    pos_ += 6;
    return true;
  }
  void close_variant() noexcept {
    if (variant_at_ == 0) return;
    wire::put_uint<std::uint32_t>(out_ + variant_at_,
                                  static_cast<std::uint32_t>(pos_ - variant_at_ - 4));
    variant_at_ = 0;
  }
  bool header(std::uint16_t type, std::size_t count, std::size_t data) noexcept {
    close_variant();
    if (status_ != WireStatus::ok) return false;
    if (pos_ + 10 + data + 1 > cap_ || count > 0xFFFFFFFFu) {
      status_ = WireStatus::buffer_too_small;
      return false;
    }
    wire::put_uint<std::uint32_t>(out_ + pos_, static_cast<std::uint32_t>(6 + data));
    wire::put_uint<std::uint16_t>(out_ + pos_ + 4, type);
    wire::put_uint<std::uint32_t>(out_ + pos_ + 6, static_cast<std::uint32_t>(count));
    pos_ += 10;
    ++argc_;
    return true;
  }
  void put_i32(std::int32_t v) noexcept {
    wire::put_i32(out_ + pos_, v);
    pos_ += 4;
  }
  std::uint8_t* out_;
  std::size_t cap_;
  std::size_t pos_ = 0;
  std::uint16_t argc_ = 0;
  std::size_t variant_at_ = 0;  ///< where the open VARIANT array's length is, 0 if none
  WireStatus status_ = WireStatus::ok;
};

/// One argument of a decoded packet: its VARIANT type, element count and data bytes.
struct ArgView {
  std::uint16_t type = 0;
  std::uint32_t count = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

inline constexpr std::size_t kMaxArgs = 8;

/// A decoded request (or reply): the frame and views of up to 8 arguments into the packet.
struct Request {
  std::uint16_t serial = 0;
  std::uint16_t reserved = 0;
  std::int32_t function = 0;
  std::uint16_t argc = 0;
  ArgView args[kMaxArgs];
};

/// Checks the frame and the framing of every argument; the views point into `p`.
inline WireStatus decode_request(const std::uint8_t* p, std::size_t size, Request& r) noexcept {
  Request out;
  WireStatus st =
      detail::check_frame(p, size, &out.serial, &out.function, &out.argc, &out.reserved);
  if (st != WireStatus::ok) return st;
  if (out.argc > kMaxArgs) return WireStatus::bad_count;
  const std::uint8_t* q = p + 15;
  std::size_t avail = size - 15 - 1;
  for (std::uint16_t i = 0; i < out.argc; ++i) {
    detail::Arg a;
    st = detail::read_arg(q, avail, &a);
    if (st != WireStatus::ok) return st;
    out.args[i] = {a.type, a.count, a.data, a.data_size};
    q += a.total;
    avail -= a.total;
  }
  if (avail != 0) return WireStatus::bad_length;
  r = out;
  return WireStatus::ok;
}

/// An integer scalar (VT_I2, VT_I4 or VT_UI4).
inline bool arg_int(const ArgView& a, std::int32_t* v) noexcept {
  if (a.count != 1) return false;
  if ((a.type == kVtI4 || a.type == kVtUi4) && a.size == 4) {
    *v = wire::get_i32(a.data);
    return true;
  }
  if (a.type == kVtI2 && a.size == 2) {
    *v = static_cast<std::int16_t>(wire::get_uint<std::uint16_t>(a.data));
    return true;
  }
  return false;
}

/// Integers in any of the forms DENSO's clients send a command's parameters in: a scalar
/// (VT_I2, VT_I4, VT_UI4, or VT_BOOL as 1/0), an array of VT_I2 or VT_I4 (DENSO's Python client
/// sends a list of ints so: `Motor [1, 0]`), or a VT_VARIANT array of such scalars (the C and
/// C++ clients' `[state, nowait]`). Up to `cap` values into `out`; false on any other form.
inline bool arg_ints(const ArgView& a, std::int32_t* out, std::size_t cap,
                     std::size_t* n) noexcept {
  const auto scalar = [](std::uint16_t type, const std::uint8_t* d, std::size_t size,
                         std::int32_t* v) {
    if ((type == kVtI4 || type == kVtUi4) && size >= 4) {
      *v = wire::get_i32(d);
      return std::size_t(4);
    }
    if ((type == kVtI2 || type == kVtBool) && size >= 2) {
      const auto x = static_cast<std::int16_t>(wire::get_uint<std::uint16_t>(d));
      *v = type == kVtBool ? (x != 0 ? 1 : 0) : x;
      return std::size_t(2);
    }
    return std::size_t(0);
  };
  if (a.count < 1 || a.count > cap) return false;
  if (!(a.type & kVtArray)) {
    if (a.count != 1 || scalar(a.type, a.data, a.size, out) != a.size) return false;
    *n = 1;
    return true;
  }
  const std::uint16_t element = a.type & ~kVtArray;
  std::size_t at = 0;
  for (std::uint32_t i = 0; i < a.count; ++i) {
    std::size_t used = 0;
    if (element == kVtVariant) {  // each element: type (2), count (4), data
      if (a.size - at < 6) return false;
      const std::uint16_t t = wire::get_uint<std::uint16_t>(a.data + at);
      if (wire::get_uint<std::uint32_t>(a.data + at + 2) != 1) return false;
      used = scalar(t, a.data + at + 6, a.size - at - 6, &out[i]);
      if (used == 0) return false;
      used += 6;
    } else {
      if (element == kVtBool) return false;  // not a form DENSO's clients send
      used = scalar(element, a.data + at, a.size - at, &out[i]);
      if (used == 0) return false;
    }
    at += used;
  }
  if (at != a.size) return false;
  *n = a.count;
  return true;
}

/// A BSTR as ASCII into `out` (capacity `cap`, NUL-terminated); false if it is not a BSTR,
/// is malformed, holds a non-ASCII character or does not fit.
inline bool arg_bstr(const ArgView& a, char* out, std::size_t cap) noexcept {
  if (a.type != kVtBstr || a.count != 1 || a.size < 4 || cap == 0) return false;
  const std::uint32_t bytes = wire::get_uint<std::uint32_t>(a.data);
  if (bytes % 2 != 0 || bytes != a.size - 4 || bytes / 2 + 1 > cap) return false;
  for (std::uint32_t i = 0; i < bytes / 2; ++i) {
    const std::uint16_t c = wire::get_uint<std::uint16_t>(a.data + 4 + 2 * i);
    if (c == 0 || c > 0x7F) return false;
    out[i] = static_cast<char>(c);
  }
  out[bytes / 2] = '\0';
  return true;
}

/// An R8 array (or an R8 scalar) into `out`; false on a wrong type, size or a non-finite value.
inline bool arg_r8_array(const ArgView& a, double* out, std::size_t cap, std::size_t* n) noexcept {
  if (a.type != (kVtR8 | kVtArray) && a.type != kVtR8) return false;
  if (a.count > cap || a.size != 8 * std::size_t(a.count)) return false;
  for (std::uint32_t i = 0; i < a.count; ++i) {
    out[i] = wire::get_f64(a.data + 8 * i);
    if (!wire::finite_f64(out[i])) return false;
  }
  *n = a.count;
  return true;
}

/// An I4 array into `out`.
inline bool arg_i4_array(const ArgView& a, std::int32_t* out, std::size_t cap,
                         std::size_t* n) noexcept {
  if (a.type != (kVtI4 | kVtArray) || a.count > cap || a.size != 4 * std::size_t(a.count))
    return false;
  for (std::uint32_t i = 0; i < a.count; ++i) out[i] = wire::get_i32(a.data + 4 * i);
  *n = a.count;
  return true;
}

/// ASCII comparison ignoring case (the RC8 takes "TakeArm" and "Takearm" alike).
inline bool same_command(const char* a, const char* b) noexcept {
  for (; *a && *b; ++a, ++b) {
    const char x = (*a >= 'A' && *a <= 'Z') ? static_cast<char>(*a - 'A' + 'a') : *a;
    const char y = (*b >= 'A' && *b <= 'Z') ? static_cast<char>(*b - 'A' + 'a') : *b;
    if (x != y) return false;
  }
  return *a == *b;
}

/// The outcome of one request: the transport, the reply's framing, the HRESULT and the reply.
struct CallResult {
  IoStatus io = IoStatus::ok;        ///< timeout: no answer after every attempt
  WireStatus wire = WireStatus::ok;  ///< the request could not be encoded
  std::int32_t hresult = kEFail;
  int attempts = 0;
  Reply reply;
  bool ok() const noexcept { return io == IoStatus::ok && wire == WireStatus::ok && hresult >= 0; }
};

/// What went wrong with a request, for a log line: no answer, an encoding error, or the HRESULT.
inline const char* describe(const CallResult& r, char* out, std::size_t cap) noexcept {
  if (r.io != IoStatus::ok) {
    std::snprintf(out, cap, "no answer from the controller (%s after %d attempt%s)",
                  to_string(r.io), r.attempts, r.attempts == 1 ? "" : "s");
    return out;
  }
  if (r.wire != WireStatus::ok) {
    std::snprintf(out, cap, "the request could not be encoded (%s)", to_string(r.wire));
    return out;
  }
  return describe_hresult(r.hresult, out, cap);
}

/// The two transports b-CAP runs over (DENSO's port 5007 for both).
enum class Transport : std::uint8_t { udp, tcp };

constexpr const char* to_string(Transport t) noexcept {
  return t == Transport::udp ? "udp" : "tcp";
}

/// A b-CAP client over a connected UDP socket or a TCP stream.
/// - UDP: each request gets `timeout_ms` per attempt and `attempts` attempts (1…7, as DENSO's
///   client allows), with the serial/reserved rule above.
/// - TCP: one attempt (the stream does not lose a request), the reserved word 0, and the
///   stream framing of DENSO's clients: read SOH and the 4-byte length, then the rest of the
///   packet; a reply with another serial, or S_EXECUTING, is skipped, as over UDP. A timeout
///   before any byte of the reply keeps the connection (a late reply is skipped by its
///   serial); a timeout inside a packet, a malformed header or a closed connection leaves the
///   stream out of step, so it is closed and every later call fails at once
///   (`IoStatus::error`). There is no automatic reconnect: DENSO's Python client has none,
///   and a new connection would need a new session on the controller.
class Client {
 public:
  struct Config {
    int timeout_ms = 200;  ///< per attempt (UDP), per request (TCP)
    int attempts = 3;      ///< 1…7 (UDP); TCP takes one
  };

  struct Stats {
    long requests = 0, retries = 0, timeouts = 0, stale_replies = 0, malformed_replies = 0,
         executing_replies = 0;
  };

  Client(UdpSocket socket, const Config& config) : socket_(std::move(socket)), config_(config) {
    check(config_);
  }
  /// Over TCP (`TcpStream::connect(host, 5007)`).
  Client(TcpStream stream, const Config& config) : tcp_(std::move(stream)), config_(config) {
    check(config_);
    config_.attempts = 1;
    transport_ = Transport::tcp;
  }

  /// Sends a request that `fill(PacketWriter&)` writes its arguments into, and waits for its
  /// answer. noexcept and allocation-free if `fill` is.
  template <class Fill>
  CallResult call(std::int32_t function, Fill&& fill) noexcept {
    CallResult r;
    PacketWriter w(request_, sizeof request_);
    const std::uint16_t first = serial_;
    // UDP: reserved = the first attempt's serial; TCP: 0, as DENSO's Python client sends.
    w.begin(first, transport_ == Transport::udp ? first : 0, function);
    fill(w);
    std::size_t n = 0;
    r.wire = w.finish(&n);
    if (r.wire != WireStatus::ok) return r;
    ++stats_.requests;
    if (transport_ == Transport::tcp) return call_tcp(n, r);
    for (int attempt = 0; attempt < config_.attempts; ++attempt) {
      const std::uint16_t serial = serial_;
      serial_ = next_serial(serial_);
      wire::put_uint<std::uint16_t>(request_ + 5, serial);
      r.attempts = attempt + 1;
      if (attempt > 0) ++stats_.retries;
      r.io = socket_.send(request_, n, config_.timeout_ms);
      if (r.io != IoStatus::ok) continue;
      r.io = await(serial, r.reply);
      if (r.io == IoStatus::ok) {
        r.hresult = r.reply.hresult;
        return r;
      }
    }
    ++stats_.timeouts;
    return r;
  }

  std::uint16_t next_serial_to_send() const noexcept { return serial_; }
  const Stats& stats() const noexcept { return stats_; }
  const Config& config() const noexcept { return config_; }
  Transport transport() const noexcept { return transport_; }
  UdpSocket& socket() noexcept { return socket_; }
  /// The TCP stream (closed when the client is UDP, or after the stream broke).
  TcpStream& stream() noexcept { return tcp_; }

 private:
  static void check(const Config& c) {
    if (c.attempts < 1 || c.attempts > 7)
      throw std::invalid_argument(
          "parallax::io::bcap::Client: attempts must be 1 to 7 (DENSO's range)");
    if (c.timeout_ms < 1 || c.timeout_ms > 60000)
      throw std::invalid_argument("parallax::io::bcap::Client: timeout_ms must be 1 to 60000");
  }

  CallResult& call_tcp(std::size_t n, CallResult& r) noexcept {
    const std::uint16_t serial = serial_;
    serial_ = next_serial(serial_);
    r.attempts = 1;
    if (!tcp_.is_open()) {
      r.io = IoStatus::error;
      return r;
    }
    r.io = tcp_.send_all(request_, n, config_.timeout_ms);
    if (r.io != IoStatus::ok) {  // part of a request may be on the wire: out of step
      if (r.io == IoStatus::timeout) ++stats_.timeouts;
      tcp_.close();
      return r;
    }
    r.io = await_tcp(serial, r.reply);
    if (r.io == IoStatus::ok) {
      r.hresult = r.reply.hresult;
      return r;
    }
    if (r.io == IoStatus::timeout) ++stats_.timeouts;
    if (r.io == IoStatus::error) tcp_.close();
    return r;
  }

  /// The next packet of the stream into `reply_`: SOH, the length, the rest.
  IoStatus read_packet(std::size_t* n, std::chrono::steady_clock::time_point deadline) noexcept {
    using Clock = std::chrono::steady_clock;
    const auto left = [&] {
      const auto ms =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      return ms < 0 ? 0 : static_cast<int>(ms);
    };
    IoStatus io = tcp_.receive_exact(reply_, 1, left());
    if (io != IoStatus::ok) return io;  // a timeout here has read nothing: still in step
    io = tcp_.receive_exact(reply_ + 1, 4, left());
    if (io == IoStatus::timeout) return IoStatus::error;  // inside a packet: out of step
    if (io != IoStatus::ok) return io;
    const std::uint32_t len = wire::get_uint<std::uint32_t>(reply_ + 1);
    if (reply_[0] != 0x01 || len < 16 || len > sizeof reply_) {
      ++stats_.malformed_replies;
      return IoStatus::error;  // not b-CAP framing: the stream cannot be followed
    }
    io = tcp_.receive_exact(reply_ + 5, len - 5, left());
    if (io == IoStatus::timeout) return IoStatus::error;
    *n = len;
    return io;
  }

  IoStatus await_tcp(std::uint16_t serial, Reply& reply) noexcept {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(config_.timeout_ms);
    for (;;) {
      std::size_t n = 0;
      const IoStatus io = read_packet(&n, deadline);
      if (io != IoStatus::ok) return io;
      if (is_answer(serial, n, reply)) return IoStatus::ok;  // else skipped: still in step
    }
  }

  /// Whether the `n` bytes in `reply_` are the answer to `serial` (then in `reply`); counts
  /// what it skips: a malformed packet, another serial's answer, S_EXECUTING.
  bool is_answer(std::uint16_t serial, std::size_t n, Reply& reply) noexcept {
    Reply got;
    if (decode_reply(reply_, n, got) != WireStatus::ok) {
      ++stats_.malformed_replies;
      return false;
    }
    if (got.serial != serial) {
      ++stats_.stale_replies;  // the answer to an earlier attempt or request
      return false;
    }
    if (got.hresult == kSExecuting) {
      ++stats_.executing_replies;
      return false;
    }
    reply = got;
    return true;
  }

  IoStatus await(std::uint16_t serial, Reply& reply) noexcept {
    using Clock = std::chrono::steady_clock;
    const auto deadline = Clock::now() + std::chrono::milliseconds(config_.timeout_ms);
    for (;;) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left < 0) return IoStatus::timeout;
      std::size_t n = 0;
      const IoStatus io = socket_.receive(reply_, sizeof reply_, &n, static_cast<int>(left) + 1);
      if (io == IoStatus::timeout) return io;
      if (io != IoStatus::ok) {
        ++stats_.malformed_replies;  // truncated, or an ICMP error (no controller on the port)
        if (io == IoStatus::error) {
          // ECONNREFUSED arrives at once when nothing listens; wait out the attempt instead of
          // spinning, so that the attempts keep their timeout.
          timespec ts{0, 1'000'000};
          nanosleep(&ts, nullptr);
        }
        continue;
      }
      if (is_answer(serial, n, reply)) return IoStatus::ok;
    }
  }

  UdpSocket socket_;
  TcpStream tcp_;
  Transport transport_ = Transport::udp;
  Config config_;
  std::uint16_t serial_ = 1;
  Stats stats_;
  std::uint8_t request_[512] = {};
  std::uint8_t reply_[1024] = {};
};

/// The steps of a session, in the order `open` takes them and `close` undoes them.
enum class Step : std::uint8_t {
  none,
  service_start,
  controller_connect,
  get_robot,
  take_arm,
  motor_on,
  current_joints,
  recv_format,
  slave_mode,
  stream,
  slave_mode_off,
  motor_off,
  give_arm,
  robot_release,
  controller_disconnect,
  service_stop
};

constexpr const char* to_string(Step s) noexcept {
  switch (s) {
    case Step::none:
      return "none";
    case Step::service_start:
      return "Service_Start";
    case Step::controller_connect:
      return "Controller_Connect";
    case Step::get_robot:
      return "Controller_GetRobot";
    case Step::take_arm:
      return "Robot_Execute TakeArm";
    case Step::motor_on:
      return "Robot_Execute Motor 1";
    case Step::current_joints:
      return "Robot_Execute CurJnt";
    case Step::recv_format:
      return "Robot_Execute slvRecvFormat";
    case Step::slave_mode:
      return "Robot_Execute slvChangeMode";
    case Step::stream:
      return "Robot_Execute slvMove";
    case Step::slave_mode_off:
      return "Robot_Execute slvChangeMode 0";
    case Step::motor_off:
      return "Robot_Execute Motor 0";
    case Step::give_arm:
      return "Robot_Execute GiveArm";
    case Step::robot_release:
      return "Robot_Release";
    case Step::controller_disconnect:
      return "Controller_Disconnect";
    case Step::service_stop:
      return "Service_Stop";
  }
  return "unknown";
}

struct SessionConfig {
  std::string service_option;   ///< Service_Start's option ("" or e.g. ",WDT=400")
  std::string controller_name;  ///< Controller_Connect: name, provider, machine, option
  std::string provider = "CaoProv.DENSO.VRC";
  std::string machine = "localhost";
  std::string controller_option;
  std::string robot_name = "Robot";  ///< Controller_GetRobot: name, option
  std::string robot_option;
  std::int32_t arm_group = 0;              ///< TakeArm [arm group, keep = 1]
  bool recv_format = true;                 ///< send slvRecvFormat (joints back) before slave mode
  std::int32_t slave_mode = kSlaveModeJ2;  ///< slvChangeMode's argument
  int joints = 6;                          ///< values per slvMove: 6, 8 or 9
  int max_buf_full_resends = 8;            ///< E_BUF_FULL: the same point again, at most this often
  int buf_full_wait_us = 1000;             ///< between those resends
};

/// The outcome of one slvMove.
struct MoveResult {
  enum class Kind : std::uint8_t {
    accepted,  ///< S_OK / S_BUF_FULL: the point was taken; `joints_deg` is where the arm is
    busy,      ///< E_BUF_FULL after every resend: the point was not taken (not an error)
    failed,    ///< an error HRESULT, no answer, or not streaming: the stream has stopped
  };
  Kind kind = Kind::failed;
  CallResult call;
  int resends = 0;        ///< E_BUF_FULL answers before the outcome
  std::size_t count = 0;  ///< joints in the reply (0 if it carried none)
  double joints_deg[kMaxJoints] = {};
};

/// What the session did: the step that failed (none if none) and its result; every shutdown
/// step that failed is counted.
struct SessionReport {
  Step failed_step = Step::none;
  CallResult failed;
  int shutdown_failures = 0;
  long moves = 0, buf_full = 0, busy = 0;
};

/// The session with one robot. `open` takes it from nothing to streaming; `move` sends one
/// point; `close` undoes whatever `open` did, in reverse order, however far it got, and is
/// called by the destructor. A `move` that fails stops the stream, leaves slave mode and
/// closes the session, with the failure in `report()`.
class Session {
 public:
  explicit Session(Client& client) noexcept : client_(client) {}
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  ~Session() { close(); }

  /// True when streaming. On false, `report()` names the step and its HRESULT, and everything
  /// opened before it has been closed again.
  bool open(const SessionConfig& config) {
    config_ = config;
    if (!valid_joint_count(static_cast<std::size_t>(config_.joints))) {
      report_.failed_step = Step::stream;
      report_.failed.wire = WireStatus::bad_count;
      return false;
    }
    report_ = {};
    if (!step(Step::service_start, kServiceStart,
              [&](PacketWriter& w) noexcept { w.bstr(config_.service_option.c_str()); }))
      return false;
    service_ = true;
    CallResult r;
    if (!step(
            Step::controller_connect, kControllerConnect,
            [&](PacketWriter& w) noexcept {
              w.bstr(config_.controller_name.c_str());
              w.bstr(config_.provider.c_str());
              w.bstr(config_.machine.c_str());
              w.bstr(config_.controller_option.c_str());
            },
            &r))
      return false;
    if (!r.reply.has_i4) return fail_open(Step::controller_connect, r);
    controller_ = r.reply.i4;
    have_controller_ = true;
    if (!step(
            Step::get_robot, kControllerGetRobot,
            [&](PacketWriter& w) noexcept {
              w.i4(controller_);
              w.bstr(config_.robot_name.c_str());
              w.bstr(config_.robot_option.c_str());
            },
            &r))
      return false;
    if (!r.reply.has_i4) return fail_open(Step::get_robot, r);
    robot_ = r.reply.i4;
    have_robot_ = true;
    const std::int32_t take[2] = {config_.arm_group, 1};
    if (!execute(Step::take_arm, "TakeArm", [&](PacketWriter& w) noexcept { w.i4_array(take, 2); }))
      return false;
    arm_ = true;
    if (!execute(Step::motor_on, "Motor", [](PacketWriter& w) noexcept { w.i4(1); })) return false;
    motor_ = true;
    // Where the arm stands: the first slvMove must start there.
    if (!step(
            Step::current_joints, kRobotExecute,
            [&](PacketWriter& w) noexcept {
              w.i4(robot_);
              w.bstr("CurJnt");
              w.empty();
            },
            &r))
      return false;
    if (r.reply.count < 6) return fail_open(Step::current_joints, r);
    start_count_ = r.reply.count < kMaxJoints ? r.reply.count : kMaxJoints;
    for (std::size_t i = 0; i < start_count_; ++i) start_deg_[i] = r.reply.values[i];
    if (config_.recv_format && !execute(Step::recv_format, "slvRecvFormat",
                                        [](PacketWriter& w) noexcept { w.i4(kRecvFormatJoints); }))
      return false;
    if (!execute(Step::slave_mode, "slvChangeMode",
                 [&](PacketWriter& w) noexcept { w.i4(config_.slave_mode); }))
      return false;
    slave_ = true;
    return true;
  }

  /// The joints [deg] the controller reported (CurJnt) before slave mode: where to start.
  const double* start_joints_deg() const noexcept { return start_deg_; }
  std::size_t start_joint_count() const noexcept { return start_count_; }

  bool streaming() const noexcept { return slave_; }

  /// One slvMove of `config.joints` values [deg] (the caller pads with 0). E_BUF_FULL: the same
  /// point again after `buf_full_wait_us`, at most `max_buf_full_resends` times, then `busy`.
  /// Any other error or no answer: the stream stops and the session closes (`failed`).
  MoveResult move(const double* joints_deg) noexcept {
    MoveResult m;
    if (!slave_) return m;
    const std::size_t n = static_cast<std::size_t>(config_.joints);
    for (;;) {
      m.call = client_.call(kRobotExecute, [&](PacketWriter& w) noexcept {
        w.i4(robot_);
        w.bstr("slvMove");
        w.r8_array(joints_deg, n);
      });
      ++report_.moves;
      if (m.call.io == IoStatus::ok && m.call.wire == WireStatus::ok &&
          m.call.hresult == kEBufFull) {
        ++report_.buf_full;
        if (m.resends >= config_.max_buf_full_resends) {
          ++report_.busy;
          m.kind = MoveResult::Kind::busy;
          return m;
        }
        ++m.resends;
        timespec ts{0, static_cast<long>(config_.buf_full_wait_us) * 1000L};
        nanosleep(&ts, nullptr);
        continue;
      }
      break;
    }
    if (!m.call.ok()) {
      report_.failed_step = Step::stream;
      report_.failed = m.call;
      close();
      return m;
    }
    m.kind = MoveResult::Kind::accepted;
    m.count = m.call.reply.count < kMaxJoints ? m.call.reply.count : kMaxJoints;
    for (std::size_t i = 0; i < m.count; ++i) m.joints_deg[i] = m.call.reply.values[i];
    return m;
  }

  /// The orderly shutdown: slvChangeMode 0, Motor 0, GiveArm, Robot_Release,
  /// Controller_Disconnect, Service_Stop — each step that `open` got past, every one tried even
  /// if one before it failed. noexcept and allocation-free: safe after a signal set a flag.
  void close() noexcept {
    if (slave_) {
      slave_ = false;
      shutdown(execute_call("slvChangeMode", [](PacketWriter& w) noexcept { w.i4(0); }));
    }
    if (motor_) {
      motor_ = false;
      shutdown(execute_call("Motor", [](PacketWriter& w) noexcept { w.i4(0); }));
    }
    if (arm_) {
      arm_ = false;
      shutdown(execute_call("GiveArm", [](PacketWriter& w) noexcept { w.empty(); }));
    }
    if (have_robot_) {
      have_robot_ = false;
      shutdown(client_.call(kRobotRelease, [&](PacketWriter& w) noexcept { w.i4(robot_); }));
    }
    if (have_controller_) {
      have_controller_ = false;
      shutdown(client_.call(kControllerDisconnect,
                            [&](PacketWriter& w) noexcept { w.i4(controller_); }));
    }
    if (service_) {
      service_ = false;
      shutdown(client_.call(kServiceStop, [](PacketWriter&) noexcept {}));
    }
  }

  const SessionReport& report() const noexcept { return report_; }
  std::int32_t robot_handle() const noexcept { return robot_; }
  std::int32_t controller_handle() const noexcept { return controller_; }

 private:
  template <class Fill>
  bool step(Step s, std::int32_t function, Fill&& fill, CallResult* out = nullptr) {
    const CallResult r = client_.call(function, fill);
    if (out) *out = r;
    if (!r.ok()) return fail_open(s, r);
    return true;
  }
  template <class Fill>
  CallResult execute_call(const char* command, Fill&& param) noexcept {
    return client_.call(kRobotExecute, [&](PacketWriter& w) noexcept {
      w.i4(robot_);
      w.bstr(command);
      param(w);
    });
  }
  template <class Fill>
  bool execute(Step s, const char* command, Fill&& param) {
    const CallResult r = execute_call(command, param);
    if (!r.ok()) return fail_open(s, r);
    return true;
  }
  bool fail_open(Step s, const CallResult& r) noexcept {
    report_.failed_step = s;
    report_.failed = r;
    close();
    return false;
  }
  void shutdown(const CallResult& r) noexcept {
    if (!r.ok()) ++report_.shutdown_failures;
  }

  Client& client_;
  SessionConfig config_;
  SessionReport report_;
  std::int32_t controller_ = 0, robot_ = 0;
  double start_deg_[kMaxJoints] = {};
  std::size_t start_count_ = 0;
  bool service_ = false, have_controller_ = false, have_robot_ = false, arm_ = false,
       motor_ = false, slave_ = false;
};

}  // namespace parallax::io::bcap
