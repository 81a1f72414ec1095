// The stereo frames a program sent or took, as CSV: the capture time [ns] less an origin the
// caller gives, then per point left u, v, right u, v [px] and the two valid flags
// (parallax_vision --log-sent, parallax_servo_node --log-features).
#pragma once
#include <cstdint>
#include <cstdio>
#include <parallax/io/framed.hpp>
#include <stdexcept>
#include <string>

namespace lab {

class FeatureCsv {
 public:
  /// No file for an empty `path`; `option` names the program's option in an error, `time`
  /// the first column.
  FeatureCsv(const std::string& path, const char* option, const char* time) {
    if (path.empty()) return;
    f_ = std::fopen(path.c_str(), "w");
    if (f_ == nullptr) throw std::runtime_error(std::string(option) + ": cannot write " + path);
    std::fprintf(f_, "%s", time);
    for (int i = 0; i < 4; ++i)
      std::fprintf(f_, ",lu%d,lv%d,ru%d,rv%d,lvalid%d,rvalid%d", i, i, i, i, i, i);
    std::fprintf(f_, "\n");
  }
  ~FeatureCsv() {
    if (f_ != nullptr) std::fclose(f_);
  }
  FeatureCsv(const FeatureCsv&) = delete;
  FeatureCsv& operator=(const FeatureCsv&) = delete;
  /// One row: `m`, its capture time less `origin_ns`.
  void write(const parallax::io::framed::StereoPixels& m, std::int64_t origin_ns) noexcept {
    if (f_ == nullptr) return;
    std::fprintf(f_, "%lld",
                 static_cast<long long>(static_cast<std::int64_t>(m.capture_ns) - origin_ns));
    for (std::size_t i = 0; i < 4; ++i)
      std::fprintf(f_, ",%.6f,%.6f,%.6f,%.6f,%d,%d", m.px[i][0], m.px[i][1], m.px[i][2], m.px[i][3],
                   m.left_valid[i] ? 1 : 0, m.right_valid[i] ? 1 : 0);
    std::fprintf(f_, "\n");
  }

 private:
  std::FILE* f_ = nullptr;
};

}  // namespace lab
