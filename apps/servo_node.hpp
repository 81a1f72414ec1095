// The servo loop of parallax_servo_node (apps/servo_node.cpp), a template over the
// predictor. Two units instantiate it (servo_node.cpp: none; servo_node_banks.cpp: the filter
// banks), so that no unit compiles all three.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <parallax/calib/servo_params.hpp>
#include <parallax/camera/features.hpp>
#include <parallax/control/law.hpp>
#include <parallax/control/limits.hpp>
#include <parallax/depth/triangulation.hpp>
#include <parallax/io/rt_loop.hpp>
#include <parallax/predict/ekf.hpp>
#include <parallax/predict/feature_bank.hpp>
#include <parallax/predict/kalman.hpp>
#include <parallax/ros2/graph.hpp>
#include <parallax/ros2/lab_topics.hpp>
#include <parallax/servo/image_points.hpp>
#include <parallax/servo/servo.hpp>
#include <stdexcept>
#include <string>

#include "cli.hpp"
#include "feature_csv.hpp"
#include "servo_node_input.hpp"
#include "servo_node_output.hpp"

namespace servo_node {

using namespace parallax;

struct Options {
  std::string params;
  double duration = 0;
  std::string log_features;  ///< CSV of every frame the servo took ("": none)
};

using Features = servo::StereoPoints<double, 4>;

template <class Predictor>
using NodeServo = servo::Servo<Features, depth::Triangulated, interaction::Current, Predictor,
                               control::ProportionalIntegral, pinv::DampedLeastSquares>;

/// The servo's features of four points' pixels (left and right per point) and which were seen.
template <class ServoT>
Status features_of(const calib::StereoCalibration& c, const double px[4][4], const bool left_ok[4],
                   const bool right_ok[4], typename ServoT::FeatureVector& s,
                   typename ServoT::Mask& valid) {
  PixelPoints<double, 4> left, right;
  for (int i = 0; i < 4; ++i) {
    left.col(i) << px[i][0], px[i][1];
    right.col(i) << px[i][2], px[i][3];
  }
  const Status st = stereo_features(c.left, c.right, left, right, s, valid);
  for (std::size_t i = 0; i < 4; ++i) {
    valid[2 * i] = valid[2 * i] && left_ok[i];
    valid[2 * i + 1] = valid[2 * i + 1] && right_ok[i];
  }
  return st;
}

template <class Predictor>
int run(const Options& o, const calib::ServoParams& p, const Predictor& predictor) {
  using ServoT = NodeServo<Predictor>;
  typename ServoT::Config cfg;
  cfg.features.rig = p.rig.rig;
  cfg.predictor = predictor;
  cfg.law.gain = control::Gain::constant(p.gain);
  cfg.law.integral_gain = p.integral_gain;
  cfg.stale_timeout = p.stale_timeout_s;
  cfg.min_points = p.min_points;
  {
    double px[4][4];
    bool all[4] = {true, true, true, true};
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 4; ++c) px[i][c] = p.desired_px[static_cast<std::size_t>(i)][c];
    typename ServoT::Mask valid;
    bool every = features_of<ServoT>(p.rig, px, all, all, cfg.desired, valid) == Status::ok;
    for (bool b : valid) every = every && b;
    if (!every) throw std::invalid_argument("goal.desired_px: a point does not map to the cameras");
  }
  ServoT servo(cfg);
  control::TwistLimits<double> limits;
  limits.max_linear = p.max_linear_speed;
  limits.max_angular = p.max_angular_speed;
  limits.max_linear_acceleration = p.max_linear_acceleration;
  limits.max_angular_acceleration = p.max_angular_acceleration;
  limits.validate();

  ros2::Participant node;
  const std::unique_ptr<FeatureInput> input = make_input(node, p);
  FeatureInput& features = *input;
  // --log-features: the capture time monotonic (a file written from the control loop)
  lab::FeatureCsv log(o.log_features, "--log-features", "capture_ns");
  ros2::Writer<ros2::msg::TwistStamped> twist_out(node, p.topics.twist);
  ros2::Writer<ros2::msg::ServoStatus> status_out(node, p.topics.status);
  const std::unique_ptr<JointOutput> joints_out = make_joint_output(node, p);
  ros2::NodeGraphEntry graph(node, "parallax_servo_node");
  features.add_to(graph);
  if (joints_out) joints_out->add_to(graph);
  graph.add(twist_out);
  graph.add(status_out);
  (void)graph.publish();
  ros2::TwistStampedSample twist(p.twist_frame);
  std::string frame = p.twist_frame;
  ros2::msg::ServoStatus status{};
  status.header.frame_id = frame.data();
  status.points_total = 4;

  const double dt = 1.0 / p.rate_hz;
  io::PeriodicLoop loop(static_cast<std::int64_t>(std::llround(1e9 * dt)));
  const std::int64_t start = io::monotonic_ns();
  const auto seconds = [&](std::int64_t ns) { return 1e-9 * static_cast<double>(ns - start); };
  const std::string in = p.input == calib::ServoParams::Input::images
                             ? "images on " + p.topics.left_image + " and " + p.topics.right_image +
                                   " (camera_info " + p.topics.left_camera_info + ", " +
                                   p.topics.right_camera_info + "; markers " + p.markers_file + ")"
                             : "features on " + p.topics.features;
  std::printf(
      "parallax_servo_node: %s: %g Hz, %s law (gain %g, integral %g), filter %s, watchdog %g s; "
      "%s, twist on %s (%s), status on %s; DDS domain %d\n",
      o.params.c_str(), p.rate_hz, to_string(p.law), p.gain, p.integral_gain, to_string(p.filter),
      p.stale_timeout_s, in.c_str(), p.topics.twist.c_str(), p.twist_frame.c_str(),
      p.topics.status.c_str(), node.domain());
  std::fflush(stdout);
  Twist<double> last = Twist<double>::Zero();
  std::int64_t capture = 0, stamp = 0;
  long cycles = 0, ok_cycles = 0, published = 0;
  Status last_status = Status::ok;
  bool first_status = true;
  std::uint32_t points_seen = 0;
  loop.start();
  for (long k = 0; !cli::stop_requested(); ++k) {
    const std::int64_t now = loop.wait();
    if (o.duration > 0 && seconds(now) > o.duration) break;
    if (features.poll(now) > 0) {  // capture time monotonic
      const io::framed::StereoPixels& f = features.latest();
      log.write(f, 0);
      double px[4][4];
      bool l[4], r[4];
      for (std::size_t i = 0; i < 4; ++i) {
        for (std::size_t c = 0; c < 4; ++c) px[i][c] = f.px[i][c];
        l[i] = i < f.count && f.left_valid[i];
        r[i] = i < f.count && f.right_valid[i];
      }
      typename ServoT::FeatureVector s;
      typename ServoT::Mask valid;
      (void)features_of<ServoT>(p.rig, px, l, r, s, valid);
      capture = static_cast<std::int64_t>(f.capture_ns);
      // the frame's own header stamp (ROS time), as received: every twist computed from
      // this frame carries it exactly
      stamp = features.latest_stamp_ns();
      (void)servo.observe(seconds(capture), s, valid);
      points_seen = 0;
      for (std::size_t i = 0; i < 4; ++i) points_seen += (l[i] && r[i]) ? 1u : 0u;
    }
    Twist<double> v;
    Status st = servo.update(seconds(now), v);
    (void)limits.limit(v, last, dt);
    last = v;
    Twist<double> executed = v;  // without joint output, the command counts as executed
    if (joints_out) {
      // the joints' velocities at the measured joints; what they make is what was executed
      const Status js = joints_out->command(v, now, executed);
      if (st == Status::ok && js != Status::ok) st = js;
    }
    (void)servo.set_executed_twist(executed);
    twist.set(v, stamp);
    published += twist_out.write(twist.msg()) ? 1 : 0;
    ++cycles;
    ok_cycles += st == Status::ok;
    if (k % 10 == 0 || st != last_status || first_status) {
      status.header.stamp = ros2::to_time(stamp);
      status.status = static_cast<std::uint8_t>(st);
      status.status_name = const_cast<char*>(to_string(st));
      status.holding = st != Status::ok;
      status.feature_age = capture > 0 ? 1e-9 * static_cast<double>(now - capture) : 0;
      status.points_used = points_seen;  // seen in both images in the newest features
      (void)status_out.write(status);
      last_status = st;
      first_status = false;
    }
  }
  const io::JitterStats j = loop.stats();
  std::printf(
      "parallax_servo_node: %ld cycles (%ld ok), %ld twists published; %s; wake-up lateness p50 "
      "%.0f us, p99 %.0f us\n",
      cycles, ok_cycles, published, features.summary().c_str(), j.p50_us, j.p99_us);
  if (joints_out) std::printf("parallax_servo_node: %s\n", joints_out->summary().c_str());
  const std::string problems =
      features.problems() + twist_out.mismatch() + (joints_out ? joints_out->problems() : "");
  if (!problems.empty()) std::printf("parallax_servo_node: links: %s\n", problems.c_str());
  return cli::exit_code(0);
}

/// The loop with the parameter file's filter bank (kf_constant_velocity or
/// ekf_coordinated_turn; servo_node_banks.cpp).
int run_with_bank(const Options& o, const calib::ServoParams& p);

}  // namespace servo_node
