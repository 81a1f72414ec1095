// Helpers of the ROS 2 tests: the serialised bytes DDS produces for a sample, taken from a
// reader as the CDR it holds (`dds_takecdr`), and a wait for discovery.
#pragma once

#include <dds/ddsi/ddsi_serdata.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <parallax/ros2/dds.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace ros2_test {

/// Waits up to `timeout_s` for `done`, polling every millisecond.
inline bool wait_for(const std::function<bool()>& done, double timeout_s = 5.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return done();
}

/// Takes one sample from `reader` as its serialised bytes (encapsulation header included);
/// empty if none arrives within `timeout_s`.
inline std::vector<std::uint8_t> take_bytes(dds_entity_t reader, double timeout_s = 5.0) {
  std::vector<std::uint8_t> out;
  wait_for(
      [&] {
        ddsi_serdata* sd = nullptr;
        dds_sample_info_t info;
        if (dds_takecdr(reader, &sd, 1, &info, DDS_ANY_STATE) <= 0) return false;
        out.resize(ddsi_serdata_size(sd));
        ddsi_serdata_to_ser(sd, 0, out.size(), out.data());
        ddsi_serdata_unref(sd);
        return true;
      },
      timeout_s);
  return out;
}

/// The bytes DDS puts on the wire for `sample` on a fresh topic of type M: written by a
/// `ros2::Writer`, taken by a raw reader on the same topic.
template <class M>
std::vector<std::uint8_t> wire_bytes(parallax::ros2::Participant& p, const M& sample,
                                     const std::string& ros_topic) {
  parallax::ros2::Writer<M> w(p, ros_topic);
  parallax::ros2::Reader<M> r(p, ros_topic);
  if (!wait_for([&] { return w.status().matched > 0; }))
    throw std::runtime_error(ros_topic + ": the reader never matched");
  if (!w.write(sample)) throw std::runtime_error(ros_topic + ": write failed");
  return take_bytes(r.handle());
}

}  // namespace ros2_test
