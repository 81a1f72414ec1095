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
//   ros2_peer echo-image TOPIC COUNT      takes COUNT sensor_msgs/Image samples (best effort,
//                                         as camera drivers publish) as their bytes, decoded
//                                         with the layout of sensor_msgs/msg/Image.msg; prints
//                                         the header, size, encoding, step and data length.
//   ros2_peer velocity-controller COMMANDS STATES SECONDS Q1 … Q6
//                                         a simulated ros2_control arm with a velocity
//                                         controller: takes std_msgs/Float64MultiArray joint
//                                         velocities [rad/s] on COMMANDS (their bytes decoded
//                                         with the .msg layout), integrates the joints from
//                                         Q1 … Q6 [rad] at 1 kHz (a command older than 0.1 s
//                                         counts as zero), and publishes sensor_msgs/JointState
//                                         (joint_1 … joint_6) on STATES at 500 Hz, for SECONDS;
//                                         then prints the commands taken and the largest speed.
//   ros2_peer publish-image IMAGE INFO ENCODING W H SECONDS FX FY CX CY IW IH
//                                         a camera that publishes a grey W × H image of
//                                         ENCODING on IMAGE and the CameraInfo of an IW × IH
//                                         camera (FX FY CX CY) on INFO at 30 Hz, best effort,
//                                         for SECONDS (the node's refusals of bad images).
//   ros2_peer publish-pgm-pair LEFT LEFT_INFO RIGHT RIGHT_INFO FILE SHIFT SECONDS
//                              FX FY CX CY IW IH
//                                         a stereo camera: the 8-bit PGM FILE as the left mono8
//                                         image and, shifted SHIFT pixels left, as the right,
//                                         both stamped alike with the CameraInfo given, 30 Hz.
//
// Both give up after 20 s (exit 3). DDS configuration and domain from the environment
// (CYCLONEDDS_URI, ROS_DOMAIN_ID).
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <parallax/ros2/dds.hpp>
#include <parallax/ros2/lab_topics.hpp>
#include <string>
#include <thread>
#include <vector>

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

/// Takes `count` samples of `M` on `topic` as their bytes and prints each as `print` decodes
/// it from the .msg layout (a cdr::In past the encapsulation header).
template <class M, class Print>
int echo_samples(const std::string& topic, const ros2::Qos& qos, int count, Print print) {
  ros2::Participant p;
  ros2::Reader<M> r(p, topic, qos);  // for the topic; samples taken raw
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
      cdr::In in(b.data(), b.size());
      print(in, b.size());
      std::fflush(stdout);
    } catch (const std::exception& e) {
      std::printf("echo: undecodable sample: %s\n", e.what());
      return 1;
    }
  }
  return 0;
}

int echo(const std::string& topic, int count, bool transient_local) {
  return echo_samples<ros2::msg::TwistStamped>(
      topic, transient_local ? history(count) : ros2::Qos::default_profile(), count,
      [](cdr::In& in, std::size_t bytes) {
        // geometry_msgs/TwistStamped: std_msgs/Header header {builtin_interfaces/Time stamp
        // {int32 sec, uint32 nanosec}, string frame_id}; Twist twist {Vector3 linear, angular}
        const std::int32_t sec = in.i32();
        const std::uint32_t nsec = in.u32();
        const std::string frame = in.string();
        double v[6];
        for (double& x : v) x = in.f64();
        std::printf(
            "twist stamp=%d.%09u frame=%s linear=%.6f,%.6f,%.6f angular=%.6f,%.6f,%.6f "
            "bytes=%zu\n",
            sec, nsec, frame.c_str(), v[0], v[1], v[2], v[3], v[4], v[5], bytes);
      });
}

int echo_image(const std::string& topic, int count) {
  return echo_samples<ros2::msg::Image>(
      topic, ros2::Qos::sensor_data(), count, [](cdr::In& in, std::size_t) {
        // sensor_msgs/Image: std_msgs/Header header, uint32 height, uint32 width, string
        // encoding, uint8 is_bigendian, uint32 step, uint8[] data
        const std::int32_t sec = in.i32();
        const std::uint32_t nsec = in.u32();
        const std::string frame = in.string();
        const std::uint32_t height = in.u32(), width = in.u32();
        const std::string encoding = in.string();
        const unsigned big = in.u8();
        const std::uint32_t step = in.u32();
        const std::uint32_t n = in.u32();
        (void)in.octets(n);
        std::printf(
            "image stamp=%d.%09u frame=%s size=%ux%u encoding=%s bigendian=%u step=%u "
            "data=%u\n",
            sec, nsec, frame.c_str(), width, height, encoding.c_str(), big, step, n);
      });
}

int velocity_controller(const std::string& commands, const std::string& states, double seconds,
                        char** q0) {
  ros2::Participant p;
  ros2::Reader<ros2::msg::Float64MultiArray> in(p, commands);  // default QoS: reliable
  ros2::Writer<ros2::msg::JointState> out(p, states);
  const std::array<std::string, 6> names = {"joint_1", "joint_2", "joint_3",
                                            "joint_4", "joint_5", "joint_6"};
  ros2::JointStateSample<6> state(names);
  Eigen::Matrix<double, 6, 1> q, qdot = Eigen::Matrix<double, 6, 1>::Zero();
  for (int i = 0; i < 6; ++i) q(i) = std::atof(q0[i]);
  std::printf("controller: commands on %s, joint states on %s\n", in.topic().c_str(),
              out.topic().c_str());
  std::fflush(stdout);
  using clock = std::chrono::steady_clock;
  const clock::time_point start = clock::now();
  clock::time_point last_command = start, next = start;
  long taken = 0, nonzero = 0;
  double fastest = 0;
  for (long k = 0; clock::now() - start < std::chrono::duration<double>(seconds); ++k) {
    for (std::vector<std::uint8_t> b = ros2_test::take_bytes(in.handle(), 0.0); !b.empty();
         b = ros2_test::take_bytes(in.handle(), 0.0)) {
      // std_msgs/Float64MultiArray: MultiArrayLayout layout {MultiArrayDimension[] dim,
      // uint32 data_offset}, float64[] data
      cdr::In c(b.data(), b.size());
      const std::uint32_t dims = c.u32();
      (void)c.u32();  // data_offset
      const std::vector<double> v = c.f64_seq();
      if (dims != 0 || v.size() != 6) {
        std::printf("controller: a command with %u dimensions and %zu values\n", dims, v.size());
        return 1;
      }
      for (int i = 0; i < 6; ++i) qdot(i) = v[static_cast<std::size_t>(i)];
      last_command = clock::now();
      ++taken;
      nonzero += qdot.cwiseAbs().maxCoeff() > 0 ? 1 : 0;
      fastest = std::max(fastest, qdot.cwiseAbs().maxCoeff());
    }
    if (clock::now() - last_command > std::chrono::milliseconds(100)) qdot.setZero();
    q += 1e-3 * qdot;
    if (k % 2 == 0) {
      timespec now{};
      clock_gettime(CLOCK_REALTIME, &now);
      state.set(q, std::int64_t{now.tv_sec} * 1'000'000'000 + now.tv_nsec);
      (void)out.write(state.msg());
    }
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
  }
  std::printf("controller: %ld commands taken, %ld not zero, largest joint speed %.4f rad/s\n",
              taken, nonzero, fastest);
  return 0;
}

/// A CameraInfo of an IW × IH camera with K (fx fy cx cy) and no distortion.
ros2::msg::CameraInfo camera_info(char** k, char* frame, char* model) {
  ros2::msg::CameraInfo info{};
  info.header.frame_id = frame;
  info.width = static_cast<std::uint32_t>(std::atoi(k[4]));
  info.height = static_cast<std::uint32_t>(std::atoi(k[5]));
  info.distortion_model = model;
  const double m[9] = {
      std::atof(k[0]), 0, std::atof(k[2]), 0, std::atof(k[1]), std::atof(k[3]), 0, 0, 1};
  for (int i = 0; i < 9; ++i) info.k[i] = m[i];
  return info;
}

/// Publishes `images` (one per camera: image topic, info topic, message) at 30 Hz for
/// `seconds`, all stamped alike each frame, with `info`.
int publish_frames(ros2::Participant& p, const std::vector<std::array<std::string, 2>>& topics,
                   std::vector<ros2::msg::Image>& images, ros2::msg::CameraInfo& info,
                   double seconds) {
  std::vector<std::unique_ptr<ros2::Writer<ros2::msg::Image>>> image_out;
  std::vector<std::unique_ptr<ros2::Writer<ros2::msg::CameraInfo>>> info_out;
  for (const auto& t : topics) {
    image_out.push_back(
        std::make_unique<ros2::Writer<ros2::msg::Image>>(p, t[0], ros2::Qos::sensor_data()));
    info_out.push_back(
        std::make_unique<ros2::Writer<ros2::msg::CameraInfo>>(p, t[1], ros2::Qos::sensor_data()));
  }
  using clock = std::chrono::steady_clock;
  const clock::time_point start = clock::now();
  long sent = 0;
  while (clock::now() - start < std::chrono::duration<double>(seconds)) {
    timespec now{};
    clock_gettime(CLOCK_REALTIME, &now);
    info.header.stamp = {static_cast<std::int32_t>(now.tv_sec),
                         static_cast<std::uint32_t>(now.tv_nsec)};
    for (std::size_t k = 0; k < images.size(); ++k) {
      images[k].header.stamp = info.header.stamp;
      (void)info_out[k]->write(info);
      sent += image_out[k]->write(images[k]) ? 1 : 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(33));
  }
  std::printf("camera: %ld images of %ux%u %s sent\n", sent, images[0].width, images[0].height,
              images[0].encoding);
  return 0;
}

ros2::msg::Image image_of(std::vector<std::uint8_t>& px, int w, int h, int channels, char* encoding,
                          char* frame) {
  ros2::msg::Image m{};
  m.header.frame_id = frame;
  m.width = static_cast<std::uint32_t>(w);
  m.height = static_cast<std::uint32_t>(h);
  m.encoding = encoding;
  m.step = static_cast<std::uint32_t>(w * channels);
  m.data = {static_cast<std::uint32_t>(px.size()), static_cast<std::uint32_t>(px.size()), px.data(),
            false};
  return m;
}

// publish-image IMAGE INFO ENCODING W H SECONDS FX FY CX CY IW IH
int publish_image(char** a) {
  std::string encoding = a[2];
  const int w = std::atoi(a[3]), h = std::atoi(a[4]);
  const int channels = encoding == "mono8" ? 1 : 3;
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w * h * channels), 128);
  char frame[] = "bad_camera", model[] = "";
  ros2::Participant p;
  std::vector<ros2::msg::Image> images = {image_of(px, w, h, channels, encoding.data(), frame)};
  ros2::msg::CameraInfo info = camera_info(a + 6, frame, model);
  return publish_frames(p, {{a[0], a[1]}}, images, info, std::atof(a[5]));
}

// publish-pgm-pair LEFT LEFT_INFO RIGHT RIGHT_INFO FILE SHIFT SECONDS FX FY CX CY IW IH
int publish_pgm_pair(char** a) {
  std::ifstream in(a[4], std::ios::binary);
  std::string magic;
  int w = 0, h = 0, maxval = 0;
  in >> magic >> w >> h >> maxval;
  in.get();
  if (!in || magic != "P5" || maxval != 255 || w <= 0 || h <= 0) {
    std::fprintf(stderr, "ros2_peer: %s is not an 8-bit binary PGM\n", a[4]);
    return 1;
  }
  std::vector<std::uint8_t> left(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  in.read(reinterpret_cast<char*>(left.data()), static_cast<std::streamsize>(left.size()));
  if (!in) {
    std::fprintf(stderr, "ros2_peer: %s ends early\n", a[4]);
    return 1;
  }
  // the right camera sees the scene SHIFT pixels further left (white where nothing is seen)
  const int shift = std::atoi(a[5]);
  std::vector<std::uint8_t> right(left.size(), 255);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u + shift < w; ++u)
      right[static_cast<std::size_t>(v * w + u)] =
          left[static_cast<std::size_t>(v * w + u + shift)];
  char mono[] = "mono8", lf[] = "left_camera", rf[] = "right_camera", model[] = "";
  ros2::Participant p;
  std::vector<ros2::msg::Image> images = {image_of(left, w, h, 1, mono, lf),
                                          image_of(right, w, h, 1, mono, rf)};
  ros2::msg::CameraInfo info = camera_info(a + 7, lf, model);
  return publish_frames(p, {{a[0], a[1]}, {a[2], a[3]}}, images, info, std::atof(a[6]));
}

}  // namespace

int main(int argc, char** argv) {
  if ((argc == 14 && std::strcmp(argv[1], "publish-image") == 0) ||
      (argc == 15 && std::strcmp(argv[1], "publish-pgm-pair") == 0)) {
    try {
      return argc == 14 ? publish_image(argv + 2) : publish_pgm_pair(argv + 2);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ros2_peer: %s\n", e.what());
      return 1;
    }
  }
  if (argc == 11 && std::strcmp(argv[1], "velocity-controller") == 0) {
    try {
      return velocity_controller(argv[2], argv[3], std::atof(argv[4]), argv + 5);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ros2_peer: %s\n", e.what());
      return 1;
    }
  }
  if (argc != 4 && !(argc == 5 && std::strcmp(argv[4], "transient_local") == 0)) {
    std::fprintf(stderr,
                 "usage: ros2_peer publish-twist|offer-twist|echo-twist|echo-image TOPIC N "
                 "[transient_local]\n");
    return 2;
  }
  const std::string mode = argv[1];
  const int count = std::atoi(argv[3]);
  try {
    if (mode == "publish-twist") return publish(argv[2], count);
    if (mode == "echo-twist") return echo(argv[2], count, argc == 5);
    if (mode == "offer-twist") return offer(argv[2], count);
    if (mode == "echo-image") return echo_image(argv[2], count);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ros2_peer: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "ros2_peer: unknown mode %s\n", argv[1]);
  return 2;
}
