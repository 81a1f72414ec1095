// libFuzzer target: the b-CAP decoders (slvMove request and controller reply). A request that
// decodes must re-encode to the same bytes; a reply's values must be finite. Any
// request decoder and the simulated RC8 take the same bytes; its reply, if any, must decode.
#include <cmath>
#include <cstring>
#include <parallax/io/bcap.hpp>
#include <parallax/sim/rc8_sim.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace parallax::io;
  bcap::SlvMove m;
  if (bcap::decode_slv_move(data, size, m) == WireStatus::ok) {
    std::uint8_t again[bcap::slv_move_size(bcap::kMaxJoints)];
    std::size_t written = 0;
    if (bcap::encode_slv_move(m.serial, m.robot_handle, m.joints_deg, m.count, again, sizeof again,
                              &written, m.reserved) != WireStatus::ok ||
        written != size || std::memcmp(again, data, size) != 0)
      __builtin_trap();
  }
  bcap::Reply r;
  if (bcap::decode_reply(data, size, r) == WireStatus::ok) {
    if (r.count > bcap::kMaxArrayInReply) __builtin_trap();
    for (std::size_t i = 0; i < r.count; ++i)
      if (!std::isfinite(r.values[i])) __builtin_trap();
  }
  bcap::Request q;
  if (bcap::decode_request(data, size, q) == WireStatus::ok && q.argc > bcap::kMaxArgs)
    __builtin_trap();
  // The simulator (its state carried from input to input, so that the fuzzer can walk the
  // session into slave mode) must answer with a valid reply or not at all, and keep its
  // joints finite.
  static parallax::sim::Rc8Sim sim;
  std::uint8_t out[1024];
  const std::size_t n = sim.handle(data, size, 0.001, out, sizeof out);
  if (n > 0) {
    bcap::Reply a;
    if (bcap::decode_reply(out, n, a) != WireStatus::ok) __builtin_trap();
  }
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(sim.joints_deg()[i])) __builtin_trap();
  return 0;
}
