// The UDP socket on loopback: delivery in order, IPv4 and IPv6, poll timeouts,
// truncated datagrams, and setup errors that name the address and the errno text.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "parallax/io/framed.hpp"
#include "parallax/io/udp_socket.hpp"

namespace {

using namespace parallax::io;

void expect_in_order_delivery(const std::string& host) {
  UdpSocket rx = UdpSocket::bind(host, 0);
  ASSERT_NE(rx.local_port(), 0);
  UdpSocket tx = UdpSocket::connect(host, rx.local_port());
  std::uint8_t out[framed::kMaxPacketSize], in[framed::kMaxPacketSize];
  for (std::uint32_t k = 1; k <= 2000; ++k) {
    framed::JointCommand c;
    c.sequence = k;
    c.q[0] = 0.001 * k;
    std::size_t n = 0;
    ASSERT_EQ(framed::encode(c, out, sizeof out, &n), WireStatus::ok);
    ASSERT_EQ(tx.send(out, n, 100), IoStatus::ok) << "errno " << tx.last_errno();
    std::size_t got = 0;
    Endpoint from;
    ASSERT_EQ(rx.receive(in, sizeof in, &got, 1000, &from), IoStatus::ok) << k;
    framed::JointCommand d;
    ASSERT_EQ(framed::decode(in, got, d), WireStatus::ok);
    ASSERT_EQ(d.sequence, k);
    ASSERT_EQ(d.q[0], 0.001 * k);
    ASSERT_EQ(from.family(), host.find(':') == std::string::npos ? AF_INET : AF_INET6);
  }
}

TEST(UdpSocket, LoopbackIpv4DeliversEveryPacketInOrder) { expect_in_order_delivery("127.0.0.1"); }

TEST(UdpSocket, LoopbackIpv6DeliversEveryPacketInOrder) {
  try {
    UdpSocket probe = UdpSocket::bind("::1", 0);
  } catch (const std::runtime_error& e) {
    GTEST_SKIP() << "no IPv6 loopback on this machine: " << e.what();
  }
  expect_in_order_delivery("::1");
}

TEST(UdpSocket, ReceiveTimesOutAfterItsTimeout) {
  UdpSocket rx = UdpSocket::bind("127.0.0.1", 0);
  std::uint8_t b[64];
  std::size_t n = 99;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(rx.receive(b, sizeof b, &n, 50), IoStatus::timeout);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(n, 0u);
  // poll may wake a little early on a coarse clock, never much; the upper bound only says it
  // did not hang (a loaded CI machine can be slow to reschedule).
  EXPECT_GE(ms, 45.0);
  EXPECT_LT(ms, 2000.0);
  EXPECT_EQ(rx.receive(b, sizeof b, &n, 0), IoStatus::timeout);  // 0: do not wait
}

TEST(UdpSocket, ADatagramLargerThanTheBufferIsReportedTruncated) {
  UdpSocket rx = UdpSocket::bind("127.0.0.1", 0);
  UdpSocket tx = UdpSocket::connect("127.0.0.1", rx.local_port());
  std::uint8_t big[100] = {};
  ASSERT_EQ(tx.send(big, sizeof big), IoStatus::ok);
  std::uint8_t small[50];
  std::size_t n = 0;
  EXPECT_EQ(rx.receive(small, sizeof small, &n, 1000), IoStatus::truncated);
  EXPECT_EQ(rx.receive(small, sizeof small, &n, 0), IoStatus::timeout);  // it was consumed
}

TEST(UdpSocket, SetupErrorsNameTheAddressAndTheReason) {
  try {
    (void)UdpSocket::bind("192.0.2.1", 0);  // TEST-NET-1: not an address of this machine
    FAIL() << "bound to an address that is not local";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("192.0.2.1:0"), std::string::npos) << m;
    EXPECT_NE(m.find("bind"), std::string::npos) << m;
    EXPECT_NE(m.find("assign"), std::string::npos) << m;  // EADDRNOTAVAIL's strerror text
  }
  try {
    (void)UdpSocket::connect("not a host name", 5000);
    FAIL() << "resolved a name with spaces";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a host name:5000"), std::string::npos) << e.what();
  }
}

}  // namespace
