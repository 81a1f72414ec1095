// Classic CDR (XCDR1, little endian) written by hand from the OMG rules, for the tests: the
// expected bytes of a ROS 2 message are built field by field from its .msg file with these,
// independently of idlc's IDL and code, and a subscriber that knows only the .msg decodes
// with `CdrIn`. Rules (CORBA 3.4 part 2 §9.3, DDS-XTypes 1.3 §7.4.3.4 for XCDR1): a 4-byte
// encapsulation header {0x00, 0x01 (CDR_LE), 0x00, 0x00}; each primitive aligned to its own
// size (at most 8) from the first byte after the header; a string is a uint32 length that
// counts the terminating NUL, the bytes and the NUL; a sequence is a uint32 element count and
// the elements; a fixed array is its elements; a nested message is its fields in order.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace cdr {

class Out {
 public:
  Out() : bytes_{0x00, 0x01, 0x00, 0x00} {}
  Out& u8(std::uint8_t v) { return raw(&v, 1); }
  Out& boolean(bool v) { return u8(v ? 1 : 0); }
  Out& u32(std::uint32_t v) { return raw(&v, 4); }
  Out& i32(std::int32_t v) { return raw(&v, 4); }
  Out& f64(double v) { return raw(&v, 8); }
  Out& string(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));
    for (char c : s) bytes_.push_back(static_cast<std::uint8_t>(c));
    bytes_.push_back(0);
    return *this;
  }
  Out& f64_seq(const std::vector<double>& v) {
    u32(static_cast<std::uint32_t>(v.size()));
    for (double x : v) f64(x);
    return *this;
  }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  Out& raw(const void* p, std::size_t n) {
    while ((bytes_.size() - 4) % n != 0) bytes_.push_back(0);
    const auto* b = static_cast<const std::uint8_t*>(p);
    bytes_.insert(bytes_.end(), b, b + n);
    return *this;
  }
  std::vector<std::uint8_t> bytes_;
};

/// Reads what `Out` writes; throws std::runtime_error on a short buffer or a bad header.
class In {
 public:
  In(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {
    if (n < 4 || p[0] != 0x00 || p[1] != 0x01)
      throw std::runtime_error("not a CDR_LE (XCDR1 little endian) encapsulation");
    at_ = 4;
  }
  std::uint8_t u8() {
    std::uint8_t v;
    raw(&v, 1);
    return v;
  }
  bool boolean() { return u8() != 0; }
  std::uint32_t u32() {
    std::uint32_t v;
    raw(&v, 4);
    return v;
  }
  std::int32_t i32() {
    std::int32_t v;
    raw(&v, 4);
    return v;
  }
  double f64() {
    double v;
    raw(&v, 8);
    return v;
  }
  std::string string() {
    const std::uint32_t len = u32();
    if (len == 0 || at_ + len > n_ || p_[at_ + len - 1] != 0)
      throw std::runtime_error("bad CDR string");
    std::string s(reinterpret_cast<const char*>(p_ + at_), len - 1);
    at_ += len;
    return s;
  }
  std::vector<double> f64_seq() {
    const std::uint32_t len = u32();
    if (len > (n_ - at_) / 8) throw std::runtime_error("CDR sequence longer than the buffer");
    std::vector<double> v(len);
    for (auto& x : v) x = f64();
    return v;
  }
  /// `n` octets (an array of uint8 / char: no alignment).
  std::vector<std::uint8_t> octets(std::size_t n) {
    if (at_ + n > n_) throw std::runtime_error("CDR buffer too short");
    std::vector<std::uint8_t> v(p_ + at_, p_ + at_ + n);
    at_ += n;
    return v;
  }
  std::size_t offset() const { return at_; }
  std::size_t size() const { return n_; }

 private:
  void raw(void* v, std::size_t n) {
    while ((at_ - 4) % n != 0) ++at_;
    if (at_ + n > n_) throw std::runtime_error("CDR buffer too short");
    std::memcpy(v, p_ + at_, n);
    at_ += n;
  }
  const std::uint8_t* p_;
  std::size_t n_, at_;
};

}  // namespace cdr
