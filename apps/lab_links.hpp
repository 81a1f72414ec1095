// The links between parallax_vision and parallax_robot besides b-CAP, over UDP (the lab's
// framed packets) or over DDS (ROS 2 topics: /parallax/features, /joint_states, and from the
// robot /parallax/twist and /parallax/status). docs/lab.md, "The lab over DDS".
//
// The exact pixels of each frame (the truth port, for the report) stay on UDP with either
// transport: a real lab has no such thing, and it is not a ROS 2 topic.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <parallax/camera/pinhole.hpp>
#include <parallax/io/feature_channel.hpp>
#include <parallax/vision/image.hpp>
#include <stdexcept>
#include <string>
#ifdef PARALLAX_HAVE_ROS2
#include <parallax/ros2/convert.hpp>
#include <parallax/ros2/graph.hpp>
#include <parallax/ros2/lab_topics.hpp>
#endif

namespace lab {

using namespace parallax;

/// The arm's joint names on /joint_states (the DENSO VP-6242's, as its ROS descriptions name
/// them).
inline const std::array<std::string, 6> kJointNames = {"joint_1", "joint_2", "joint_3",
                                                       "joint_4", "joint_5", "joint_6"};

/// "udp" or "dds"; anything else, or dds in a build without the ROS 2 component, throws.
inline bool use_dds(const std::string& transport) {
  if (transport == "udp") return false;
  if (transport != "dds")
    throw std::invalid_argument("--transport: '" + transport + "' is not udp or dds");
#ifndef PARALLAX_HAVE_ROS2
  throw std::invalid_argument(
      "--transport dds needs the ROS 2 component, which this build does not have (Debian: "
      "cyclonedds-dev cyclonedds-tools)");
#endif
  return true;
}

/// The topics and the twist's frame (a servo parameter file's `topics` and `frames`).
struct TopicNames {
  std::string features = "/parallax/features", joint_states = "/joint_states",
              twist = "/parallax/twist", status = "/parallax/status",
              twist_frame = "parallax_sensor";
};

/// What the servo did at one cycle, for /parallax/status.
struct ServoReport {
  Status status = Status::ok;
  bool holding = false;
  double feature_age_s = 0;
  double feature_error_px = 0;
  unsigned points_used = 0, points_total = 4;
};

/// parallax_robot's side.
class RobotLinks {
 public:
  virtual ~RobotLinks() = default;
  /// Takes the features waiting (received at `now`, monotonic); how many were accepted.
  virtual int poll_features(std::int64_t now) = 0;
  virtual const io::framed::StereoPixels& features() const = 0;
  virtual long accepted() const = 0;
  virtual long rejected(io::Rejection r) const = 0;
  /// The controller's joints [rad], measured at `now`, to the vision process.
  virtual void send_joints(const io::framed::JointCommand& state, std::int64_t now) = 0;
  /// The twist of one cycle and the servo's report (DDS only: the UDP lab has no such link).
  virtual void publish_servo(const Twist<double>&, std::int64_t /*capture_ns*/,
                             const ServoReport&) {}
  /// What keeps the links from matching their peers, in words ("" if nothing; DDS only: a
  /// type or QoS mismatch, by name). Allocates: a health check, not for every cycle.
  virtual std::string problems() const { return ""; }
};

class UdpRobotLinks : public RobotLinks {
 public:
  UdpRobotLinks(const std::string& host, int feature_port, int joint_port)
      : features_(host, static_cast<std::uint16_t>(feature_port)),
        joints_(io::UdpSocket::connect(host, static_cast<std::uint16_t>(joint_port))) {}
  int poll_features(std::int64_t now) override { return features_.poll(0, now); }
  const io::framed::StereoPixels& features() const override { return features_.latest(); }
  long accepted() const override { return features_.accepted(); }
  long rejected(io::Rejection r) const override { return features_.rejected(r); }
  void send_joints(const io::framed::JointCommand& state, std::int64_t) override {
    std::uint8_t buf[io::framed::kMaxPacketSize];
    std::size_t n = 0;
    if (io::framed::encode(state, buf, sizeof buf, &n) == io::WireStatus::ok)
      (void)joints_.send(buf, n, 0);
  }

 private:
  io::FeatureReceiver features_;
  io::UdpSocket joints_;
};

/// parallax_vision's side: features out, the measured joints in.
class VisionLinks {
 public:
  virtual ~VisionLinks() = default;
  virtual void send_features(const io::framed::StereoPixels& m, std::int64_t now) = 0;
  /// Reads every joint state waiting; keeps the last valid 6-joint one in `q`; returns how
  /// many valid ones there were.
  virtual int drain_joints(double q[6]) = 0;
  /// As `RobotLinks::problems`.
  virtual std::string problems() const { return ""; }
  /// DDS with `publish_images` only: copies a frame pair's images in, captured at
  /// `capture_ns` (monotonic), for `send_images`.
  virtual void stage_images(const vision::ImageView& /*left*/, const vision::ImageView& /*right*/,
                            std::int64_t /*capture_ns*/) {}
  /// Publishes the staged pair on /left/image_raw and /right/image_raw with each camera's
  /// /left/camera_info and /right/camera_info, as a ROS 2 stereo camera driver does.
  virtual void send_images() {}
};

class UdpVisionLinks : public VisionLinks {
 public:
  UdpVisionLinks(const std::string& host, int feature_port, int joint_port)
      : features_(host, static_cast<std::uint16_t>(feature_port)),
        joints_(io::UdpSocket::bind(host, static_cast<std::uint16_t>(joint_port))) {}
  void send_features(const io::framed::StereoPixels& m, std::int64_t now) override {
    (void)features_.send(m, now);
  }
  int drain_joints(double q[6]) override {
    int got = 0;
    std::uint8_t buf[io::framed::kMaxPacketSize];
    for (;;) {
      std::size_t n = 0;
      if (joints_.receive(buf, sizeof buf, &n, 0) != io::IoStatus::ok) return got;
      io::framed::JointCommand j;
      if (io::framed::decode(buf, n, j) == io::WireStatus::ok && j.count == 6) {
        for (std::size_t i = 0; i < 6; ++i) q[i] = j.q[i];
        ++got;
      }
    }
  }

 private:
  io::FeatureSender features_;
  io::UdpSocket joints_;
};

#ifdef PARALLAX_HAVE_ROS2
/// The non-empty of `parts`, joined by "; ".
inline std::string joined(std::initializer_list<std::string> parts) {
  std::string out;
  for (const std::string& p : parts)
    if (!p.empty()) out += (out.empty() ? "" : "; ") + p;
  return out;
}

class DdsRobotLinks : public RobotLinks {
 public:
  explicit DdsRobotLinks(const TopicNames& t)
      : features_(node_, t.features),
        joints_(node_, t.joint_states),
        twist_(node_, t.twist),
        status_(node_, t.status),
        joint_sample_(kJointNames),
        twist_sample_(t.twist_frame),
        sensor_frame_(t.twist_frame),
        graph_(node_, "parallax_robot") {
    status_sample_.header.frame_id = sensor_frame_.data();
    graph_.add(features_.reader());
    graph_.add(joints_);
    graph_.add(twist_);
    graph_.add(status_);
    (void)graph_.publish();  // `ros2 node list` shows /parallax_robot
  }
  int poll_features(std::int64_t now) override { return features_.poll(now); }
  const io::framed::StereoPixels& features() const override { return features_.latest(); }
  long accepted() const override { return features_.accepted(); }
  long rejected(io::Rejection r) const override { return features_.rejected(r); }
  void send_joints(const io::framed::JointCommand& state, std::int64_t now) override {
    Eigen::Matrix<double, 6, 1> q;
    for (int i = 0; i < 6; ++i) q(i) = state.q[static_cast<std::size_t>(i)];
    joint_sample_.set(q, now + ros2::system_minus_monotonic_ns());
    (void)joints_.write(joint_sample_.msg());
  }
  /// The twist every cycle, stamped with the capture time of the features it came from; the
  /// status every 10th cycle and whenever it changes.
  void publish_servo(const Twist<double>& v, std::int64_t capture_ns,
                     const ServoReport& r) override {
    const std::int64_t stamp = capture_ns + ros2::system_minus_monotonic_ns();
    twist_sample_.set(v, stamp);
    (void)twist_.write(twist_sample_.msg());
    if (cycle_++ % 10 != 0 && r.status == last_status_ && r.holding == last_holding_) return;
    last_status_ = r.status;
    last_holding_ = r.holding;
    status_sample_.header.stamp = ros2::to_time(stamp);
    status_sample_.status = static_cast<std::uint8_t>(r.status);
    status_sample_.status_name = const_cast<char*>(to_string(r.status));
    status_sample_.holding = r.holding;
    status_sample_.feature_age = r.feature_age_s;
    status_sample_.feature_error = r.feature_error_px;
    status_sample_.points_used = r.points_used;
    status_sample_.points_total = r.points_total;
    (void)status_.write(status_sample_);
  }
  std::string problems() const override {
    return joined(
        {features_.reader().mismatch(), joints_.mismatch(), twist_.mismatch(), status_.mismatch()});
  }

 private:
  ros2::Participant node_;
  ros2::FeatureSubscriber features_;
  ros2::Writer<ros2::msg::JointState> joints_;
  ros2::Writer<ros2::msg::TwistStamped> twist_;
  ros2::Writer<ros2::msg::ServoStatus> status_;
  ros2::JointStateSample<6> joint_sample_;
  ros2::TwistStampedSample twist_sample_;
  ros2::msg::ServoStatus status_sample_{};
  std::string sensor_frame_;
  ros2::NodeGraphEntry graph_;
  long cycle_ = 0;
  Status last_status_ = Status::ok;
  bool last_holding_ = false;
};

class DdsVisionLinks : public VisionLinks {
 public:
  DdsVisionLinks()
      : features_(node_), joints_(node_, "/joint_states"), graph_(node_, "parallax_vision") {
    graph_.add(features_.writer());
    graph_.add(joints_);
    (void)graph_.publish();  // `ros2 node list` shows /parallax_vision
  }
  void send_features(const io::framed::StereoPixels& m, std::int64_t) override {
    (void)features_.send(m);
  }
  int drain_joints(double q[6]) override {
    int got = 0;
    while (joints_.take_next()) {
      Eigen::Matrix<double, 6, 1> p;
      if (ros2::joint_positions_from<6>(joints_.latest(), kJointNames, p).ok()) {
        for (int i = 0; i < 6; ++i) q[i] = p(i);
        ++got;
      }
    }
    return got;
  }
  std::string problems() const override {
    return joined({features_.writer().mismatch(), joints_.mismatch()});
  }
  /// Also publish each frame pair's images and camera_info (sensor-data QoS, as camera
  /// drivers do), the cameras' frames `left_camera` and `right_camera`.
  void publish_images(const PinholeCamera<double>& left, const PinholeCamera<double>& right,
                      vision::PixelFormat format) {
    images_ = std::make_unique<Images>(node_, left, right, format);
    graph_.add(images_->image_out[0]);
    graph_.add(images_->image_out[1]);
    graph_.add(images_->info_out[0]);
    graph_.add(images_->info_out[1]);
    (void)graph_.publish();
  }
  void stage_images(const vision::ImageView& left, const vision::ImageView& right,
                    std::int64_t capture_ns) override {
    if (!images_) return;
    const std::int64_t stamp = capture_ns + ros2::system_minus_monotonic_ns();
    images_->staged = images_->image[0].set(left, stamp) && images_->image[1].set(right, stamp);
    images_->info[0].set_stamp(stamp);
    images_->info[1].set_stamp(stamp);
  }
  void send_images() override {
    if (!images_ || !images_->staged) return;
    for (int k = 0; k < 2; ++k) {
      (void)images_->info_out[k].write(images_->info[k].msg());
      (void)images_->image_out[k].write(images_->image[k].msg());
    }
    images_->staged = false;
  }

 private:
  struct Images {
    Images(ros2::Participant& node, const PinholeCamera<double>& left,
           const PinholeCamera<double>& right, vision::PixelFormat format)
        : image{{left.width, left.height, format, "left_camera"},
                {right.width, right.height, format, "right_camera"}},
          info{{left, "left_camera"}, {right, "right_camera"}},
          image_out{{node, "/left/image_raw", ros2::Qos::sensor_data()},
                    {node, "/right/image_raw", ros2::Qos::sensor_data()}},
          info_out{{node, "/left/camera_info", ros2::Qos::sensor_data()},
                   {node, "/right/camera_info", ros2::Qos::sensor_data()}} {}
    ros2::ImageSample image[2];
    ros2::CameraInfoSample info[2];
    ros2::Writer<ros2::msg::Image> image_out[2];
    ros2::Writer<ros2::msg::CameraInfo> info_out[2];
    bool staged = false;
  };
  ros2::Participant node_;
  ros2::FeaturePublisher features_;
  ros2::Reader<ros2::msg::JointState> joints_;
  ros2::NodeGraphEntry graph_;
  std::unique_ptr<Images> images_;
};
#endif

inline std::unique_ptr<RobotLinks> robot_links(const std::string& transport,
                                               const std::string& host, int feature_port,
                                               int joint_port, const TopicNames& topics = {}) {
#ifdef PARALLAX_HAVE_ROS2
  if (use_dds(transport)) return std::make_unique<DdsRobotLinks>(topics);
#else
  (void)use_dds(transport);
  (void)topics;
#endif
  return std::make_unique<UdpRobotLinks>(host, feature_port, joint_port);
}

/// `images` (DDS only): also publish each frame pair's images of cameras `left` and `right`.
inline std::unique_ptr<VisionLinks> vision_links(const std::string& transport,
                                                 const std::string& host, int feature_port,
                                                 int joint_port, bool images = false,
                                                 const PinholeCamera<double>* left = nullptr,
                                                 const PinholeCamera<double>* right = nullptr) {
#ifdef PARALLAX_HAVE_ROS2
  if (use_dds(transport)) {
    auto links = std::make_unique<DdsVisionLinks>();
    if (images) links->publish_images(*left, *right, vision::PixelFormat::rgb8);
    return links;
  }
#else
  (void)use_dds(transport);
  (void)left;
  (void)right;
#endif
  if (images) throw std::invalid_argument("--publish-images needs --transport dds");
  return std::make_unique<UdpVisionLinks>(host, feature_port, joint_port);
}

}  // namespace lab
