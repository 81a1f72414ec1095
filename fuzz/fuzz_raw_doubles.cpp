// libFuzzer target: the raw-doubles decoder. The first byte chooses N (1…16) and the byte
// order; a packet that decodes must re-encode to the same bytes.
#include <cstring>
#include <parallax/io/raw_doubles.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace parallax::io;
  if (size < 1) return 0;
  const std::size_t n = 1 + (data[0] & 0x0F);
  const ByteOrder order = (data[0] & 0x10) ? ByteOrder::big : ByteOrder::little;
  double values[16];
  if (raw::decode(data + 1, size - 1, values, n, order) != WireStatus::ok) return 0;
  std::uint8_t again[8 * 16];
  std::size_t written = 0;
  if (raw::encode(values, n, again, sizeof again, &written, order) != WireStatus::ok ||
      written != size - 1 || std::memcmp(again, data + 1, written) != 0)
    __builtin_trap();
  return 0;
}
