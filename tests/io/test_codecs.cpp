// The wire codecs: raw doubles, Parallax's framed format, DENSO b-CAP slvMove.
// Expected bytes are written by hand from the layouts in the headers' documentation, not
// produced by the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "parallax/io/bcap.hpp"
#include "parallax/io/framed.hpp"
#include "parallax/io/raw_doubles.hpp"

namespace {

using namespace parallax::io;
using Bytes = std::vector<std::uint8_t>;

/// A random finite double from random bits: every exponent, subnormals, ±0.
double random_finite(std::mt19937_64& rng) {
  for (;;) {
    const std::uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    if (std::isfinite(d)) return d;
  }
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(Crc32, MatchesTheStandardCheckValue) {
  const char* s = "123456789";  // CRC-32/ISO-HDLC check value, from the CRC catalogue
  EXPECT_EQ(wire::crc32(reinterpret_cast<const std::uint8_t*>(s), 9), 0xCBF43926u);
  EXPECT_EQ(wire::crc32(nullptr, 0), 0u);
}

// ---------------------------------------------------------------- raw doubles

TEST(RawDoubles, KnownBytesInBothOrders) {
  const double v[2] = {1.0, -2.5};  // 0x3FF0000000000000, 0xC004000000000000
  std::uint8_t b[16];
  std::size_t n = 0;
  ASSERT_EQ(raw::encode(v, 2, b, sizeof b, &n), WireStatus::ok);
  const Bytes le = {0, 0, 0, 0, 0, 0, 0xF0, 0x3F, 0, 0, 0, 0, 0, 0, 0x04, 0xC0};
  EXPECT_EQ(Bytes(b, b + n), le);
  ASSERT_EQ(raw::encode(v, 2, b, sizeof b, &n, ByteOrder::big), WireStatus::ok);
  const Bytes be = {0x3F, 0xF0, 0, 0, 0, 0, 0, 0, 0xC0, 0x04, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(Bytes(b, b + n), be);
}

TEST(RawDoubles, RoundTripOfAMillionRandomPackets) {
  std::mt19937_64 rng(1);
  std::uint8_t b[8 * 16];
  double in[16], out[16];
  for (int k = 0; k < 1000000; ++k) {
    const std::size_t n = 1 + rng() % 16;
    const ByteOrder o = (rng() & 1) ? ByteOrder::big : ByteOrder::little;
    for (std::size_t i = 0; i < n; ++i) in[i] = random_finite(rng);
    std::size_t size = 0;
    ASSERT_EQ(raw::encode(in, n, b, sizeof b, &size, o), WireStatus::ok);
    ASSERT_EQ(size, 8 * n);
    ASSERT_EQ(raw::decode(b, size, out, n, o), WireStatus::ok);
    for (std::size_t i = 0; i < n; ++i) ASSERT_TRUE(same_bits(in[i], out[i]));
  }
}

TEST(RawDoubles, MalformedPacketsAreRejectedWithTheirStatus) {
  const double v[6] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  std::uint8_t b[64];
  std::size_t n = 0;
  ASSERT_EQ(raw::encode(v, 6, b, sizeof b, &n), WireStatus::ok);
  double out[6] = {7, 7, 7, 7, 7, 7};
  EXPECT_EQ(raw::decode(b, n - 1, out, 6), WireStatus::truncated);
  EXPECT_EQ(raw::decode(b, n + 8, out, 6), WireStatus::extended);
  EXPECT_EQ(raw::decode(b, n, out, 0), WireStatus::bad_count);
  wire::put_f64(b + 16, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(raw::decode(b, n, out, 6), WireStatus::non_finite);
  wire::put_f64(b + 16, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(raw::decode(b, n, out, 6), WireStatus::non_finite);
  for (double d : out) EXPECT_EQ(d, 7);  // nothing written on a rejection
  const double bad[2] = {1.0, std::nan("")};
  EXPECT_EQ(raw::encode(bad, 2, b, sizeof b, &n), WireStatus::non_finite);
  EXPECT_EQ(raw::encode(v, 6, b, 47, &n), WireStatus::buffer_too_small);
}

// ---------------------------------------------------------------- framed

TEST(Framed, KnownBytesOfAJointCommand) {
  framed::JointCommand m;
  m.sequence = 0x01020304;
  m.timestamp_ns = 0x1122334455667788ull;
  m.count = 1;
  m.q[0] = 1.0;
  std::uint8_t b[framed::kMaxPacketSize];
  std::size_t n = 0;
  ASSERT_EQ(framed::encode(m, b, sizeof b, &n), WireStatus::ok);
  Bytes want = {0x50, 0x4C, 0x41, 0x58,                           // "PLAX"
                0x01, 0x01, 0x00, 0x00,                           // version 1, type 1, reserved
                0x04, 0x03, 0x02, 0x01,                           // sequence
                0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11,   // timestamp
                0x01, 0x00, 0x00, 0x00,                           // count
                0,    0,    0,    0,    0,    0,    0xF0, 0x3F};  // 1.0
  ASSERT_EQ(n, want.size() + 4);
  const std::uint32_t crc = wire::crc32(want.data(), want.size());
  for (int i = 0; i < 4; ++i) want.push_back(static_cast<std::uint8_t>(crc >> (8 * i)));
  EXPECT_EQ(Bytes(b, b + n), want);
}

TEST(Framed, RoundTripOfAMillionRandomPackets) {
  std::mt19937_64 rng(2);
  std::uint8_t b[framed::kMaxPacketSize];
  for (int k = 0; k < 1000000; ++k) {
    std::size_t n = 0;
    if (k % 2 == 0) {
      framed::JointCommand in, out;
      in.sequence = static_cast<std::uint32_t>(rng());
      in.timestamp_ns = rng();
      in.count = 1 + static_cast<std::uint32_t>(rng() % framed::kMaxJoints);
      for (std::uint32_t i = 0; i < in.count; ++i) in.q[i] = random_finite(rng);
      ASSERT_EQ(framed::encode(in, b, sizeof b, &n), WireStatus::ok);
      ASSERT_EQ(n, framed::packet_size(framed::Type::joint_command, in.count));
      framed::Type t;
      ASSERT_TRUE(framed::peek_type(b, n, &t));
      ASSERT_EQ(t, framed::Type::joint_command);
      ASSERT_EQ(framed::decode(b, n, out), WireStatus::ok);
      ASSERT_EQ(out.sequence, in.sequence);
      ASSERT_EQ(out.timestamp_ns, in.timestamp_ns);
      ASSERT_EQ(out.count, in.count);
      for (std::uint32_t i = 0; i < in.count; ++i) ASSERT_TRUE(same_bits(in.q[i], out.q[i]));
    } else {
      framed::StereoPixels in, out;
      in.sequence = static_cast<std::uint32_t>(rng());
      in.timestamp_ns = rng();
      in.capture_ns = rng();
      in.count = 1 + static_cast<std::uint32_t>(rng() % framed::kMaxPoints);
      for (std::uint32_t i = 0; i < in.count; ++i) {
        for (double& d : in.px[i]) d = random_finite(rng);
        in.left_valid[i] = rng() & 1;
        in.right_valid[i] = rng() & 1;
      }
      ASSERT_EQ(framed::encode(in, b, sizeof b, &n), WireStatus::ok);
      ASSERT_EQ(framed::decode(b, n, out), WireStatus::ok);
      ASSERT_EQ(out.sequence, in.sequence);
      ASSERT_EQ(out.timestamp_ns, in.timestamp_ns);
      ASSERT_EQ(out.capture_ns, in.capture_ns);
      ASSERT_EQ(out.count, in.count);
      for (std::uint32_t i = 0; i < in.count; ++i) {
        ASSERT_EQ(out.left_valid[i], in.left_valid[i]);
        ASSERT_EQ(out.right_valid[i], in.right_valid[i]);
        for (int c = 0; c < 4; ++c) ASSERT_TRUE(same_bits(in.px[i][c], out.px[i][c]));
      }
    }
  }
}

/// Re-seals a modified framed packet with a correct CRC, so the check after CRC is reached.
void reseal(Bytes& b) {
  const std::uint32_t crc = wire::crc32(b.data(), b.size() - 4);
  for (int i = 0; i < 4; ++i) b[b.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
}

TEST(Framed, MalformedPacketsAreRejectedWithTheirStatus) {
  framed::StereoPixels m;
  m.count = 4;
  for (std::uint32_t i = 0; i < 4; ++i) {
    m.px[i] = {100.0 + i, 200.0, 90.0 + i, 200.0};
    m.left_valid[i] = m.right_valid[i] = true;
  }
  std::uint8_t buf[framed::kMaxPacketSize];
  std::size_t n = 0;
  ASSERT_EQ(framed::encode(m, buf, sizeof buf, &n), WireStatus::ok);
  const Bytes good(buf, buf + n);
  framed::StereoPixels out;
  auto decode = [&](const Bytes& b) { return framed::decode(b.data(), b.size(), out); };
  ASSERT_EQ(decode(good), WireStatus::ok);

  Bytes b = good;
  b.pop_back();
  EXPECT_EQ(decode(b), WireStatus::truncated);
  EXPECT_EQ(framed::decode(good.data(), 10, out), WireStatus::truncated);
  b = good;
  b.push_back(0);
  EXPECT_EQ(decode(b), WireStatus::extended);
  b = good;
  b[0] ^= 0xFF;
  EXPECT_EQ(decode(b), WireStatus::bad_magic);
  b = good;
  b[4] = 2;
  EXPECT_EQ(decode(b), WireStatus::bad_version);
  b = good;
  b[5] = 1;  // a joint command where features were expected
  EXPECT_EQ(decode(b), WireStatus::bad_type);
  b = good;
  b[6] = 1;
  EXPECT_EQ(decode(b), WireStatus::bad_value);
  b = good;
  b[20] = 33;  // count 33 > kMaxPoints
  EXPECT_EQ(decode(b), WireStatus::bad_count);
  b = good;
  b[20] = 0;
  EXPECT_EQ(decode(b), WireStatus::bad_count);
  b = good;
  b[20] = 3;  // a smaller count than the bytes hold
  EXPECT_EQ(decode(b), WireStatus::extended);
  b = good;
  b[40] ^= 0x01;  // one payload bit
  EXPECT_EQ(decode(b), WireStatus::bad_crc);
  b = good;
  b[32] = 4;  // point 0's validity byte with an unknown bit, re-sealed
  reseal(b);
  EXPECT_EQ(decode(b), WireStatus::bad_value);
  b = good;
  wire::put_f64(b.data() + 24 + 8 + 8 + 8, std::numeric_limits<double>::quiet_NaN());
  reseal(b);
  EXPECT_EQ(decode(b), WireStatus::non_finite);
  EXPECT_EQ(out.count, 4u);  // the last good decode is what `out` holds
  EXPECT_EQ(out.px[0][0], 100.0);

  // A joint command: NaN refused at encoding and at decoding.
  framed::JointCommand j;
  j.count = 6;
  j.q[3] = std::nan("");
  EXPECT_EQ(framed::encode(j, buf, sizeof buf, &n), WireStatus::non_finite);
  j.q[3] = 0.5;
  ASSERT_EQ(framed::encode(j, buf, sizeof buf, &n), WireStatus::ok);
  Bytes jb(buf, buf + n);
  wire::put_f64(jb.data() + 24 + 8 * 3, std::numeric_limits<double>::infinity());
  reseal(jb);
  framed::JointCommand jo;
  EXPECT_EQ(framed::decode(jb.data(), jb.size(), jo), WireStatus::non_finite);
  j.count = 17;
  EXPECT_EQ(framed::encode(j, buf, sizeof buf, &n), WireStatus::bad_count);
}

// ---------------------------------------------------------------- b-CAP

/// Little-endian bytes of a double, written out (not via the codec's helpers).
Bytes le_double(std::uint64_t bits) {
  Bytes b;
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
  return b;
}

void append(Bytes& a, const Bytes& b) { a.insert(a.end(), b.begin(), b.end()); }

TEST(Bcap, SlvMoveSixJointsMatchesHandWrittenBytes) {
  const double q[6] = {0, 0, 90, 0, 90, 0};  // degrees; 90.0 = 0x4056800000000000
  const Bytes got = bcap::slv_move_packet(1, 0, q, 6);
  Bytes want = {0x01,                    // SOH
                0x74, 0x00, 0x00, 0x00,  // total length 116
                0x01, 0x00,              // serial 1
                0x00, 0x00,              // reserved
                0x40, 0x00, 0x00, 0x00,  // function id 64, Robot_Execute
                0x03, 0x00,              // 3 arguments
                // handle: length 10, VT_I4, 1 element, 0
                0x0A, 0x00, 0x00, 0x00, 0x03, 0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                // "slvMove": length 24, VT_BSTR, 1 element, 14 bytes, UTF-16LE
                0x18, 0x00, 0x00, 0x00, 0x08, 0x00, 0x01, 0x00, 0x00, 0x00, 0x0E, 0x00, 0x00, 0x00,
                's', 0, 'l', 0, 'v', 0, 'M', 0, 'o', 0, 'v', 0, 'e', 0,
                // joints: length 54, VT_R8|VT_ARRAY, 6 elements
                0x36, 0x00, 0x00, 0x00, 0x05, 0x20, 0x06, 0x00, 0x00, 0x00};
  for (std::uint64_t bits :
       {0x0ull, 0x0ull, 0x4056800000000000ull, 0x0ull, 0x4056800000000000ull, 0x0ull})
    append(want, le_double(bits));
  want.push_back(0x04);  // EOT
  ASSERT_EQ(want.size(), 116u);
  EXPECT_EQ(got, want);
}

TEST(Bcap, SlvMoveEightJointsMatchesHandWrittenBytes) {
  const double q[8] = {1, -1, 0.5, 0, 0, 0, 0, 0};  // 1.0, -1.0, 0.5 as 0x3FF0…, 0xBFF0…, 0x3FE0…
  const Bytes got = bcap::slv_move_packet(0xFFFF, 0x12345678, q, 8);
  Bytes
      want = {0x01, 0x84, 0x00, 0x00, 0x00,  // SOH, length 132
              0xFF, 0xFF, 0x00, 0x00,        // serial 65535, reserved
              0x40, 0x00, 0x00, 0x00, 0x03, 0x00, 0x0A, 0x00, 0x00, 0x00, 0x03, 0x00,
              0x01, 0x00, 0x00, 0x00, 0x78, 0x56, 0x34, 0x12, 0x18, 0x00, 0x00, 0x00,
              0x08, 0x00, 0x01, 0x00, 0x00, 0x00, 0x0E, 0x00, 0x00, 0x00, 0x73, 0x00,
              0x6C, 0x00, 0x76, 0x00, 0x4D, 0x00, 0x6F, 0x00, 0x76, 0x00, 0x65, 0x00,
              0x46, 0x00, 0x00, 0x00, 0x05, 0x20, 0x08, 0x00, 0x00, 0x00};  // length 70, 8 elements
  for (std::uint64_t bits : {0x3FF0000000000000ull, 0xBFF0000000000000ull, 0x3FE0000000000000ull,
                             0x0ull, 0x0ull, 0x0ull, 0x0ull, 0x0ull})
    append(want, le_double(bits));
  want.push_back(0x04);
  ASSERT_EQ(want.size(), 132u);
  EXPECT_EQ(got, want);
}

TEST(Bcap, SerialWrapsFrom65535To1AndNeverIsZero) {
  EXPECT_EQ(bcap::next_serial(1), 2);
  EXPECT_EQ(bcap::next_serial(65534), 65535);
  EXPECT_EQ(bcap::next_serial(65535), 1);
  std::uint16_t s = 1;
  for (int i = 0; i < 200000; ++i) {
    s = bcap::next_serial(s);
    ASSERT_NE(s, 0);
  }
  const double q[6] = {};
  EXPECT_TRUE(bcap::slv_move_packet(0, 0, q, 6).empty());  // serial 0 is not a b-CAP serial
}

TEST(Bcap, RepliesDecodeToTheirMeaning) {
  bcap::Reply r;
  // S_OK, serial 5, no argument: 16 bytes.
  const Bytes ok = {0x01, 0x10, 0x00, 0x00, 0x00, 0x05, 0x00, 0x00,
                    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x04};
  ASSERT_EQ(bcap::decode_reply(ok.data(), ok.size(), r), WireStatus::ok);
  EXPECT_EQ(r.serial, 5);
  EXPECT_EQ(r.hresult, 0);
  EXPECT_EQ(r.kind, bcap::ReplyKind::done);
  EXPECT_EQ(r.count, 0u);
  // E_BUF_FULL 0x83201483: resend the same point.
  const Bytes full = {0x01, 0x10, 0x00, 0x00, 0x00, 0x06, 0x00, 0x00,
                      0x00, 0x83, 0x14, 0x20, 0x83, 0x00, 0x00, 0x04};
  ASSERT_EQ(bcap::decode_reply(full.data(), full.size(), r), WireStatus::ok);
  EXPECT_EQ(r.hresult, static_cast<std::int32_t>(0x83201483u));
  EXPECT_EQ(r.kind, bcap::ReplyKind::resend);
  // 0x900 still executing, with the current position as an R8 array of 2: 42 bytes.
  Bytes exec = {0x01, 0x2A, 0x00, 0x00, 0x00, 0x07, 0x00, 0x00, 0x00, 0x00, 0x09, 0x00, 0x00,
                0x01, 0x00, 0x16, 0x00, 0x00, 0x00, 0x05, 0x20, 0x02, 0x00, 0x00, 0x00};
  append(exec, le_double(0x3FF0000000000000ull));  // 1.0
  append(exec, le_double(0x4000000000000000ull));  // 2.0
  exec.push_back(0x04);
  ASSERT_EQ(exec.size(), 42u);
  ASSERT_EQ(bcap::decode_reply(exec.data(), exec.size(), r), WireStatus::ok);
  EXPECT_EQ(r.serial, 7);
  EXPECT_EQ(r.kind, bcap::ReplyKind::executing);
  ASSERT_EQ(r.count, 2u);
  EXPECT_EQ(r.values[0], 1.0);
  EXPECT_EQ(r.values[1], 2.0);
  // Another failure code (E_FAIL 0x80004005).
  Bytes fail = ok;
  fail[9] = 0x05;
  fail[10] = 0x40;
  fail[11] = 0x00;
  fail[12] = 0x80;
  ASSERT_EQ(bcap::decode_reply(fail.data(), fail.size(), r), WireStatus::ok);
  EXPECT_EQ(r.kind, bcap::ReplyKind::error);
  // Malformed replies.
  Bytes b = exec;
  b.back() = 0x05;
  EXPECT_EQ(bcap::decode_reply(b.data(), b.size(), r), WireStatus::bad_terminator);
  b = exec;
  b[1] = 0x29;  // length one short of the bytes
  EXPECT_EQ(bcap::decode_reply(b.data(), b.size(), r), WireStatus::extended);
  b = exec;
  b[15] = 0x20;  // argument length beyond the packet
  EXPECT_EQ(bcap::decode_reply(b.data(), b.size(), r), WireStatus::bad_length);
  b = exec;
  for (int i = 0; i < 8; ++i) b[25 + i] = le_double(0x7FF8000000000000ull)[i];  // NaN
  EXPECT_EQ(bcap::decode_reply(b.data(), b.size(), r), WireStatus::non_finite);
}

TEST(Bcap, RoundTripOfAMillionRandomPackets) {
  std::mt19937_64 rng(3);
  std::uint8_t b[bcap::slv_move_size(9)];
  std::uint16_t serial = 1;
  const std::size_t counts[3] = {6, 8, 9};
  for (int k = 0; k < 1000000; ++k) {
    double q[9];
    const std::size_t n = counts[rng() % 3];
    for (std::size_t i = 0; i < n; ++i) q[i] = random_finite(rng);
    const auto handle = static_cast<std::int32_t>(rng());
    std::size_t size = 0;
    ASSERT_EQ(bcap::encode_slv_move(serial, handle, q, n, b, sizeof b, &size), WireStatus::ok);
    ASSERT_EQ(size, 68 + 8 * n);
    bcap::SlvMove m;
    ASSERT_EQ(bcap::decode_slv_move(b, size, m), WireStatus::ok);
    ASSERT_EQ(m.serial, serial);
    ASSERT_EQ(m.robot_handle, handle);
    ASSERT_EQ(m.count, n);
    for (std::size_t i = 0; i < n; ++i) ASSERT_TRUE(same_bits(q[i], m.joints_deg[i]));
    serial = bcap::next_serial(serial);
    if (k % 10 == 0) {  // replies too
      std::uint8_t rb[15 + 10 + 8 * 9 + 1];
      const auto hr = static_cast<std::int32_t>(rng());
      const std::size_t rn = rng() % 10;
      ASSERT_EQ(bcap::encode_reply(serial, hr, q, std::min(rn, n), rb, sizeof rb, &size),
                WireStatus::ok);
      bcap::Reply r;
      ASSERT_EQ(bcap::decode_reply(rb, size, r), WireStatus::ok);
      ASSERT_EQ(r.hresult, hr);
      ASSERT_EQ(r.count, std::min(rn, n));
    }
  }
}

TEST(Bcap, MalformedRequestsAreRejectedWithTheirStatus) {
  const double q[6] = {10, 20, 30, 40, 50, 60};
  const Bytes good = bcap::slv_move_packet(9, 1, q, 6);
  bcap::SlvMove m;
  auto decode = [&](const Bytes& b) { return bcap::decode_slv_move(b.data(), b.size(), m); };
  ASSERT_EQ(decode(good), WireStatus::ok);
  Bytes b = good;
  b.pop_back();
  EXPECT_EQ(decode(b), WireStatus::truncated);  // the length field says one byte more
  b = good;
  b.push_back(0x04);
  EXPECT_EQ(decode(b), WireStatus::extended);
  b = good;
  b[0] = 0x02;
  EXPECT_EQ(decode(b), WireStatus::bad_magic);
  b = good;
  b.back() = 0x03;
  EXPECT_EQ(decode(b), WireStatus::bad_terminator);
  b = good;
  b[5] = 0;
  b[6] = 0;  // serial 0
  EXPECT_EQ(decode(b), WireStatus::bad_value);
  b = good;
  b[9] = 65;  // another function id
  EXPECT_EQ(decode(b), WireStatus::bad_type);
  b = good;
  b[13] = 2;  // 2 arguments
  EXPECT_EQ(decode(b), WireStatus::bad_count);
  b = good;
  b[19] = 0x02;  // handle as VT_I2
  EXPECT_EQ(decode(b), WireStatus::bad_type);
  b = good;
  b[43] = 'X';  // "slvMove" → "Xlv..."
  EXPECT_EQ(decode(b), WireStatus::bad_value);
  b = good;
  b[63] = 7;  // joint count 7 (and the length would disagree too; count is checked first)
  EXPECT_EQ(decode(b), WireStatus::bad_count);
  b = good;
  for (int i = 0; i < 8; ++i)
    b[67 + 8 + i] = le_double(0x7FF0000000000000ull)[i];  // joint 1 = +inf
  EXPECT_EQ(decode(b), WireStatus::non_finite);
  EXPECT_EQ(m.joints_deg[1], 20.0);  // unchanged since the last good decode
  const double nan6[6] = {0, 0, std::nan(""), 0, 0, 0};
  EXPECT_TRUE(bcap::slv_move_packet(1, 0, nan6, 6).empty());
  EXPECT_TRUE(bcap::slv_move_packet(1, 0, q, 7).empty());
}

}  // namespace

namespace {
// Over UDP the reserved word carries the first attempt's serial; a decoder reports
// it and an encoder writes it back, so a relay or a fuzzer round trip keeps the bytes.
TEST(Bcap, TheReservedWordIsReportedAndWrittenBack) {
  const double q[6] = {1, 2, 3, 4, 5, 6};
  std::uint8_t b[bcap::slv_move_size(6)];
  std::size_t n = 0;
  ASSERT_EQ(bcap::encode_slv_move(7, 1, q, 6, b, sizeof b, &n, 5), WireStatus::ok);
  EXPECT_EQ(b[7], 5);  // reserved, little-endian, at offset 7
  EXPECT_EQ(b[8], 0);
  bcap::SlvMove m;
  ASSERT_EQ(bcap::decode_slv_move(b, n, m), WireStatus::ok);
  EXPECT_EQ(m.serial, 7);
  EXPECT_EQ(m.reserved, 5);
  std::uint8_t again[sizeof b];
  std::size_t k = 0;
  ASSERT_EQ(bcap::encode_slv_move(m.serial, m.robot_handle, m.joints_deg, m.count, again,
                                  sizeof again, &k, m.reserved),
            WireStatus::ok);
  EXPECT_EQ(std::memcmp(again, b, n), 0);
}
}  // namespace
