// libFuzzer target: the b-CAP decoders (slvMove request and controller reply). A request that
// decodes must re-encode to the same bytes; a reply's values must be finite.
#include <parallax/io/bcap.hpp>

#include <cmath>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace parallax::io;
  bcap::SlvMove m;
  if (bcap::decode_slv_move(data, size, m) == WireStatus::ok) {
    std::uint8_t again[bcap::slv_move_size(bcap::kMaxJoints)];
    std::size_t written = 0;
    if (bcap::encode_slv_move(m.serial, m.robot_handle, m.joints_deg, m.count, again, sizeof again,
                              &written) != WireStatus::ok ||
        written != size || std::memcmp(again, data, size) != 0)
      __builtin_trap();
  }
  bcap::Reply r;
  if (bcap::decode_reply(data, size, r) == WireStatus::ok) {
    if (r.count > bcap::kMaxArrayInReply) __builtin_trap();
    for (std::size_t i = 0; i < r.count; ++i)
      if (!std::isfinite(r.values[i])) __builtin_trap();
  }
  return 0;
}
