// The simulated RC8 driven request by request, with its clock in the test's hands:
// the session state machine, refusals, the slave-mode buffer and cycle, the joint limits and
// speed, and the UDP retry rule.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "parallax/robot/denso_vp6242.hpp"
#include "parallax/sim/rc8_sim.hpp"

namespace {

using namespace parallax::io;
using namespace parallax::io::bcap;
using parallax::sim::function_name;
using parallax::sim::Rc8Config;
using parallax::sim::Rc8LogEntry;
using parallax::sim::Rc8Sim;
using parallax::sim::serve_one;

class Rc8 {
 public:
  explicit Rc8(const Rc8Config& c = {}) : sim(c) {}

  template <class Fill>
  Reply send(std::int32_t function, Fill&& fill, double t = -1, std::uint16_t reserved = 0) {
    if (t >= 0) now = t;
    std::uint8_t req[512], rep[1024];
    PacketWriter w(req, sizeof req);
    const std::uint16_t s = serial;
    serial = next_serial(serial);
    w.begin(s, reserved ? reserved : s, function);
    fill(w);
    std::size_t n = 0;
    EXPECT_EQ(w.finish(&n), WireStatus::ok);
    const std::size_t m = sim.handle(req, n, now, rep, sizeof rep, &last);
    Reply r;
    EXPECT_GT(m, 0u);
    EXPECT_EQ(decode_reply(rep, m, r), WireStatus::ok);
    EXPECT_EQ(r.serial, s);
    return r;
  }
  Reply exec(const char* cmd, std::int32_t v, std::int32_t handle = Rc8Sim::kRobotHandle) {
    return send(kRobotExecute, [&](PacketWriter& w) {
      w.i4(handle);
      w.bstr(cmd);
      w.i4(v);
    });
  }
  Reply move(const double* q, std::size_t n = 6, double t = -1) {
    return send(
        kRobotExecute,
        [&](PacketWriter& w) {
          w.i4(Rc8Sim::kRobotHandle);
          w.bstr("slvMove");
          w.r8_array(q, n);
        },
        t);
  }
  void open_to_robot() {
    EXPECT_EQ(send(kServiceStart, [](PacketWriter& w) { w.bstr(""); }).hresult, kSOk);
    const Reply c = send(kControllerConnect, [](PacketWriter& w) {
      w.bstr("");
      w.bstr("P");
      w.bstr("M");
      w.bstr("");
    });
    EXPECT_TRUE(c.has_i4);
    EXPECT_EQ(c.i4, Rc8Sim::kControllerHandle);
    const Reply r = send(kControllerGetRobot, [](PacketWriter& w) {
      w.i4(Rc8Sim::kControllerHandle);
      w.bstr("Robot");
      w.bstr("");
    });
    EXPECT_EQ(r.i4, Rc8Sim::kRobotHandle);
  }
  void open_to_slave() {
    open_to_robot();
    const std::int32_t take[2] = {0, 1};
    EXPECT_EQ(send(kRobotExecute,
                   [&](PacketWriter& w) {
                     w.i4(Rc8Sim::kRobotHandle);
                     w.bstr("TakeArm");
                     w.i4_array(take, 2);
                   })
                  .hresult,
              kSOk);
    EXPECT_EQ(exec("Motor", 1).hresult, kSOk);
    EXPECT_EQ(exec("slvRecvFormat", kRecvFormatJoints).hresult, kSOk);
    EXPECT_EQ(exec("slvChangeMode", kSlaveModeJ2).hresult, kSOk);
  }

  Rc8Sim sim;
  Rc8LogEntry last;
  double now = 0;
  std::uint16_t serial = 1;
};

/// Many missed cycles tolerated: these tests step the clock by a second at a time.
Rc8Config ptest_relaxed() {
  Rc8Config c;
  c.missed_cycles = 1000000;
  return c;
}

const double kStart[6] = {0, 0, 131.78029288008932, 0, 45.836623610465864, 0};

TEST(Rc8Sim, RefusesRequestsOutOfOrderUnknownHandlesAndUnknownFunctions) {
  Rc8 c;
  // Nothing before Service_Start.
  EXPECT_EQ(c.send(kControllerConnect,
                   [](PacketWriter& w) {
                     w.bstr("");
                     w.bstr("");
                     w.bstr("");
                     w.bstr("");
                   })
                .hresult,
            kEAccessDenied);
  c.open_to_robot();
  EXPECT_EQ(c.move(kStart).hresult, kESimNoArm);          // slvMove before TakeArm
  EXPECT_EQ(c.exec("Motor", 1).hresult, kESimNoArm);      // Motor before TakeArm
  EXPECT_EQ(c.exec("Motor", 1, 0x99).hresult, kEHandle);  // an unknown robot handle
  EXPECT_EQ(c.send(kControllerGetRobot,
                   [](PacketWriter& w) {
                     w.i4(0x12);
                     w.bstr("Robot");
                     w.bstr("");
                   })
                .hresult,
            kEHandle);
  EXPECT_EQ(c.send(99, [](PacketWriter&) {}).hresult, kENotImpl);  // an unknown function
  EXPECT_EQ(c.exec("Dance", 1).hresult, kENotImpl);                // an unknown command
  EXPECT_EQ(c.send(kRobotExecute,
                   [](PacketWriter& w) {
                     w.i4(Rc8Sim::kRobotHandle);
                     w.bstr("TakeArm");
                     w.empty();
                   })
                .hresult,
            kSOk);
  EXPECT_EQ(c.move(kStart).hresult, kESimNotSlave);  // before slave mode
  EXPECT_EQ(c.exec("slvChangeMode", kSlaveModeJ2).hresult, kESimMotorOff);
  EXPECT_EQ(c.exec("Motor", 1).hresult, kSOk);
  EXPECT_EQ(c.exec("slvChangeMode", 0x203).hresult, kEInvalidArg);  // T type: not played
  EXPECT_EQ(c.exec("slvChangeMode", kSlaveModeJ2).hresult, kSOk);
  const double seven[7] = {kStart[0], kStart[1], kStart[2], kStart[3], kStart[4], kStart[5], 0};
  EXPECT_EQ(c.move(seven, 7).hresult, kEInvalidArg);  // 7 values: not 6, 8 or 9
  EXPECT_EQ(c.move(kStart).hresult, kSOk);
  EXPECT_EQ(c.exec("Motor", 0).hresult, kEAccessDenied);  // leave slave mode first
  EXPECT_EQ(c.send(kRobotExecute,
                   [](PacketWriter& w) {
                     w.i4(Rc8Sim::kRobotHandle);
                     w.bstr("GiveArm");
                     w.empty();
                   })
                .hresult,
            kEAccessDenied);
  EXPECT_EQ(c.sim.refused_moves(), 3);
  EXPECT_EQ(c.sim.accepted_moves(), 1);
  // Not b-CAP at all: no answer, counted.
  std::uint8_t junk[8] = {1, 2, 3}, out[64];
  EXPECT_EQ(c.sim.handle(junk, sizeof junk, 0, out, sizeof out), 0u);
  EXPECT_EQ(c.sim.malformed(), 1);
}

TEST(Rc8Sim, TheBufferFillsAnswersEBufFullAndDrainsOnePointEveryCycle) {
  Rc8Config cfg;
  cfg.buffer = 3;
  Rc8 c(cfg);
  c.open_to_slave();  // at t = 0; the first cycle is at 8 ms
  double q[6];
  for (int i = 0; i < 6; ++i) q[i] = kStart[i];
  q[0] = 0.1;
  EXPECT_EQ(c.move(q).hresult, kSOk);
  q[0] = 0.2;
  EXPECT_EQ(c.move(q).hresult, kSOk);
  q[0] = 0.3;
  EXPECT_EQ(c.move(q).hresult, kSBufFull);  // taken, and now the buffer is full
  q[0] = 0.4;
  const Reply full = c.move(q);
  EXPECT_EQ(full.hresult, kEBufFull);
  EXPECT_EQ(full.kind, ReplyKind::resend);
  EXPECT_EQ(c.sim.buffered(), 3u);
  const Reply later = c.move(q, 6, 0.0081);  // one cycle later: one point taken, room for one
  EXPECT_EQ(later.hresult, kSBufFull);
  ASSERT_EQ(later.count, 8u);              // J1…J8, as DENSO's driver reads the J format
  EXPECT_DOUBLE_EQ(later.values[0], 0.1);  // the arm is at the first point
  EXPECT_EQ(later.values[6], 0.0);         // J7, J8 of a 6-axis arm
  EXPECT_EQ(later.values[7], 0.0);
  EXPECT_DOUBLE_EQ(later.values[2], kStart[2]);
  c.sim.advance(0.0081 + 4 * 0.008);
  EXPECT_DOUBLE_EQ(c.sim.joints_deg()[0], 0.4);
  EXPECT_EQ(c.sim.buffered(), 0u);
  EXPECT_EQ(c.sim.error(), 0);
}

TEST(Rc8Sim, MissedCyclesBeyondTheToleranceErrTheControllerUntilTheNextSession) {
  Rc8 c;  // 3 cycles tolerated
  c.open_to_slave();
  EXPECT_EQ(c.move(kStart, 6, 0.001).hresult, kSOk);
  c.sim.advance(0.008 * 4 + 0.0001);  // cycle 1 takes the point; cycles 2-4 find nothing
  EXPECT_EQ(c.sim.error(), 0);
  c.sim.advance(0.008 * 5 + 0.0001);  // the 4th empty cycle in a row
  EXPECT_EQ(c.sim.error(), kESimMissedCycle);
  EXPECT_EQ(c.move(kStart).hresult, kESimInError);
  EXPECT_EQ(c.exec("slvChangeMode", kSlaveModeJ2).hresult, kESimInError);
  // The shutdown is taken in error.
  EXPECT_EQ(c.exec("slvChangeMode", 0).hresult, kSOk);
  EXPECT_EQ(c.exec("Motor", 0).hresult, kSOk);
  EXPECT_EQ(c.send(kServiceStop, [](PacketWriter&) {}).hresult, kSOk);
  c.open_to_slave();  // a new session starts clean
  EXPECT_EQ(c.sim.error(), 0);
}

TEST(Rc8Sim, APointBeyondAJointLimitOrTooFastIsRefusedWithAnErrorNotClamped) {
  {
    Rc8 c;
    c.open_to_slave();
    double q[6];
    for (int i = 0; i < 6; ++i) q[i] = kStart[i];
    q[2] = 160.2;  // J3's upper limit is 160°; 28.4° from the start is also too fast, the limit is
                   // checked first
    EXPECT_EQ(c.move(q).hresult, kESimJointLimit);
    EXPECT_EQ(c.sim.error(), kESimJointLimit);
    EXPECT_DOUBLE_EQ(c.sim.joints_deg()[2], kStart[2]);  // nothing moved
    EXPECT_EQ(c.sim.buffered(), 0u);
  }
  {
    Rc8 c;
    c.open_to_slave();
    double q[6];
    for (int i = 0; i < 6; ++i) q[i] = kStart[i];
    q[0] = 57.29577951308232 * 0.008 * 0.999;  // just under 1 rad/s over one cycle: taken
    EXPECT_EQ(c.move(q).hresult, kSOk);
    q[0] += 57.29577951308232 * 0.008 * 1.01;  // 1 % over: refused
    EXPECT_EQ(c.move(q).hresult, kESimSpeedLimit);
    EXPECT_EQ(c.sim.error(), kESimSpeedLimit);
  }
}

TEST(Rc8Sim, ARetryIsAnsweredFromTheStoredReplyAndNotExecutedTwice) {
  Rc8 c;
  c.open_to_slave();
  double q[6];
  for (int i = 0; i < 6; ++i) q[i] = kStart[i];
  q[0] = 0.1;
  const std::uint16_t first = c.serial;
  EXPECT_EQ(c.move(q).hresult, kSOk);  // serial `first`, reserved `first`
  // The client heard nothing and retries: a new serial, the same reserved word.
  const Reply again = c.send(
      kRobotExecute,
      [&](PacketWriter& w) {
        w.i4(Rc8Sim::kRobotHandle);
        w.bstr("slvMove");
        w.r8_array(q, 6);
      },
      -1, first);
  EXPECT_EQ(again.hresult, kSOk);
  EXPECT_TRUE(c.last.retry);
  EXPECT_EQ(c.sim.accepted_moves(), 1);  // taken once
  EXPECT_EQ(c.sim.buffered(), 1u);
  EXPECT_EQ(c.sim.retries(), 1);
}

// ---- The forms DENSO's clients send, and the reply layouts DENSO's driver reads ----------

/// The raw reply of one Robot_Execute, decoded as a request (its arguments as views).
struct RawReply {
  std::uint8_t bytes[1024];
  Request r;
  std::int32_t hresult = 0;
};

template <class Fill>
void execute_raw(Rc8& c, const char* cmd, Fill&& param, RawReply& out) {
  std::uint8_t req[512];
  PacketWriter w(req, sizeof req);
  const std::uint16_t s = c.serial;
  c.serial = next_serial(c.serial);
  w.begin(s, s, kRobotExecute);
  w.i4(Rc8Sim::kRobotHandle);
  w.bstr(cmd);
  param(w);
  std::size_t n = 0;
  ASSERT_EQ(w.finish(&n), WireStatus::ok);
  const std::size_t m = c.sim.handle(req, n, c.now, out.bytes, sizeof out.bytes, &c.last);
  ASSERT_GT(m, 0u);
  // A reply has the request's frame with the HRESULT where the function id is.
  ASSERT_EQ(decode_request(out.bytes, m, out.r), WireStatus::ok);
  out.hresult = out.r.function;
}

TEST(Rc8Sim, MotorAndTakeArmInTheFormsDensosClientsSendThem) {
  Rc8 c;
  c.open_to_robot();
  RawReply out;
  const std::int32_t list[2] = {0, 0};
  execute_raw(
      c, "TakeArm", [&](PacketWriter& w) { w.i4_array(list, 2); }, out);  // [0, 0]
  EXPECT_EQ(out.hresult, kSOk);
  const std::int32_t on[2] = {1, 0};
  execute_raw(
      c, "Motor", [&](PacketWriter& w) { w.i4_array(on, 2); }, out);  // Python: [1, 0]
  EXPECT_EQ(out.hresult, kSOk);
  EXPECT_TRUE(c.sim.motor());
  execute_raw(
      c, "Motor",
      [&](PacketWriter& w) {  // C / C++: a VARIANT array [VT_I4 0, VT_I4 0]
        w.variant_array(2);
        w.variant_i4(0);
        w.variant_i4(0);
      },
      out);
  EXPECT_EQ(out.hresult, kSOk);
  EXPECT_FALSE(c.sim.motor());
  EXPECT_EQ(c.exec("Motor", 1).hresult, kSOk);  // a scalar, as the session sends it
  EXPECT_TRUE(c.sim.motor());
  // Refused: a state that is not 0 or 1, three values, a double.
  const std::int32_t two[2] = {2, 0};
  execute_raw(
      c, "Motor", [&](PacketWriter& w) { w.i4_array(two, 2); }, out);
  EXPECT_EQ(out.hresult, kEInvalidArg);
  const std::int32_t three[3] = {1, 0, 0};
  execute_raw(
      c, "Motor", [&](PacketWriter& w) { w.i4_array(three, 3); }, out);
  EXPECT_EQ(out.hresult, kEInvalidArg);
  const double one = 1.0;
  execute_raw(
      c, "Motor", [&](PacketWriter& w) { w.r8_array(&one, 1); }, out);
  EXPECT_EQ(out.hresult, kEInvalidArg);
}

/// P from the reply against the arm's forward kinematics, with R = Rz·Ry·Rx.
void expect_p_is_the_flange(const double* p, const double* q_deg) {
  Eigen::Matrix<double, 6, 1> q;
  for (int i = 0; i < 6; ++i) q(i) = q_deg[i] * M_PI / 180.0;
  parallax::Pose<double> f;
  ASSERT_EQ(parallax::robot::denso_vp6242<double>().forward(q, f), parallax::Status::ok);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p[i], 1000.0 * f.translation()(i), 1e-9);
  const double d = M_PI / 180.0;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(p[5] * d, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(p[4] * d, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(p[3] * d, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  EXPECT_LT((r - f.linear()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(p[6], -1.0);  // FIG: not modelled
}

TEST(Rc8Sim, SlvMoveRepliesInTheLayoutOfSlvRecvFormat) {
  const double q[6] = {0.3, 0, 131.78029288008932, 0, 45.836623610465864, 0};  // one step away
  const auto move_raw = [&](Rc8& c, RawReply& out) {
    execute_raw(
        c, "slvMove", [&](PacketWriter& w) { w.r8_array(q, 6); }, out);
    c.sim.advance(c.now + 1.0);  // the point is taken: the next reply shows it
    c.now += 1.0;
    execute_raw(
        c, "slvMove", [&](PacketWriter& w) { w.r8_array(q, 6); }, out);
  };
  const auto slave = [](Rc8& c, std::int32_t format) {
    c.open_to_robot();
    EXPECT_EQ(c.exec("TakeArm", 0).hresult, kSOk);
    EXPECT_EQ(c.exec("Motor", 1).hresult, kSOk);
    if (format >= 0) {
      EXPECT_EQ(c.exec("slvRecvFormat", format).hresult, kSOk);
    }
    EXPECT_EQ(c.exec("slvChangeMode", kSlaveModeJ2).hresult, kSOk);
  };
  RawReply out;
  double values[15];
  const auto r8 = [&](const ArgView& a, std::size_t want) {
    std::size_t n = 0;
    EXPECT_EQ(a.type, kVtR8 | kVtArray);
    EXPECT_TRUE(arg_r8_array(a, values, 15, &n));
    EXPECT_EQ(n, want);
  };
  {  // No slvRecvFormat: the controller's default, P (7 values: X Y Z RX RY RZ FIG).
    Rc8 c(ptest_relaxed());
    slave(c, -1);
    move_raw(c, out);
    ASSERT_EQ(out.r.argc, 1);
    r8(out.r.args[0], 7);
    expect_p_is_the_flange(values, q);
  }
  {  // J: J1…J8.
    Rc8 c(ptest_relaxed());
    slave(c, kRecvPoseJ);
    move_raw(c, out);
    r8(out.r.args[0], 8);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(values[i], q[i]);
    EXPECT_EQ(values[6], 0.0);
    EXPECT_EQ(values[7], 0.0);
  }
  {  // 0x0124, denso_robot_ros's: [P+J (15), mini I/O, hand I/O] as a VARIANT array.
    Rc8 c(ptest_relaxed());
    slave(c, kRecvPosePJ | kRecvMiniIo | kRecvHandIo);
    move_raw(c, out);
    ASSERT_EQ(out.r.argc, 1);
    const ArgView& a = out.r.args[0];
    ASSERT_EQ(a.type, kVtVariant | kVtArray);
    ASSERT_EQ(a.count, 3u);
    // Element 0: VT_R8 | VT_ARRAY, 15 values; then two VT_I4.
    ASSERT_GE(a.size, 6u + 15 * 8 + 2 * 10);
    EXPECT_EQ(wire::get_uint<std::uint16_t>(a.data), kVtR8 | kVtArray);
    EXPECT_EQ(wire::get_uint<std::uint32_t>(a.data + 2), 15u);
    double pj[15];
    for (int i = 0; i < 15; ++i) pj[i] = wire::get_f64(a.data + 6 + 8 * i);
    expect_p_is_the_flange(pj, q);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(pj[7 + i], q[i]);
    const std::uint8_t* e = a.data + 6 + 15 * 8;
    EXPECT_EQ(wire::get_uint<std::uint16_t>(e), kVtI4);
    EXPECT_EQ(wire::get_uint<std::uint16_t>(e + 10), kVtI4);
    EXPECT_EQ(a.size, 6u + 15 * 8 + 2 * 10);
  }
  {  // Time first, then the pose, then the 8 currents (DENSO's order).
    Rc8 c(ptest_relaxed());
    slave(c, kRecvPoseJ | kRecvTime | kRecvCurrent);
    move_raw(c, out);
    const ArgView& a = out.r.args[0];
    ASSERT_EQ(a.count, 3u);
    EXPECT_EQ(wire::get_uint<std::uint16_t>(a.data), kVtI4);
    EXPECT_EQ(wire::get_i32(a.data + 6), static_cast<std::int32_t>(std::floor(c.now * 1000)));
    EXPECT_EQ(wire::get_uint<std::uint16_t>(a.data + 10), kVtR8 | kVtArray);
    EXPECT_EQ(wire::get_uint<std::uint32_t>(a.data + 12), 8u);
    EXPECT_EQ(wire::get_uint<std::uint16_t>(a.data + 16 + 64), kVtR8 | kVtArray);
    EXPECT_EQ(wire::get_uint<std::uint32_t>(a.data + 18 + 64), 8u);
  }
  {  // Not modelled: T, T+J, user I/O; a bad time format. Refused, the format unchanged.
    Rc8 c(ptest_relaxed());
    c.open_to_robot();
    EXPECT_EQ(c.exec("TakeArm", 0).hresult, kSOk);
    EXPECT_EQ(c.exec("slvRecvFormat", kRecvPoseT).hresult, kEInvalidArg);
    EXPECT_EQ(c.exec("slvRecvFormat", kRecvPoseTJ).hresult, kEInvalidArg);
    EXPECT_EQ(c.exec("slvRecvFormat", kRecvPoseJ | kRecvUserIo).hresult, kEInvalidArg);
    EXPECT_EQ(c.exec("slvRecvFormat", 0).hresult, kEInvalidArg);
    const std::int32_t with_time[2] = {kRecvPoseJ, 1};  // µs time stamps: accepted
    execute_raw(
        c, "slvRecvFormat", [&](PacketWriter& w) { w.i4_array(with_time, 2); }, out);
    EXPECT_EQ(out.hresult, kSOk);
    const std::int32_t bad_time[2] = {kRecvPoseJ, 7};
    execute_raw(
        c, "slvRecvFormat", [&](PacketWriter& w) { w.i4_array(bad_time, 2); }, out);
    EXPECT_EQ(out.hresult, kEInvalidArg);
  }
}

}  // namespace
