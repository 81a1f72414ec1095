// Two ends of a ROS 2 topic in separate processes, for the two-process tests
// (check_two_processes.py):
//
//   ros2_peer publish-twist TOPIC COUNT   publishes COUNT geometry_msgs/TwistStamped through
//                                         parallax::ros2::Writer at 100 Hz once a reader has
//                                         matched: sample i has stamp (i s, 1000 i ns), frame
//                                         "parallax_sensor", linear (0.001 i, -0.002 i, 0.5),
//                                         angular (0, 0, -0.01 i). Reliable and transient
//                                         local (keep last COUNT): the writer may see the
//                                         reader before the reader has matched the writer, and
//                                         a volatile reader would then miss the first sample.
//   ros2_peer offer-twist TOPIC SECONDS   publishes TwistStamped on TOPIC every 10 ms for
//                                         SECONDS, matched or not (a wrong-type publisher for
//                                         the mismatch tests).
//   ros2_peer echo-twist TOPIC COUNT [transient_local]
//                                         takes COUNT samples as their serialised bytes and
//                                         decodes them with the CDR layout of
//                                         geometry_msgs/msg/TwistStamped.msg (cdr.hpp), not
//                                         with Parallax's IDL; prints one line per sample.
//                                         Default QoS, or reliable and transient local.
//
// Both give up after 20 s (exit 3). DDS configuration and domain from the environment
// (CYCLONEDDS_URI, ROS_DOMAIN_ID).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <parallax/ros2/dds.hpp>
#include <string>
#include <thread>

#include "ros2/cdr.hpp"
#include "ros2/ros2_test_util.hpp"

namespace {

using namespace parallax;

ros2::Qos history(int depth) {
  return {ros2::Qos::Reliability::reliable, ros2::Qos::Durability::transient_local, depth};
}

int publish(const std::string& topic, int count) {
  ros2::Participant p;
  ros2::Writer<ros2::msg::TwistStamped> w(p, topic, history(count));
  if (!ros2_test::wait_for([&] { return w.status().matched > 0; }, 20.0)) {
    std::fprintf(stderr, "publish-twist: no reader matched on %s within 20 s\n", w.topic().c_str());
    return 3;
  }
  char frame[] = "parallax_sensor";
  for (int i = 0; i < count; ++i) {
    ros2::msg::TwistStamped m{};
    m.header.stamp = {i, static_cast<std::uint32_t>(1000 * i)};
    m.header.frame_id = frame;
    m.twist.linear = {0.001 * i, -0.002 * i, 0.5};
    m.twist.angular = {0.0, 0.0, -0.01 * i};
    if (!w.write(m)) return 1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // stay until the reader has gone (it exits after COUNT samples), so nothing is lost
  ros2_test::wait_for([&] { return w.status().matched == 0; }, 20.0);
  return 0;
}

int offer(const std::string& topic, int seconds) {
  ros2::Participant p;
  ros2::Writer<ros2::msg::TwistStamped> w(p, topic);
  char frame[] = "wrong_type";
  ros2::msg::TwistStamped m{};
  m.header.frame_id = frame;
  for (int i = 0; i < 100 * seconds; ++i) {
    (void)w.write(m);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return 0;
}

int echo(const std::string& topic, int count, bool transient_local) {
  ros2::Participant p;
  // for the topic; samples taken raw
  ros2::Reader<ros2::msg::TwistStamped> r(
      p, topic, transient_local ? history(count) : ros2::Qos::default_profile());
  std::printf("echo: subscribed to %s\n", r.topic().c_str());
  std::fflush(stdout);
  for (int i = 0; i < count; ++i) {
    const std::vector<std::uint8_t> b = ros2_test::take_bytes(r.handle(), 20.0);
    if (b.empty()) {
      std::printf("echo: sample %d did not arrive within 20 s (writers matched: %u)\n", i,
                  r.status().matched);
      return 3;
    }
    try {
      // geometry_msgs/TwistStamped: std_msgs/Header header {builtin_interfaces/Time stamp
      // {int32 sec, uint32 nanosec}, string frame_id}; Twist twist {Vector3 linear, angular}
      cdr::In in(b.data(), b.size());
      const std::int32_t sec = in.i32();
      const std::uint32_t nsec = in.u32();
      const std::string frame = in.string();
      double v[6];
      for (double& x : v) x = in.f64();
      std::printf(
          "twist stamp=%d.%09u frame=%s linear=%.6f,%.6f,%.6f angular=%.6f,%.6f,%.6f bytes=%zu\n",
          sec, nsec, frame.c_str(), v[0], v[1], v[2], v[3], v[4], v[5], b.size());
    } catch (const std::exception& e) {
      std::printf("echo: undecodable sample: %s\n", e.what());
      return 1;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 && !(argc == 5 && std::strcmp(argv[4], "transient_local") == 0)) {
    std::fprintf(stderr,
                 "usage: ros2_peer publish-twist|offer-twist|echo-twist TOPIC N "
                 "[transient_local]\n");
    return 2;
  }
  const std::string mode = argv[1];
  const int count = std::atoi(argv[3]);
  try {
    if (mode == "publish-twist") return publish(argv[2], count);
    if (mode == "echo-twist") return echo(argv[2], count, argc == 5);
    if (mode == "offer-twist") return offer(argv[2], count);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ros2_peer: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "ros2_peer: unknown mode %s\n", argv[1]);
  return 2;
}
