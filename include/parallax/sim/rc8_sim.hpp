/// @file
/// A simulated DENSO RC8 controller that answers b-CAP requests: the logic of
/// `parallax_rc8_sim` and the test double of every b-CAP test. It takes request bytes and the
/// time, and gives reply bytes and a log entry; the program puts UDP or TCP around it
/// (`serve_one`, `serve_one_tcp`).
///
/// What it plays (docs/io.md, "The simulated RC8", says what is ours and what is DENSO's):
/// - the session state machine: Service_Start → Controller_Connect → Controller_GetRobot →
///   Robot_Execute TakeArm → Motor 1 → (slvRecvFormat) → slvChangeMode → slvMove …, and back;
///   a request out of order is refused with an error HRESULT, an unknown handle with E_HANDLE,
///   an unknown function or command with E_NOTIMPL, bad arguments with E_INVALIDARG;
/// - slave mode (J type only): a buffer of `buffer` points, one taken every `cycle` (8 ms);
///   a full buffer answers E_BUF_FULL; the point that fills it S_BUF_FULL;
///   more than `missed_cycles` cycles in a row without a point puts the controller in error
///   (E_SIM_MISSED_CYCLE), as a real RC8 errors when its slave-mode commands stop;
/// - the VP-6242's joint limits and a maximum joint speed: a point beyond a limit, or further
///   from the point before it than `max_speed` × `cycle`, is refused with an error and puts the
///   controller in error — never clamped;
/// - a controller in error refuses slvMove, TakeArm, Motor 1 and slvChangeMode ≠ 0 with
///   E_SIM_CONTROLLER_IN_ERROR until the next Service_Start, and takes the shutdown requests;
/// - replies to slvMove in the layout slvRecvFormat chose, as DENSO's driver
///   (denso_robot_core's ParseRecvParameter) reads them: pose P (0x0001: X, Y, Z [mm], RX, RY,
///   RZ [deg], FIG — 7 values, the default), J (0x0002: J1…J8 [deg] — 8 values), P+J
///   (0x0004: 15); alone an R8 array, with any of time (0x0010), hand I/O (0x0020), current
///   (0x0040, 8 values) and mini I/O (0x0100) a VARIANT array in DENSO's order (time, pose,
///   mini I/O, hand I/O, current). T and T+J (0x0003, 0x0005) and user I/O (0x0200) are not
///   modelled: refused with E_INVALIDARG;
/// - the argument forms DENSO's clients use: `Motor` and `TakeArm` as a scalar, an I4 array
///   (`[1, 0]`, DENSO's Python client) or a VARIANT array; `slvRecvFormat` with or without
///   its time format;
/// - the UDP retry rule: a request whose reserved word equals the last request's and whose
///   serial differs is a retry; it is answered with the stored reply, not executed again;
/// - faults for tests: an E_BUF_FULL burst, an error HRESULT, after the n-th slvMove.
/// `handle` and `advance` are noexcept and allocation-free. A server, so it lives in sim/ with
/// the rest of the simulated world; the client is io/bcap_session.hpp. (In 0.1:
/// `parallax::io::bcap::Rc8Sim` in io/rc8_sim.hpp, still a deprecated alias.)
#pragma once

#include <cmath>
#include <cstring>

#include "parallax/io/bcap_session.hpp"
#include "parallax/robot/denso_vp6242.hpp"

namespace parallax::sim {

/// The simulator's implementation, written in the b-CAP client's vocabulary.
namespace rc8_detail {
using namespace parallax::io;
using namespace parallax::io::bcap;

struct Rc8Config {
  double cycle = 0.008;    ///< [s] the slave-mode cycle
  int missed_cycles = 3;   ///< cycles in a row without a point before the controller errs
  std::size_t buffer = 4;  ///< slave-mode buffer depth [points], 1…64
  /// The VP-6242's joint limits [deg] (DENSO's data sheet, as robot::denso_vp6242) and a
  /// joint speed [deg/s]: 57.3°/s (1 rad/s), the library's conservative default, since no
  /// public speed figures exist for the arm.
  double lower_deg[6] = {-160, -120, 20, -160, -120, -360};
  double upper_deg[6] = {160, 120, 160, 160, 120, 360};
  double max_speed_deg_s[6] = {57.29577951308232, 57.29577951308232, 57.29577951308232,
                               57.29577951308232, 57.29577951308232, 57.29577951308232};
  /// Where the arm stands at start [deg]: the simulator's start pose (sim::ArmModel::q0,
  /// 0, 0, 2.3, 0, 0.8, 0 rad).
  double q0_deg[6] = {0, 0, 131.78029288008932, 0, 45.836623610465864, 0};
  long buf_full_after = -1;  ///< after this many accepted slvMove, answer E_BUF_FULL …
  int buf_full_count = 0;    ///< … this many times in a row
  long error_after = -1;     ///< after this many accepted slvMove, answer `error_code` and err
  std::int32_t error_code = kESimInjected;
};

/// One request as the controller saw it.
struct Rc8LogEntry {
  double t = 0;
  std::uint16_t serial = 0, reserved = 0;
  std::int32_t function = 0;
  char command[24] = {};  ///< Robot_Execute's command, or ""
  std::int32_t hresult = 0;
  bool retry = false;      ///< answered from the stored reply
  bool malformed = false;  ///< not a b-CAP request: not answered
};

constexpr const char* function_name(std::int32_t f) noexcept {
  switch (f) {
    case kServiceStart:
      return "Service_Start";
    case kServiceStop:
      return "Service_Stop";
    case kControllerConnect:
      return "Controller_Connect";
    case kControllerDisconnect:
      return "Controller_Disconnect";
    case kControllerGetRobot:
      return "Controller_GetRobot";
    case kRobotExecute:
      return "Robot_Execute";
    case kRobotRelease:
      return "Robot_Release";
    default:
      return "unknown";
  }
}

class Rc8Sim {
 public:
  static constexpr std::int32_t kControllerHandle = 0x11;
  static constexpr std::int32_t kRobotHandle = 0x21;

  explicit Rc8Sim(const Rc8Config& config = {}) noexcept : config_(config) {
    if (config_.buffer < 1) config_.buffer = 1;
    if (config_.buffer > kMaxBuffer) config_.buffer = kMaxBuffer;
    for (int i = 0; i < 6; ++i) q_[i] = config_.q0_deg[i];
  }

  /// Runs the slave-mode cycles due by `now` [s].
  void advance(double now) noexcept {
    if (!slave_) return;
    while (now >= next_cycle_) {
      next_cycle_ += config_.cycle;
      ++cycles_;
      if (count_ > 0) {
        for (int i = 0; i < 6; ++i) q_[i] = buffer_[head_][i];
        head_ = (head_ + 1) % config_.buffer;
        --count_;
        missed_ = 0;
      } else if (++missed_ > config_.missed_cycles && error_ == 0) {
        error_ = kESimMissedCycle;
        ++missed_cycle_errors_;
      }
    }
  }

  /// Answers one datagram received at `now`; returns the reply's size (0: not a request, no
  /// reply). `log` (optional) gets what happened.
  std::size_t handle(const std::uint8_t* p, std::size_t n, double now, std::uint8_t* out,
                     std::size_t cap, Rc8LogEntry* log = nullptr) noexcept {
    advance(now);
    now_ = now;
    Rc8LogEntry e;
    e.t = now;
    Request r;
    if (decode_request(p, n, r) != WireStatus::ok) {
      e.malformed = true;
      if (log) *log = e;
      ++malformed_;
      return 0;
    }
    e.serial = r.serial;
    e.reserved = r.reserved;
    e.function = r.function;
    if (r.function == kRobotExecute && r.argc >= 2)
      (void)arg_bstr(r.args[1], e.command, sizeof e.command);
    // A retry (UDP): the same reserved word as the last request, another serial.
    if (r.reserved != 0 && have_last_ && r.reserved == last_reserved_ && r.serial != last_serial_ &&
        last_size_ <= cap) {
      std::memcpy(out, last_reply_, last_size_);
      wire::put_uint<std::uint16_t>(out + 5, r.serial);
      last_serial_ = r.serial;
      e.hresult = last_hresult_;
      e.retry = true;
      if (log) *log = e;
      ++retries_;
      return last_size_;
    }
    PacketWriter w(out, cap);
    const std::int32_t h = execute(r, now, w);
    if (reply_kind_ == ReplyData::none) {
      w.begin(r.serial, r.reserved, h);
    }
    std::size_t size = 0;
    if (w.finish(&size) != WireStatus::ok) return 0;
    e.hresult = h;
    if (log) *log = e;
    if (size <= sizeof last_reply_) {
      std::memcpy(last_reply_, out, size);
      last_size_ = size;
      last_serial_ = r.serial;
      last_reserved_ = r.reserved;
      last_hresult_ = h;
      have_last_ = true;
    }
    return size;
  }

  // State, for tests and the program's summary.
  bool service() const noexcept { return service_; }
  bool connected() const noexcept { return connected_; }
  bool robot() const noexcept { return robot_; }
  bool arm() const noexcept { return arm_; }
  bool motor() const noexcept { return motor_; }
  bool slave() const noexcept { return slave_; }
  std::int32_t error() const noexcept { return error_; }
  const double* joints_deg() const noexcept { return q_; }
  std::size_t buffered() const noexcept { return count_; }
  long cycles() const noexcept { return cycles_; }
  long accepted_moves() const noexcept { return moves_; }
  long refused_moves() const noexcept { return refused_moves_; }
  long buf_full_replies() const noexcept { return buf_full_; }
  long retries() const noexcept { return retries_; }
  long malformed() const noexcept { return malformed_; }
  const Rc8Config& config() const noexcept { return config_; }

 private:
  static constexpr std::size_t kMaxBuffer = 64;
  enum class ReplyData : std::uint8_t { none, written };

  std::int32_t execute(const Request& r, double now, PacketWriter& w) noexcept {
    reply_kind_ = ReplyData::none;
    switch (r.function) {
      case kServiceStart:
        reset_session();
        service_ = true;
        error_ = 0;
        return kSOk;
      case kServiceStop:
        reset_session();
        return kSOk;
      case kControllerConnect:
        if (!service_) return kEAccessDenied;
        if (r.argc != 4) return kEInvalidArg;
        connected_ = true;
        return reply_i4(r, w, kControllerHandle);
      case kControllerDisconnect: {
        std::int32_t h = 0;
        if (r.argc < 1 || !arg_int(r.args[0], &h)) return kEInvalidArg;
        if (!connected_ || h != kControllerHandle) return kEHandle;
        release_robot();
        connected_ = false;
        return kSOk;
      }
      case kControllerGetRobot: {
        std::int32_t h = 0;
        if (r.argc != 3 || !arg_int(r.args[0], &h)) return kEInvalidArg;
        if (!connected_ || h != kControllerHandle) return kEHandle;
        robot_ = true;
        return reply_i4(r, w, kRobotHandle);
      }
      case kRobotRelease: {
        std::int32_t h = 0;
        if (r.argc < 1 || !arg_int(r.args[0], &h)) return kEInvalidArg;
        if (!robot_ || h != kRobotHandle) return kEHandle;
        release_robot();
        return kSOk;
      }
      case kRobotExecute:
        return robot_execute(r, now, w);
      default:
        return kENotImpl;
    }
  }

  std::int32_t robot_execute(const Request& r, double now, PacketWriter& w) noexcept {
    std::int32_t h = 0;
    char cmd[24];
    if (r.argc < 2 || !arg_int(r.args[0], &h) || !arg_bstr(r.args[1], cmd, sizeof cmd))
      return kEInvalidArg;
    if (!robot_ || h != kRobotHandle) return kEHandle;
    const bool has_param = r.argc >= 3 && r.args[2].type != kVtEmpty;
    std::int32_t v = 0;
    if (same_command(cmd, "slvMove")) return slv_move(r, w);
    std::int32_t ints[2] = {};
    std::size_t n_ints = 0;
    const bool int_param = has_param && arg_ints(r.args[2], ints, 2, &n_ints);
    if (same_command(cmd, "TakeArm")) {  // [arm group[, keep]], or none
      if (error_) return kESimInError;
      if (has_param && !int_param) return kEInvalidArg;
      arm_ = true;
      return kSOk;
    }
    if (same_command(cmd, "GiveArm")) {
      if (slave_) return kEAccessDenied;  // leave slave mode first
      arm_ = false;
      return kSOk;
    }
    if (same_command(cmd, "Motor")) {  // state[, nowait]
      v = ints[0];
      if (!int_param || (v != 0 && v != 1)) return kEInvalidArg;
      if (!arm_) return kESimNoArm;
      if (v == 1 && error_) return kESimInError;
      if (v == 0 && slave_) return kEAccessDenied;  // leave slave mode first
      motor_ = v == 1;
      return kSOk;
    }
    if (same_command(cmd, "slvRecvFormat")) {  // format[, time format]
      v = ints[0];
      if (!int_param || !supported_recv_format(v)) return kEInvalidArg;
      if (n_ints == 2 && ints[1] != 0 && ints[1] != 1) return kEInvalidArg;  // ms or µs
      if (slave_) return kEAccessDenied;
      recv_format_ = v;
      time_us_ = n_ints == 2 && ints[1] == 1;
      return kSOk;
    }
    if (same_command(cmd, "slvGetMode")) return reply_i4(r, w, slave_ ? mode_ : 0);
    if (same_command(cmd, "CurJnt")) return reply_joints(r, w, kSOk, 6);
    if (same_command(cmd, "slvChangeMode")) {
      v = ints[0];
      if (!int_param || n_ints != 1) return kEInvalidArg;
      if (v == 0) {
        slave_ = false;
        count_ = 0;
        return kSOk;
      }
      const std::int32_t kind = v & 0xF, mode = v & ~0xF;
      if (kind != 2 || (mode != 0 && mode != 0x100 && mode != 0x200))
        return kEInvalidArg;  // J type only
      if (error_) return kESimInError;
      if (!arm_) return kESimNoArm;
      if (!motor_) return kESimMotorOff;
      slave_ = true;
      mode_ = v;
      count_ = 0;
      head_ = 0;
      missed_ = 0;
      next_cycle_ = now + config_.cycle;
      return kSOk;
    }
    return kENotImpl;
  }

  std::int32_t slv_move(const Request& r, PacketWriter& w) noexcept {
    const std::int32_t h = check_move(r);
    if (h == kEBufFull) ++buf_full_;
    if (h < 0) {
      ++refused_moves_;
      return h;
    }
    const std::int32_t ok = count_ == config_.buffer ? kSBufFull : kSOk;
    return reply_move(r, w, ok);
  }

  std::int32_t check_move(const Request& r) noexcept {
    if (error_) return kESimInError;
    if (!arm_) return kESimNoArm;
    if (!slave_) return kESimNotSlave;
    double q[kMaxJoints];
    std::size_t n = 0;
    if (r.argc != 3 || !arg_r8_array(r.args[2], q, kMaxJoints, &n) || !valid_joint_count(n))
      return kEInvalidArg;
    if (config_.error_after >= 0 && moves_ >= config_.error_after) {
      error_ = config_.error_code;
      return error_;
    }
    if (config_.buf_full_after >= 0 && moves_ >= config_.buf_full_after &&
        injected_full_ < config_.buf_full_count) {
      ++injected_full_;
      return kEBufFull;
    }
    if (count_ >= config_.buffer) return kEBufFull;
    const double* prev = count_ > 0 ? buffer_[(head_ + count_ - 1) % config_.buffer] : q_;
    for (int i = 0; i < 6; ++i) {
      // 1e-9° of slack: a limit reached exactly in radians may round past it in degrees.
      if (q[i] < config_.lower_deg[i] - 1e-9 || q[i] > config_.upper_deg[i] + 1e-9) {
        error_ = kESimJointLimit;
        return error_;
      }
      const double step = std::fabs(q[i] - prev[i]);
      const double allowed = config_.max_speed_deg_s[i] * config_.cycle;
      if (step > allowed * (1 + 1e-9) + 1e-9) {
        error_ = kESimSpeedLimit;
        return error_;
      }
    }
    double* slot = buffer_[(head_ + count_) % config_.buffer];
    for (int i = 0; i < 6; ++i) slot[i] = q[i];
    ++count_;
    ++moves_;
    move_count_ = n;
    return kSOk;
  }

  std::int32_t reply_i4(const Request& r, PacketWriter& w, std::int32_t v) noexcept {
    w.begin(r.serial, r.reserved, kSOk);
    w.i4(v);
    reply_kind_ = ReplyData::written;
    return kSOk;
  }
  std::int32_t reply_joints(const Request& r, PacketWriter& w, std::int32_t h,
                            std::size_t n) noexcept {
    w.begin(r.serial, r.reserved, h);
    if (recv_format_ == kRecvFormatJoints || !slave_) {
      double q[kMaxJoints] = {};
      for (int i = 0; i < 6; ++i) q[i] = q_[i];
      w.r8_array(q, n < 6 ? 6 : n);
    }
    reply_kind_ = ReplyData::written;
    return h;
  }
  /// The formats of the class comment: pose P, J or P+J, and the time, hand I/O, current and
  /// mini I/O words.
  static bool supported_recv_format(std::int32_t f) noexcept {
    const std::int32_t pose = f & 0xF, flags = f & ~0xF;
    if (pose != kRecvPoseP && pose != kRecvPoseJ && pose != kRecvPosePJ) return false;
    return (flags & ~(kRecvTime | kRecvHandIo | kRecvCurrent | kRecvMiniIo)) == 0;
  }

  /// slvMove's reply: the pose of `recv_format_`, alone or with its extra words.
  std::int32_t reply_move(const Request& r, PacketWriter& w, std::int32_t h) noexcept {
    w.begin(r.serial, r.reserved, h);
    double pose[15] = {};
    std::size_t n = 0;
    const std::int32_t kind = recv_format_ & 0xF;
    if (kind == kRecvPoseP || kind == kRecvPosePJ) {
      pose_p(pose);
      n = 7;
    }
    if (kind == kRecvPoseJ || kind == kRecvPosePJ) {
      for (int i = 0; i < 6; ++i) pose[n + i] = q_[i];  // J7, J8: 0 on a 6-axis arm
      n += 8;
    }
    const std::int32_t flags = recv_format_ & ~0xF;
    if (flags == 0) {
      w.r8_array(pose, n);
    } else {
      const int items = 1 + !!(flags & kRecvTime) + !!(flags & kRecvMiniIo) +
                        !!(flags & kRecvHandIo) + !!(flags & kRecvCurrent);
      w.variant_array(static_cast<std::size_t>(items));
      if (flags & kRecvTime) {
        const double t = time_us_ ? now_ * 1e6 : now_ * 1e3;
        w.variant_i4(static_cast<std::int32_t>(std::fmod(t, 2147483648.0)));
      }
      w.variant_r8_array(pose, n);
      if (flags & kRecvMiniIo) w.variant_i4(0);
      if (flags & kRecvHandIo) w.variant_i4(0);
      if (flags & kRecvCurrent) {
        const double current[8] = {};
        w.variant_r8_array(current, 8);
      }
    }
    reply_kind_ = ReplyData::written;
    return h;
  }

  /// P-type pose of the flange: X, Y, Z [mm] in the robot base of the library's VP-6242
  /// model, RX, RY, RZ [deg] with R = Rz(RZ)·Ry(RY)·Rx(RX) (rotations about the base's fixed
  /// X, then Y, then Z), and FIG −1 (the figure is not modelled).
  void pose_p(double* p) const noexcept {
    Eigen::Matrix<double, 6, 1> q;
    for (int i = 0; i < 6; ++i) q(i) = q_[i] * M_PI / 180.0;
    Pose<double> f = Pose<double>::Identity();
    if (arm_model_.forward(q, f) != Status::ok) return;
    const Mat3<double> m = f.linear();
    const double ry = std::atan2(-m(2, 0), std::hypot(m(0, 0), m(1, 0)));
    const double rx = std::atan2(m(2, 1), m(2, 2)), rz = std::atan2(m(1, 0), m(0, 0));
    for (int i = 0; i < 3; ++i) p[i] = f.translation()(i) * 1000.0;
    p[3] = rx * 180.0 / M_PI;
    p[4] = ry * 180.0 / M_PI;
    p[5] = rz * 180.0 / M_PI;
    p[6] = -1;
  }

  void release_robot() noexcept {
    robot_ = arm_ = motor_ = slave_ = false;
    count_ = 0;
  }
  void reset_session() noexcept {
    service_ = connected_ = false;
    release_robot();
    recv_format_ = kRecvPoseP;
    time_us_ = false;
  }

  Rc8Config config_;
  robot::SerialChain<double, 6> arm_model_ = robot::denso_vp6242<double>();  ///< for P poses
  bool service_ = false, connected_ = false, robot_ = false, arm_ = false, motor_ = false,
       slave_ = false;
  std::int32_t error_ = 0, mode_ = 0, recv_format_ = kRecvPoseP;
  bool time_us_ = false;
  double now_ = 0;
  double q_[6] = {};
  double buffer_[kMaxBuffer][6] = {};
  std::size_t head_ = 0, count_ = 0, move_count_ = 6;
  double next_cycle_ = 0;
  int missed_ = 0, injected_full_ = 0;
  long cycles_ = 0, moves_ = 0, refused_moves_ = 0, buf_full_ = 0, retries_ = 0, malformed_ = 0,
       missed_cycle_errors_ = 0;
  ReplyData reply_kind_ = ReplyData::none;
  std::uint8_t last_reply_[512] = {};
  std::size_t last_size_ = 0;
  std::uint16_t last_serial_ = 0, last_reserved_ = 0;
  std::int32_t last_hresult_ = 0;
  bool have_last_ = false;
};

/// The UDP side of the simulator: waits up to `timeout_ms` for one datagram on `socket`,
/// runs the cycles due, answers it to its sender. Returns true if a datagram came (`log` then
/// says what it was). `now` gives the simulator's time [s].
template <class Now>
bool serve_one(UdpSocket& socket, Rc8Sim& sim, Now&& now, int timeout_ms,
               Rc8LogEntry* log = nullptr) noexcept {
  std::uint8_t in[1024], out[1024];
  std::size_t n = 0;
  Endpoint from;
  const IoStatus io = socket.receive(in, sizeof in, &n, timeout_ms, &from);
  sim.advance(now());
  if (io != IoStatus::ok) return false;
  const std::size_t reply = sim.handle(in, n, now(), out, sizeof out, log);
  if (reply > 0) (void)socket.send_to(from, out, reply, 10);
  return true;
}

/// What `serve_one_tcp` did.
enum class TcpServe : std::uint8_t {
  served,   ///< one request read and answered (or logged as malformed)
  idle,     ///< nothing arrived in time
  closed,   ///< the client closed the connection, or it broke: accept the next one
  garbled,  ///< not b-CAP framing (no SOH, or a length out of range): the stream was closed
};

/// The TCP side of the simulator: reads one request from `stream` with DENSO's framing (SOH,
/// the 4-byte length, the rest), runs the cycles due, and answers it on the stream.
template <class Now>
TcpServe serve_one_tcp(TcpStream& stream, Rc8Sim& sim, Now&& now, int timeout_ms,
                       Rc8LogEntry* log = nullptr) noexcept {
  std::uint8_t in[1024], out[1024];
  IoStatus io = stream.receive_exact(in, 1, timeout_ms);
  sim.advance(now());
  if (io == IoStatus::timeout) return TcpServe::idle;
  if (io != IoStatus::ok) return TcpServe::closed;
  io = stream.receive_exact(in + 1, 4, 1000);  // the rest of a request is on its way
  if (io != IoStatus::ok) return TcpServe::closed;
  const std::uint32_t len = wire::get_uint<std::uint32_t>(in + 1);
  if (in[0] != 0x01 || len < 16 || len > sizeof in) {
    stream.close();
    return TcpServe::garbled;
  }
  if (stream.receive_exact(in + 5, len - 5, 1000) != IoStatus::ok) return TcpServe::closed;
  const std::size_t reply = sim.handle(in, len, now(), out, sizeof out, log);
  if (reply > 0 && stream.send_all(out, reply, 100) != IoStatus::ok) return TcpServe::closed;
  return TcpServe::served;
}

}  // namespace rc8_detail

using rc8_detail::function_name;
using rc8_detail::Rc8Config;
using rc8_detail::Rc8LogEntry;
using rc8_detail::Rc8Sim;
using rc8_detail::serve_one;
using rc8_detail::serve_one_tcp;
using rc8_detail::TcpServe;

}  // namespace parallax::sim
