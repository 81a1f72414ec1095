// Writes one valid packet of each kind into DIR/{raw,framed,bcap}/ as libFuzzer seeds.
#include <sys/stat.h>

#include <cstdio>
#include <parallax/io/bcap.hpp>
#include <parallax/io/framed.hpp>
#include <parallax/io/raw_doubles.hpp>
#include <string>

namespace {
bool write(const std::string& path, const std::uint8_t* p, std::size_t n) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(p, 1, n, f) == n;
  return std::fclose(f) == 0 && ok;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace parallax::io;
  if (argc != 2) return std::fprintf(stderr, "usage: fuzz_seeds DIR\n"), 2;
  const std::string dir = argv[1];
  for (const char* sub : {"", "/raw", "/framed", "/bcap"}) mkdir((dir + sub).c_str(), 0755);
  std::uint8_t b[framed::kMaxPacketSize + 1];
  std::size_t n = 0;
  const double q[9] = {0.1, -0.2, 2.3, 0.0, 0.8, 0.0, 0, 0, 0};
  b[0] = 5;  // N = 6, little-endian (see fuzz_raw_doubles)
  bool ok = raw::encode(q, 6, b + 1, sizeof b - 1, &n) == WireStatus::ok &&
            write(dir + "/raw/six", b, n + 1);
  framed::JointCommand j;
  ok = ok && framed::encode(j, b, sizeof b, &n) == WireStatus::ok &&
       write(dir + "/framed/joints", b, n);
  framed::StereoPixels f;
  f.left_valid[0] = f.right_valid[1] = true;
  ok = ok && framed::encode(f, b, sizeof b, &n) == WireStatus::ok &&
       write(dir + "/framed/features", b, n);
  ok = ok && bcap::encode_slv_move(1, 0, q, 8, b, sizeof b, &n) == WireStatus::ok &&
       write(dir + "/bcap/slvmove8", b, n);
  ok = ok && bcap::encode_reply(2, 0x900, q, 6, b, sizeof b, &n) == WireStatus::ok &&
       write(dir + "/bcap/reply", b, n);
  return ok ? 0 : 1;
}
