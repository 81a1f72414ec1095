// parallax_servo_node's inputs (servo_node_input.hpp): the vision node's StereoPixels, or the
// cameras' images with the detection (colour markers, or AprilTags where the AprilTag
// component is built) on a thread of its own.
#include "servo_node_input.hpp"

#include <time.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <parallax/io/feature_channel.hpp>
#include <parallax/ros2/convert.hpp>
#include <parallax/ros2/lab_topics.hpp>
#include <parallax/vision/stereo_pairing.hpp>
#include <stdexcept>
#include <thread>

#include "point_finder.hpp"

namespace servo_node {

namespace {

using RejectionCounts = std::array<long, static_cast<std::size_t>(io::Rejection::count_)>;

std::string counts(const char* what, long accepted, const RejectionCounts& r) {
  char b[320];
  std::snprintf(b, sizeof b,
                "%s accepted %ld, rejected %ld late, %ld duplicate, %ld reordered, %ld malformed",
                what, accepted, r[static_cast<std::size_t>(io::Rejection::late)],
                r[static_cast<std::size_t>(io::Rejection::duplicate)],
                r[static_cast<std::size_t>(io::Rejection::reordered)],
                r[static_cast<std::size_t>(io::Rejection::malformed)]);
  return b;
}

/// parallax_msgs/StereoPixels from a vision node (ros2::FeatureSubscriber).
class FeatureTopic final : public FeatureInput {
 public:
  FeatureTopic(ros2::Participant& node, const calib::ServoParams& p)
      : sub_(node, p.topics.features, static_cast<std::int64_t>(1e9 * p.stale_timeout_s)) {}
  int poll(std::int64_t now) noexcept override { return sub_.poll(now) > 0 ? 1 : 0; }
  const io::framed::StereoPixels& latest() const noexcept override { return sub_.latest(); }
  std::int64_t latest_stamp_ns() const noexcept override { return sub_.latest_stamp_ns(); }
  void add_to(ros2::NodeGraphEntry& graph) const override { graph.add(sub_.reader()); }
  std::string summary() const override {
    RejectionCounts r{};
    for (std::size_t i = 0; i < r.size(); ++i) r[i] = sub_.rejected(static_cast<io::Rejection>(i));
    return counts("features", sub_.accepted(), r);
  }
  std::string problems() const override { return sub_.reader().mismatch(); }

 private:
  ros2::FeatureSubscriber sub_;
};

/// One image's four points.
struct Detection {
  double uv[4][2] = {};
  bool found[4] = {};
  std::int64_t stamp_ns = 0;  ///< the image's header stamp (ROS time)
};

/// The points of one camera's images, as the parameter file's input.target says. Throws
/// std::invalid_argument when the file names other than 4 points.
lab::PointFinder finder_for(const calib::ServoParams& p) {
  if (p.target == calib::ServoParams::Target::markers) {
    if (p.markers.size() != 4)
      throw std::invalid_argument("input.markers: this node tracks 4 points, " + p.markers_file +
                                  " has " + std::to_string(p.markers.size()) + " markers");
    return lab::PointFinder(p.markers, vision::DetectorConfig{});
  }
#ifdef PARALLAX_HAVE_APRILTAG
  if (p.tag_corners_of < 0 && p.tag_ids.size() != 4)
    throw std::invalid_argument("input.tags: this node tracks 4 points, the file names " +
                                std::to_string(p.tag_ids.size()) + " tags");
  vision::TagFamily family = vision::TagFamily::tag36h11;  // set by parse_tag_family
  (void)vision::parse_tag_family(p.tag_family, &family);   // the file's family, checked there
  return lab::PointFinder(
      family, p.tag_corners_of >= 0 ? vision::TagTarget<4>::corners(p.tag_corners_of)
                                    : vision::TagTarget<4>::centres({p.tag_ids[0], p.tag_ids[1],
                                                                     p.tag_ids[2], p.tag_ids[3]}));
#else
  throw std::invalid_argument(
      "input.target: apriltag needs the AprilTag component, which this build does not have "
      "(Debian: libapriltag-dev)");
#endif
}

/// Why a camera's images are not used yet, or were refused (static text).
struct Refusals {
  long waiting_for_info = 0;  ///< images before an agreeing camera_info
  long refused = 0;           ///< images refused (encoding, size, data)
  long undetected = 0;        ///< images the detector refused (saturated labels)
  const char* last = nullptr;
};

/// Each camera's sensor_msgs/Image and CameraInfo. A thread takes the images as they come,
/// finds the markers in each (vision::MarkerDetector, sized for the rig's cameras) and pairs
/// the two cameras' detections by capture time (vision::StereoPairer); the newest pair waits
/// in a slot the control loop takes under a try-lock, then admits through io::SequenceGate.
class ImageTopics final : public FeatureInput {
 public:
  ImageTopics(ros2::Participant& node, const calib::ServoParams& p)
      : image_in_{{node, p.topics.left_image, ros2::Qos::sensor_data()},
                  {node, p.topics.right_image, ros2::Qos::sensor_data()}},
        info_in_{{node, p.topics.left_camera_info, ros2::Qos::sensor_data()},
                 {node, p.topics.right_camera_info, ros2::Qos::sensor_data()}},
        cameras_{{p.rig.left, p.rig.right}},
        finders_{{finder_for(p), finder_for(p)}},
        pairer_(static_cast<std::int64_t>(std::llround(1e9 * p.pairing_tolerance_s))),
        gate_(static_cast<std::int64_t>(1e9 * p.stale_timeout_s)) {
    thread_ = std::thread([this] { run(); });
  }
  ~ImageTopics() override {
    stop_ = true;
    thread_.join();
  }
  ImageTopics(const ImageTopics&) = delete;
  ImageTopics& operator=(const ImageTopics&) = delete;

  int poll(std::int64_t now) noexcept override {
    std::unique_lock<std::mutex> lock(slot_mutex_, std::try_to_lock);
    if (!lock.owns_lock() || slot_sequence_ == taken_sequence_) return 0;
    taken_sequence_ = slot_sequence_;
    const io::framed::StereoPixels f = slot_;
    const std::int64_t stamp = slot_stamp_ns_;
    lock.unlock();
    io::Rejection why{};
    if (!gate_.admit(f.sequence, static_cast<std::int64_t>(f.capture_ns), now, &why)) {
      ++rejected_[static_cast<std::size_t>(why)];
      return 0;
    }
    latest_ = f;
    latest_stamp_ns_ = stamp;
    ++accepted_;
    return 1;
  }
  const io::framed::StereoPixels& latest() const noexcept override { return latest_; }
  std::int64_t latest_stamp_ns() const noexcept override { return latest_stamp_ns_; }
  void add_to(ros2::NodeGraphEntry& graph) const override {
    for (int k = 0; k < 2; ++k) {
      graph.add(image_in_[k]);
      graph.add(info_in_[k]);
    }
  }
  std::string summary() const override {
    std::string s = counts("stereo frames", accepted_, rejected_);
    Stats st;
    {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      st = stats_;
    }
    const vision::PairingStats& ps = st.pairing;
    char b[512];
    std::snprintf(b, sizeof b,
                  "; images %ld left, %ld right; pairs %ld (dropped unpaired %ld left, %ld right; "
                  "skew max %.2f ms)",
                  st.images[0], st.images[1], ps.pairs, ps.dropped_left, ps.dropped_right,
                  1e-6 * static_cast<double>(ps.max_skew_ns));
    s += b;
    for (int k = 0; k < 2; ++k) {
      const Refusals& r = st.refusals[k];
      if (r.waiting_for_info + r.refused + r.undetected == 0) continue;
      std::snprintf(b, sizeof b,
                    "; %s: %ld images before an agreeing camera_info, %ld refused, %ld not "
                    "detected%s%s",
                    k == 0 ? "left" : "right", r.waiting_for_info, r.refused, r.undetected,
                    r.last != nullptr ? " (last: " : "", r.last != nullptr ? r.last : "");
      s += b;
      if (r.last != nullptr) s += ")";
    }
    return s;
  }
  std::string problems() const override {
    std::string s;
    for (int k = 0; k < 2; ++k) s += image_in_[k].mismatch() + info_in_[k].mismatch();
    return s;
  }

 private:
  /// Whether camera_info `m` describes the rig's camera `k`: the same size and K within
  /// 0.001 px (the rig file is the calibration the servo uses; a driver publishing another
  /// camera's must not steer it). Null if it does; else why not.
  const char* disagreement(int k, const ros2::msg::CameraInfo& m) const noexcept {
    PinholeCamera<double> c;
    const ros2::SampleCheck check = ros2::camera_from(m, c);
    if (!check.ok()) return check.what;
    const PinholeCamera<double>& r = cameras_[static_cast<std::size_t>(k)];
    if (c.width != r.width || c.height != r.height)
      return "camera_info's size is not the rig calibration's";
    if (!(std::abs(c.fx - r.fx) <= 1e-3 && std::abs(c.fy - r.fy) <= 1e-3 &&
          std::abs(c.cx - r.cx) <= 1e-3 && std::abs(c.cy - r.cy) <= 1e-3))
      return "camera_info's K differs from the rig calibration's by more than 0.001 px";
    return nullptr;
  }

  void refuse(int k, Refusals& r, long Refusals::*counter, const char* why) {
    ++(r.*counter);
    if (why != r.last) {
      std::fprintf(stderr, "parallax_servo_node: %s image refused: %s\n", k == 0 ? "left" : "right",
                   why);
      r.last = why;
    }
  }

  void run() {
    const vision::Side sides[2] = {vision::Side::left, vision::Side::right};
    bool info_ok[2] = {false, false};
    const char* info_why[2] = {nullptr, nullptr};
    std::uint32_t sequence = 0;
    Stats st;
    while (!stop_) {
      bool any = false;
      for (int k = 0; k < 2; ++k) {
        while (info_in_[k].take_next()) {
          const char* why = disagreement(k, info_in_[k].latest());
          info_ok[k] = why == nullptr;
          if (why != nullptr && why != info_why[k])
            std::fprintf(stderr, "parallax_servo_node: %s camera_info refused: %s\n",
                         k == 0 ? "left" : "right", why);
          info_why[k] = why;
        }
        Refusals& r = st.refusals[k];
        while (image_in_[k].take_next()) {
          any = true;
          ++st.images[k];
          const ros2::msg::Image& m = image_in_[k].latest();
          if (!info_ok[k]) {
            refuse(k, r, &Refusals::waiting_for_info,
                   info_why[k] != nullptr ? info_why[k] : "no camera_info yet");
            continue;
          }
          vision::ImageView view;
          const ros2::SampleCheck c = ros2::image_view_of(m, view);
          const PinholeCamera<double>& cam = cameras_[static_cast<std::size_t>(k)];
          if (!c.ok()) {
            refuse(k, r, &Refusals::refused, c.what);
            continue;
          }
          if (view.width != cam.width || view.height != cam.height) {
            refuse(k, r, &Refusals::refused, "an image size other than the rig calibration's");
            continue;
          }
          lab::PointFinder& finder = finders_[static_cast<std::size_t>(k)];
          if (const char* why = finder.refusal(view)) {
            refuse(k, r, &Refusals::refused, why);
            continue;
          }
          Detection det;
          det.stamp_ns = ros2::to_ns(m.header.stamp);
          if (!finder.find(view, det.uv, det.found)) {
            refuse(k, r, &Refusals::undetected, "the detector refused the image");
            continue;
          }
          const std::int64_t capture = det.stamp_ns - ros2::system_minus_monotonic_ns();
          (void)pairer_.push(sides[k], capture, det);
        }
      }
      vision::StereoPair<Detection> pair;
      while (pairer_.pop(pair)) {
        io::framed::StereoPixels f;
        f.sequence = ++sequence;
        f.capture_ns = static_cast<std::uint64_t>(pair.capture_ns < 0 ? 0 : pair.capture_ns);
        f.count = 4;
        for (std::size_t i = 0; i < 4; ++i) {
          f.px[i] = {pair.left.uv[i][0], pair.left.uv[i][1], pair.right.uv[i][0],
                     pair.right.uv[i][1]};
          f.left_valid[i] = pair.left.found[i];
          f.right_valid[i] = pair.right.found[i];
        }
        std::lock_guard<std::mutex> lock(slot_mutex_);
        slot_ = f;
        slot_stamp_ns_ = pair.left_ns >= pair.right_ns ? pair.left.stamp_ns : pair.right.stamp_ns;
        slot_sequence_ = f.sequence;
      }
      st.pairing = pairer_.stats();
      {
        std::lock_guard<std::mutex> lock(stats_mutex_);
        stats_ = st;
      }
      if (!any) {
        timespec ts{0, 500'000};  // 0.5 ms: a 30 Hz camera's frame waits at most that
        nanosleep(&ts, nullptr);
      }
    }
  }

  // the thread's
  ros2::Reader<ros2::msg::Image> image_in_[2];
  ros2::Reader<ros2::msg::CameraInfo> info_in_[2];
  std::array<PinholeCamera<double>, 2> cameras_;
  std::array<lab::PointFinder, 2> finders_;  // each sized at its camera's first image
  vision::StereoPairer<Detection> pairer_;
  std::atomic<bool> stop_{false};
  // what the thread did, for the summary
  struct Stats {
    long images[2] = {0, 0};
    Refusals refusals[2];
    vision::PairingStats pairing;
  };
  mutable std::mutex stats_mutex_;
  Stats stats_;
  // shared
  std::mutex slot_mutex_;
  io::framed::StereoPixels slot_{};
  std::int64_t slot_stamp_ns_ = 0;
  std::uint32_t slot_sequence_ = 0;
  // the control loop's
  std::uint32_t taken_sequence_ = 0;
  io::SequenceGate gate_;
  io::framed::StereoPixels latest_{};
  std::int64_t latest_stamp_ns_ = 0;
  long accepted_ = 0;
  RejectionCounts rejected_{};
  std::thread thread_;
};

}  // namespace

std::unique_ptr<FeatureInput> make_input(ros2::Participant& node, const calib::ServoParams& p) {
  if (p.input == calib::ServoParams::Input::images) return std::make_unique<ImageTopics>(node, p);
  return std::make_unique<FeatureTopic>(node, p);
}

}  // namespace servo_node
