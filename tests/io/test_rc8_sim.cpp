// The simulated RC8 driven request by request, with its clock in the test's hands:
// the session state machine, refusals, the slave-mode buffer and cycle, the joint limits and
// speed, and the UDP retry rule.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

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
  ASSERT_EQ(later.count, 6u);
  EXPECT_DOUBLE_EQ(later.values[0], 0.1);  // the arm is at the first point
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

}  // namespace
