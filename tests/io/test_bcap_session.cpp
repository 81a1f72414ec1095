// The b-CAP session: the request bytes of every session function against bytes
// written by hand from DENSO's layout (bcap.hpp's file comment; function ids and arguments
// from DENSO's bcap_client.c), the UDP retry rule, and the whole session against the
// simulated RC8 — with its faults: an E_BUF_FULL burst, an error HRESULT, a controller that
// freezes or dies.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "io/bcap_fixture.hpp"
#include "parallax/io/bcap_session.hpp"
#include "parallax/io/rt_loop.hpp"

namespace {

using namespace parallax::io;
using namespace parallax::io::bcap;
using parallax::sim::function_name;
using parallax::sim::Rc8Config;
using parallax::sim::Rc8LogEntry;
using parallax::sim::Rc8Sim;
using parallax::sim::serve_one;
using Bytes = std::vector<std::uint8_t>;

template <class Fill>
Bytes packet(std::uint16_t serial, std::uint16_t reserved, std::int32_t function, Fill fill) {
  Bytes b(512);
  PacketWriter w(b.data(), b.size());
  w.begin(serial, reserved, function);
  fill(w);
  std::size_t n = 0;
  EXPECT_EQ(w.finish(&n), WireStatus::ok);
  b.resize(n);
  return b;
}

/// UTF-16LE of an ASCII string (the test's own, two lines: the layout is what is checked).
Bytes utf16(const char* s) {
  Bytes b;
  for (; *s; ++s) {
    b.push_back(static_cast<std::uint8_t>(*s));
    b.push_back(0);
  }
  return b;
}
void append(Bytes& a, const Bytes& b) { a.insert(a.end(), b.begin(), b.end()); }

TEST(BcapSession, ServiceStartAndStopMatchHandWrittenBytes) {
  const Bytes start = packet(1, 1, kServiceStart, [](PacketWriter& w) { w.bstr(""); });
  const Bytes want_start = {0x01, 0x1E, 0x00, 0x00, 0x00,  // SOH, length 30
                            0x01, 0x00, 0x01, 0x00,        // serial 1, reserved 1 (UDP)
                            0x01, 0x00, 0x00, 0x00,        // function 1: Service_Start
                            0x01, 0x00,                    // 1 argument
                            0x0A, 0x00, 0x00, 0x00, 0x08, 0x00, 0x01, 0x00, 0x00, 0x00,  // BSTR
                            0x00, 0x00, 0x00, 0x00,  // 0 bytes: ""
                            0x04};
  EXPECT_EQ(start, want_start);
  const Bytes stop = packet(0x0102, 0x0102, kServiceStop, [](PacketWriter&) {});
  const Bytes want_stop = {0x01, 0x10, 0x00, 0x00, 0x00, 0x02, 0x01,
                           0x02, 0x01, 0x02, 0x00, 0x00, 0x00,  // function 2: Service_Stop
                           0x00, 0x00, 0x04};                   // no argument
  EXPECT_EQ(stop, want_stop);
}

TEST(BcapSession, ControllerConnectGetRobotReleaseDisconnectMatchHandWrittenBytes) {
  const Bytes connect = packet(2, 2, kControllerConnect, [](PacketWriter& w) {
    w.bstr("");
    w.bstr("CaoProv.DENSO.VRC");
    w.bstr("localhost");
    w.bstr("");
  });
  Bytes want = {0x01, 0x00, 0x00, 0x00, 0x00, 0x02, 0x00, 0x02, 0x00, 0x03, 0x00, 0x00, 0x00, 0x04,
                0x00,  // 4 arguments
                0x0A, 0x00, 0x00, 0x00, 0x08, 0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                0x2C, 0x00, 0x00, 0x00, 0x08, 0x00, 0x01, 0x00, 0x00, 0x00, 0x22, 0x00, 0x00, 0x00};
  append(want, utf16("CaoProv.DENSO.VRC"));  // 17 characters: 34 bytes; length 6 + 4 + 34 = 44
  append(want,
         {0x1C, 0x00, 0x00, 0x00, 0x08, 0x00, 0x01, 0x00, 0x00, 0x00, 0x12, 0x00, 0x00, 0x00});
  append(want, utf16("localhost"));  // 9 characters: 18 bytes; length 28
  append(want, {0x0A, 0x00, 0x00, 0x00, 0x08, 0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                0x04});
  want[1] = static_cast<std::uint8_t>(want.size());
  ASSERT_EQ(want.size(), 15u + 14 + 48 + 32 + 14 + 1);
  EXPECT_EQ(connect, want);

  const Bytes get_robot = packet(3, 3, kControllerGetRobot, [](PacketWriter& w) {
    w.i4(0x11);
    w.bstr("Robot");
    w.bstr("");
  });
  Bytes want_robot = {0x01, 0x00, 0x00, 0x00, 0x00, 0x03, 0x00, 0x03, 0x00, 0x07, 0x00,
                      0x00, 0x00, 0x03, 0x00,  // function 7, 3 arguments
                      0x0A, 0x00, 0x00, 0x00, 0x03, 0x00, 0x01, 0x00, 0x00, 0x00, 0x11,
                      0x00, 0x00, 0x00, 0x14, 0x00, 0x00, 0x00, 0x08, 0x00, 0x01, 0x00,
                      0x00, 0x00, 0x0A, 0x00, 0x00, 0x00, 'R',  0,    'o',  0,    'b',
                      0,    'o',  0,    't',  0,    0x0A, 0x00, 0x00, 0x00, 0x08, 0x00,
                      0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x04};
  want_robot[1] = static_cast<std::uint8_t>(want_robot.size());
  EXPECT_EQ(get_robot, want_robot);

  const Bytes release = packet(4, 4, kRobotRelease, [](PacketWriter& w) { w.i4(0x21); });
  const Bytes want_release = {0x01, 0x1E, 0x00, 0x00, 0x00, 0x04, 0x00, 0x04,
                              0x00, 0x54, 0x00, 0x00, 0x00, 0x01, 0x00,  // function 84, 1 argument
                              0x0A, 0x00, 0x00, 0x00, 0x03, 0x00, 0x01, 0x00,
                              0x00, 0x00, 0x21, 0x00, 0x00, 0x00, 0x04};
  EXPECT_EQ(release, want_release);
  const Bytes disconnect = packet(5, 5, kControllerDisconnect, [](PacketWriter& w) { w.i4(0x11); });
  Bytes want_disconnect = want_release;
  want_disconnect[5] = want_disconnect[7] = 0x05;
  want_disconnect[9] = 0x04;  // function 4
  want_disconnect[25] = 0x11;
  EXPECT_EQ(disconnect, want_disconnect);
}

TEST(BcapSession, RobotExecuteCommandsMatchHandWrittenBytes) {
  const std::int32_t take[2] = {0, 1};
  const Bytes take_arm = packet(6, 6, kRobotExecute, [&](PacketWriter& w) {
    w.i4(0x21);
    w.bstr("TakeArm");
    w.i4_array(take, 2);
  });
  Bytes want = {0x01, 0x00, 0x00, 0x00, 0x00, 0x06, 0x00, 0x06, 0x00, 0x40, 0x00, 0x00, 0x00, 0x03,
                0x00,  // function 64, 3 arguments
                0x0A, 0x00, 0x00, 0x00, 0x03, 0x00, 0x01, 0x00, 0x00, 0x00, 0x21, 0x00, 0x00, 0x00,
                0x18, 0x00, 0x00, 0x00, 0x08, 0x00, 0x01, 0x00, 0x00, 0x00, 0x0E, 0x00, 0x00, 0x00,
                'T', 0, 'a', 0, 'k', 0, 'e', 0, 'A', 0, 'r', 0, 'm', 0,
                // VT_I4 | VT_ARRAY (0x2003), 2 elements: arm group 0, keep 1
                0x0E, 0x00, 0x00, 0x00, 0x03, 0x20, 0x02, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                0x01, 0x00, 0x00, 0x00, 0x04};
  want[1] = static_cast<std::uint8_t>(want.size());
  EXPECT_EQ(take_arm, want);

  const Bytes mode = packet(7, 7, kRobotExecute, [](PacketWriter& w) {
    w.i4(0x21);
    w.bstr("slvChangeMode");
    w.i4(0x202);
  });
  Bytes want_mode = {0x01, 0x00, 0x00, 0x00, 0x00, 0x07, 0x00, 0x07, 0x00, 0x40, 0x00,
                     0x00, 0x00, 0x03, 0x00, 0x0A, 0x00, 0x00, 0x00, 0x03, 0x00, 0x01,
                     0x00, 0x00, 0x00, 0x21, 0x00, 0x00, 0x00, 0x24, 0x00, 0x00, 0x00,
                     0x08, 0x00, 0x01, 0x00, 0x00, 0x00, 0x1A, 0x00, 0x00, 0x00};
  append(want_mode, utf16("slvChangeMode"));  // 13 characters: 26 bytes; length 36
  append(want_mode, {0x0A, 0x00, 0x00, 0x00, 0x03, 0x00, 0x01, 0x00, 0x00, 0x00, 0x02, 0x02, 0x00,
                     0x00, 0x04});  // 0x202: slave mode 2, J type
  want_mode[1] = static_cast<std::uint8_t>(want_mode.size());
  EXPECT_EQ(mode, want_mode);

  const Bytes give = packet(8, 8, kRobotExecute, [](PacketWriter& w) {
    w.i4(0x21);
    w.bstr("GiveArm");
    w.empty();
  });
  Bytes want_give = {0x01, 0x00, 0x00, 0x00, 0x00, 0x08, 0x00, 0x08, 0x00, 0x40, 0x00, 0x00,
                     0x00, 0x03, 0x00, 0x0A, 0x00, 0x00, 0x00, 0x03, 0x00, 0x01, 0x00, 0x00,
                     0x00, 0x21, 0x00, 0x00, 0x00, 0x18, 0x00, 0x00, 0x00, 0x08, 0x00, 0x01,
                     0x00, 0x00, 0x00, 0x0E, 0x00, 0x00, 0x00, 'G',  0,    'i',  0,    'v',
                     0,    'e',  0,    'A',  0,    'r',  0,    'm',  0,    0x06, 0x00, 0x00,
                     0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00,  // VT_EMPTY
                     0x04};
  want_give[1] = static_cast<std::uint8_t>(want_give.size());
  EXPECT_EQ(give, want_give);

  // slvMove through the writer is the bare slvMove but for its reserved word.
  const double q[6] = {0, 0, 90, 0, 90, 0};
  Bytes mv = packet(1, 1, kRobotExecute, [&](PacketWriter& w) {
    w.i4(0);
    w.bstr("slvMove");
    w.r8_array(q, 6);
  });
  Bytes bare = slv_move_packet(1, 0, q, 6);
  bare[7] = 0x01;
  EXPECT_EQ(mv, bare);
}

TEST(BcapSession, AWriterRefusesWhatDoesNotFitOrIsNotFinite) {
  std::uint8_t small[20];
  PacketWriter w(small, sizeof small);
  w.begin(1, 1, kServiceStart);
  w.bstr("a long option string");
  std::size_t n = 99;
  EXPECT_EQ(w.finish(&n), WireStatus::buffer_too_small);
  EXPECT_EQ(n, 0u);
  std::uint8_t buf[256];
  PacketWriter v(buf, sizeof buf);
  const double bad[6] = {0, 0, NAN, 0, 0, 0};
  v.begin(1, 1, kRobotExecute);
  v.r8_array(bad, 6);
  EXPECT_EQ(v.finish(&n), WireStatus::non_finite);
  v.begin(0, 0, kRobotExecute);
  EXPECT_EQ(v.finish(&n), WireStatus::bad_value);  // serial 0
}

TEST(BcapSession, RetriesKeepTheFirstSerialInTheReservedWordAndTakeNewSerials) {
  UdpSocket silent = UdpSocket::bind("127.0.0.1", 0);
  Client client(UdpSocket::connect("127.0.0.1", silent.local_port()), {20, 3});
  const auto t0 = std::chrono::steady_clock::now();
  const CallResult r = client.call(kServiceStop, [](PacketWriter&) noexcept {});
  const double waited_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.io, IoStatus::timeout);
  EXPECT_EQ(r.attempts, 3);
  EXPECT_GE(waited_ms, 3 * 20.0);  // each attempt waited its whole timeout
  EXPECT_LT(waited_ms, 3 * 20.0 + 500.0);
  std::uint8_t buf[64];
  for (std::uint16_t k = 1; k <= 3; ++k) {
    std::size_t n = 0;
    ASSERT_EQ(silent.receive(buf, sizeof buf, &n, 100), IoStatus::ok);
    Request req;
    ASSERT_EQ(decode_request(buf, n, req), WireStatus::ok);
    EXPECT_EQ(req.serial, k);
    EXPECT_EQ(req.reserved, 1);  // the first attempt's serial, kept on every retry
  }
  const CallResult r2 = client.call(kServiceStop, [](PacketWriter&) noexcept {});
  std::size_t n = 0;
  ASSERT_EQ(silent.receive(buf, sizeof buf, &n, 100), IoStatus::ok);
  Request req;
  ASSERT_EQ(decode_request(buf, n, req), WireStatus::ok);
  EXPECT_EQ(req.serial, 4);  // a new request: the next serial, and its own reserved word
  EXPECT_EQ(req.reserved, 4);
  EXPECT_EQ(r2.io, IoStatus::timeout);
  EXPECT_THROW(Client(UdpSocket::connect("127.0.0.1", silent.local_port()), {20, 8}),
               std::invalid_argument);
  EXPECT_THROW(Client(UdpSocket::connect("127.0.0.1", silent.local_port()), {20, 0}),
               std::invalid_argument);
}

std::vector<std::string> expected_open() {
  return {"Service_Start", "Controller_Connect", "Controller_GetRobot", "TakeArm", "Motor",
          "CurJnt",        "slvRecvFormat",      "slvChangeMode"};
}
std::vector<std::string> expected_close() {
  return {"slvChangeMode",         "Motor",       "GiveArm", "Robot_Release",
          "Controller_Disconnect", "Service_Stop"};
}

/// Streams `n` points from where the controller says the arm is, 0.1° a step on joint 1.
int stream(Session& s, int n, std::vector<MoveResult>* out = nullptr) {
  double q[kMaxJoints] = {};
  for (std::size_t i = 0; i < s.start_joint_count(); ++i) q[i] = s.start_joints_deg()[i];
  int accepted = 0;
  for (int k = 0; k < n && s.streaming(); ++k) {
    q[0] += 0.1;
    const MoveResult m = s.move(q);
    if (out) out->push_back(m);
    if (m.kind == MoveResult::Kind::accepted) ++accepted;
    std::this_thread::sleep_for(std::chrono::milliseconds(8));
  }
  return accepted;
}

TEST(BcapSession, AWholeSessionOpensStreamsWithRepliesAndClosesInOrder) {
  ptest_bcap::SimThread rc8;
  Client client(UdpSocket::connect("127.0.0.1", rc8.port()), {200, 3});
  std::vector<MoveResult> moves;
  {
    Session s(client);
    ASSERT_TRUE(s.open({})) << to_string(s.report().failed_step);
    EXPECT_EQ(s.robot_handle(), Rc8Sim::kRobotHandle);
    ASSERT_EQ(s.start_joint_count(), 6u);
    EXPECT_NEAR(s.start_joints_deg()[2], 131.78029288008932, 1e-12);
    EXPECT_EQ(stream(s, 50, &moves), 50);
    s.close();
    EXPECT_FALSE(s.streaming());
    EXPECT_EQ(s.report().shutdown_failures, 0);
    EXPECT_EQ(s.report().failed_step, Step::none);
  }
  // Every reply carried the joints: the arm follows the stream a few cycles behind.
  ASSERT_EQ(moves.size(), 50u);
  EXPECT_EQ(moves.back().count, 8u);  // J1…J8 (DENSO's J layout; J7, J8 zero)
  EXPECT_GT(moves.back().joints_deg[0], 3.0);
  EXPECT_LE(moves.back().joints_deg[0], 5.0 + 1e-9);
  std::vector<std::string> want = expected_open();
  for (int k = 0; k < 50; ++k) want.push_back("slvMove");
  for (const auto& c : expected_close()) want.push_back(c);
  EXPECT_EQ(rc8.calls(), want);
  rc8.with_sim([](const Rc8Sim& sim) {
    EXPECT_FALSE(sim.service());
    EXPECT_EQ(sim.error(), 0);
    EXPECT_EQ(sim.accepted_moves(), 50);
    return 0;
  });
}

TEST(BcapSession, AWholeSessionOverTcpIsTheSameSessionWithReservedZero) {
  ptest_bcap::SimThread rc8(ptest_bcap::relaxed(), Transport::tcp);
  Client client(TcpStream::connect("127.0.0.1", rc8.port()), {200, 3});
  EXPECT_EQ(client.transport(), Transport::tcp);
  EXPECT_EQ(client.config().attempts, 1);  // the stream does not lose a request
  {
    Session s(client);
    ASSERT_TRUE(s.open({})) << to_string(s.report().failed_step);
    EXPECT_EQ(stream(s, 50), 50);
    s.close();
    EXPECT_EQ(s.report().shutdown_failures, 0);
  }
  std::vector<std::string> want = expected_open();
  for (int k = 0; k < 50; ++k) want.push_back("slvMove");
  for (const auto& c : expected_close()) want.push_back(c);
  EXPECT_EQ(rc8.calls(), want);
  std::uint16_t serial = 1;
  for (const Rc8LogEntry& e : rc8.log()) {
    EXPECT_EQ(e.reserved, 0);  // TCP: DENSO's Python client sends 0
    EXPECT_EQ(e.serial, serial);
    serial = next_serial(serial);
    EXPECT_FALSE(e.retry);
  }
  EXPECT_EQ(client.stats().retries, 0);
}

TEST(BcapSession, OverTcpABrokenConnectionFailsTheCallAtOnceAndEveryCallAfterIt) {
  auto rc8 = std::make_unique<ptest_bcap::SimThread>(ptest_bcap::relaxed(), Transport::tcp);
  Client client(TcpStream::connect("127.0.0.1", rc8->port()), {500, 3});
  const CallResult ok = client.call(kServiceStart, [](PacketWriter& w) noexcept { w.bstr(""); });
  EXPECT_TRUE(ok.ok());
  rc8.reset();  // the controller goes away: its end of the connection closes
  const auto t0 = std::chrono::steady_clock::now();
  const CallResult gone = client.call(kServiceStop, [](PacketWriter&) noexcept {});
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(gone.io, IoStatus::error);
  EXPECT_LT(ms, 400.0);  // the closed connection is seen, not a 500 ms timeout waited out
  EXPECT_FALSE(client.stream().is_open());
  EXPECT_EQ(client.call(kServiceStop, [](PacketWriter&) noexcept {}).io, IoStatus::error);
}

TEST(BcapSession, OverTcpAStreamThatIsNotBcapIsClosedAndTheNextClientIsServed) {
  ptest_bcap::SimThread rc8(ptest_bcap::relaxed(), Transport::tcp);
  {
    TcpStream junk = TcpStream::connect("127.0.0.1", rc8.port());
    const std::uint8_t garbage[16] = {'G', 'E', 'T', ' ', '/', ' ', 'H', 'T', 'T', 'P'};
    ASSERT_EQ(junk.send_all(garbage, sizeof garbage, 100), IoStatus::ok);
    std::uint8_t b[1];
    EXPECT_EQ(junk.receive_exact(b, 1, 1000), IoStatus::error);  // the simulator hung up
  }
  for (int i = 0; i < 200 && rc8.closed_connections() < 1; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(rc8.closed_connections(), 1);
  Client client(TcpStream::connect("127.0.0.1", rc8.port()), {200, 1});
  EXPECT_TRUE(client.call(kServiceStart, [](PacketWriter& w) noexcept { w.bstr(""); }).ok());
}

TEST(BcapSession, AnEBufFullBurstIsAnsweredWithTheSamePointAgain) {
  Rc8Config c = ptest_bcap::relaxed();
  c.buf_full_after = 10;
  c.buf_full_count = 5;
  ptest_bcap::SimThread rc8(c);
  Client client(UdpSocket::connect("127.0.0.1", rc8.port()), {200, 3});
  Session s(client);
  ASSERT_TRUE(s.open({}));
  std::vector<MoveResult> moves;
  EXPECT_EQ(stream(s, 20, &moves), 20);
  EXPECT_EQ(moves[10].resends, 5);  // the 11th point: five times E_BUF_FULL, then taken
  EXPECT_EQ(s.report().buf_full, 5);
  s.close();
  // The simulator saw the same point six times and took it once.
  const auto log = rc8.log();
  int buf_full = 0;
  for (const auto& e : log) buf_full += e.hresult == kEBufFull;
  EXPECT_EQ(buf_full, 5);
  rc8.with_sim([](const Rc8Sim& sim) {
    EXPECT_EQ(sim.accepted_moves(), 20);
    return 0;
  });
}

TEST(BcapSession, AnErrorHresultStopsTheStreamNamesItAndShutsDownInOrder) {
  Rc8Config c = ptest_bcap::relaxed();
  c.error_after = 15;
  ptest_bcap::SimThread rc8(c);
  Client client(UdpSocket::connect("127.0.0.1", rc8.port()), {200, 3});
  Session s(client);
  ASSERT_TRUE(s.open({}));
  std::vector<MoveResult> moves;
  EXPECT_EQ(stream(s, 40, &moves), 15);
  EXPECT_FALSE(s.streaming());
  ASSERT_EQ(moves.size(), 16u);  // the 16th failed and the stream stopped
  EXPECT_EQ(moves.back().kind, MoveResult::Kind::failed);
  EXPECT_EQ(s.report().failed_step, Step::stream);
  EXPECT_EQ(s.report().failed.hresult, kESimInjected);
  char text[64];
  EXPECT_STREQ(describe_hresult(s.report().failed.hresult, text, sizeof text),
               "E_SIM_INJECTED (0xA0000107)");
  std::vector<std::string> want = expected_open();
  for (int k = 0; k < 16; ++k) want.push_back("slvMove");
  for (const auto& x : expected_close()) want.push_back(x);
  EXPECT_EQ(rc8.calls(), want);
  EXPECT_EQ(s.report().shutdown_failures, 0);  // a controller in error still takes the shutdown
}

TEST(BcapSession, AFrozenControllerTimesOutWithinTheBoundAndTheStreamStops) {
  ptest_bcap::SimThread rc8;
  Client client(UdpSocket::connect("127.0.0.1", rc8.port()), {50, 2});
  Session s(client);
  ASSERT_TRUE(s.open({}));
  EXPECT_EQ(stream(s, 5), 5);
  rc8.freeze();
  double q[kMaxJoints] = {};
  for (std::size_t i = 0; i < 6; ++i) q[i] = s.start_joints_deg()[i];
  q[0] += 0.5;  // where the stream left it
  const auto t0 = std::chrono::steady_clock::now();
  const MoveResult m = s.move(q);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(m.kind, MoveResult::Kind::failed);
  EXPECT_EQ(m.call.io, IoStatus::timeout);
  EXPECT_EQ(m.call.attempts, 2);
  EXPECT_FALSE(s.streaming());
  // The move waited 2 × 50 ms; then the shutdown tried its six requests, 2 × 50 ms each.
  EXPECT_GE(ms, 100.0 + 6 * 100.0);
  EXPECT_LT(ms, 100.0 + 6 * 100.0 + 1000.0);
  EXPECT_EQ(s.report().shutdown_failures, 6);
  std::printf(
      "frozen controller: move failed after %.0f ms (timeout 2 x 50 ms, then 6 shutdown "
      "requests timed out)\n",
      ms);
}

TEST(BcapSession, NoControllerFailsAtServiceStartAndOpensNothing) {
  ptest_bcap::SimThread rc8;
  const std::uint16_t port = rc8.port();
  rc8.stop();  // killed: nothing reads the port
  Client client(UdpSocket::connect("127.0.0.1", port), {30, 2});
  Session s(client);
  EXPECT_FALSE(s.open({}));
  EXPECT_EQ(s.report().failed_step, Step::service_start);
  EXPECT_EQ(s.report().failed.io, IoStatus::timeout);
  EXPECT_EQ(s.report().shutdown_failures, 0);  // nothing was open, nothing to close
}

TEST(BcapSession, ARefusedStepClosesWhatWasOpened) {
  ptest_bcap::SimThread rc8;
  Client client(UdpSocket::connect("127.0.0.1", rc8.port()), {200, 3});
  Session s(client);
  SessionConfig c;
  c.slave_mode = 0x201;  // P type: the simulator plays J type only
  EXPECT_FALSE(s.open(c));
  EXPECT_EQ(s.report().failed_step, Step::slave_mode);
  EXPECT_EQ(s.report().failed.hresult, kEInvalidArg);
  std::vector<std::string> want = expected_open();
  want.insert(want.end(),
              {"Motor", "GiveArm", "Robot_Release", "Controller_Disconnect", "Service_Stop"});
  EXPECT_EQ(rc8.calls(), want);
}

// The real-time loop: a period that is not positive is refused; the deadlines are absolute
// (a cycle held up does not push the ones after it: the missed ones are counted as overruns and
// skipped), and the lateness statistics cover every cycle that ran.
TEST(PeriodicLoop, RefusesABadPeriodKeepsAbsoluteDeadlinesAndCountsOverruns) {
  EXPECT_THROW(PeriodicLoop(0), std::invalid_argument);
  EXPECT_THROW(PeriodicLoop(-5), std::invalid_argument);
  PeriodicLoop loop(2'000'000);  // 2 ms
  loop.start();
  const std::int64_t first = loop.wait();
  const std::int64_t due0 = loop.deadline_ns();
  EXPECT_GE(first, due0);
  std::this_thread::sleep_for(std::chrono::milliseconds(9));  // 4 deadlines missed
  (void)loop.wait();
  EXPECT_GE(loop.overruns(), 3);
  const std::int64_t due = loop.deadline_ns();
  EXPECT_EQ((due - due0) % 2'000'000, 0);  // still on the grid of the first deadline
  const JitterStats j = loop.stats();
  EXPECT_EQ(j.cycles, 2);
  EXPECT_GE(j.max_us, 7000.0);  // the held-up cycle woke > 7 ms late
  EXPECT_GE(j.p99_us, j.p50_us);
}

}  // namespace
