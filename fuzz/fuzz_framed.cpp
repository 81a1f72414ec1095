// libFuzzer target: the framed decoder, both message types. A packet that decodes must
// re-encode to the same bytes (the format is canonical).
#include <cstring>
#include <parallax/io/framed.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace parallax::io;
  std::uint8_t again[framed::kMaxPacketSize];
  std::size_t written = 0;
  framed::JointCommand j;
  if (framed::decode(data, size, j) == WireStatus::ok) {
    if (framed::encode(j, again, sizeof again, &written) != WireStatus::ok || written != size ||
        std::memcmp(again, data, size) != 0)
      __builtin_trap();
  }
  framed::StereoPixels f;
  if (framed::decode(data, size, f) == WireStatus::ok) {
    if (framed::encode(f, again, sizeof again, &written) != WireStatus::ok || written != size ||
        std::memcmp(again, data, size) != 0)
      __builtin_trap();
  }
  framed::Type t;
  (void)framed::peek_type(data, size, &t);
  return 0;
}
