// The cyclic part of the b-CAP session allocates nothing: Session::move against the
// simulated RC8 (over loopback, in a thread of this test), with every reply read, an E_BUF_FULL
// burst resent, and the simulator's own handling of each request. The session is opened, and
// the simulator thread started, before the count begins.
#include <parallax/io/bcap_session.hpp>
#include <parallax/io/rt_loop.hpp>
#include <parallax/sim/rc8_sim.hpp>
#include <type_traits>
#include <utility>

#include "allocation/counter.hpp"
#include "io/bcap_fixture.hpp"

namespace {

using namespace parallax::io;
using namespace parallax::io::bcap;
using parallax::sim::function_name;
using parallax::sim::Rc8Config;
using parallax::sim::Rc8LogEntry;
using parallax::sim::Rc8Sim;
using parallax::sim::serve_one;

static_assert(noexcept(std::declval<Session&>().move(nullptr)), "Session::move is noexcept");
static_assert(noexcept(std::declval<Session&>().close()), "Session::close is noexcept");
static_assert(noexcept(std::declval<Rc8Sim&>().handle(nullptr, 0, 0.0, nullptr, 0)),
              "Rc8Sim::handle is noexcept");

/// `n` slvMove through an open session, one every 8 ms: the allocations counted and the
/// points accepted.
std::pair<long, long> stream_counting(Session& s, int n) {
  double q[kMaxJoints] = {};
  for (std::size_t i = 0; i < 6; ++i) q[i] = s.start_joints_deg()[i];
  long accepted = 0;
  const long allocs = ptest_alloc::allocations_in([&] {
    for (int k = 0; k < n; ++k) {
      q[0] += 0.05;
      accepted += s.move(q).kind == MoveResult::Kind::accepted;
      timespec ts{0, 8'000'000};
      nanosleep(&ts, nullptr);
    }
  });
  return {allocs, accepted};
}

TEST(NoAllocationBcap, SessionMoveWithRepliesAndAnEBufFullBurst) {
  Rc8Config c = ptest_bcap::relaxed();
  c.buf_full_after = 20;
  c.buf_full_count = 4;
  ptest_bcap::SimThread rc8(c);
  Client client(UdpSocket::connect("127.0.0.1", rc8.port()), {200, 3});
  Session s(client);
  ASSERT_TRUE(s.open({}));
  EXPECT_EQ(stream_counting(s, 60), std::make_pair(0L, 60L));  // no allocation, all taken
  EXPECT_EQ(s.report().buf_full, 4);
  s.close();
  EXPECT_EQ(s.report().shutdown_failures, 0);
}

TEST(NoAllocationBcap, SessionMoveOverTcp) {
  ptest_bcap::SimThread rc8(ptest_bcap::relaxed(), Transport::tcp);
  Client client(TcpStream::connect("127.0.0.1", rc8.port()), {200, 1});
  Session s(client);
  ASSERT_TRUE(s.open({}));
  EXPECT_EQ(stream_counting(s, 40), std::make_pair(0L, 40L));
  s.close();
  EXPECT_EQ(s.report().shutdown_failures, 0);
}

// The real-time loop's wait allocates nothing: its lateness buffer is sized at construction.
TEST(NoAllocationBcap, PeriodicLoopWait) {
  static_assert(noexcept(std::declval<PeriodicLoop&>().wait()), "PeriodicLoop::wait is noexcept");
  PeriodicLoop loop(1'000'000, 100);
  loop.start();
  std::int64_t last = 0;
  const long allocs = ptest_alloc::allocations_in([&] {
    for (int k = 0; k < 200; ++k) last = loop.wait();  // past the 100 kept samples too
  });
  EXPECT_EQ(allocs, 0);
  EXPECT_EQ(loop.cycles(), 200);
  EXPECT_GT(last, 0);
}

}  // namespace
