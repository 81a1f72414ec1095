// 11 — parallax_robot: the thesis's robot PC (§5.1–5.2) as a process. In a fixed-rate
// real-time loop (io::PeriodicLoop: absolute deadlines, SCHED_FIFO and mlockall when permitted)
// it reads the stereo features parallax_vision sends (io::FeatureReceiver: late, duplicate,
// reordered and malformed packets refused), runs the parallax setting's stereo EKF servo with
// the PI law and the joint-space law of the in-process run, streams the joint positions to the
// RC8 over the whole b-CAP session every 8 ms (simulated: parallax_rc8_sim; or real), and
// sends the joints the controller reports back to the vision process.
//
// Faults it is built for: features that stop (the servo's 0.25 s watchdog gives a zero twist
// and the joint limits brake to a hold within 1 rad/s ÷ 8 rad/s² = 125 ms; the hold time is
// measured and printed, and the servo resumes when features come back); a controller that
// errs or stops answering (the session stops, reports, exits 1); SIGINT/SIGTERM (the orderly
// b-CAP shutdown, exit 130/143).
//
//   parallax_robot [--host H] [--feature-port P] [--joint-port P] [--truth-port P]
//                  [--rc8-host H] [--rc8-port P] [--rate HZ] [--seed N] [--epoch-file F]
//                  [--duration S] [--timeout-ms MS] [--attempts N] [--transport udp|dds]
//                  [--params FILE]
//
// With --transport dds the features come on /parallax/features and the joints go out on
// /joint_states (ROS 2 topics over DDS, lab_links.hpp), and the process also publishes its
// twist on /parallax/twist and its status on /parallax/status. --params FILE takes the control
// rate, the law's gains, the watchdog, the fewest points, the filter's noise, the twist
// limits, the topics and the twist's frame from a servo parameter file
// (calib/servo_params.hpp; the rig and the goal stay the scene's, and the file must name the
// filter this servo runs).
#include <array>
#include <cmath>
#include <cstdio>
#include <parallax/io/bcap_session.hpp>
#include <parallax/io/feature_channel.hpp>
#include <parallax/io/joint_command_writer.hpp>
#include <string>
#ifdef PARALLAX_ROBOT_PARAMS
#include <parallax/calib/servo_params.hpp>
#endif

#include "bcap_report.hpp"
#include "cli.hpp"
#include "lab_links.hpp"
#include "lab_scene.hpp"
#include "robot_servo.hpp"

namespace {

using namespace parallax;

struct Options {
  std::string host = "127.0.0.1", rc8_host = "127.0.0.1", epoch_file, transport = "udp", params,
              write_params;
  int feature_port = 47700, joint_port = 47701, truth_port = 47702,
      rc8_port = io::bcap::kDefaultPort;
  int rate = 1000, seed = 1, timeout_ms = 200, attempts = 3;
  double duration = 0;
};

/// What the servo predicted at one cycle, kept for the report's tracking error: compared with
/// the exact pixels of the frame captured at that cycle when they arrive.
struct Prediction {
  double t = -1;
  double px[16] = {};
  bool used[4] = {};
};

/// What --params sets: the servo's tuning, the twist limits, the topics, the rate.
struct FromParams {
  bool given = false;
  lab::RobotServo::Tuning tuning{};
  control::TwistLimits<double> limits;
  lab::TopicNames topics;
  int rate = 0;
};

FromParams read_params(const Options& o, const lab::Scene& scene) {
  FromParams f;
  f.limits = scene.arm.twist_limits;
  if (o.params.empty()) return f;
#ifdef PARALLAX_ROBOT_PARAMS
  const calib::ServoParams p = calib::load_servo_params(o.params, {/*rig=*/false});
  const auto refuse = [&](const std::string& key, const std::string& what) {
    throw std::invalid_argument("--params " + o.params + ": " + key + ": " + what);
  };
  if (p.filter != calib::ServoParams::Filter::ekf_coordinated_turn)
    refuse("filter.kind", std::string("parallax_robot's servo runs ekf_coordinated_turn, the "
                                      "file says ") +
                              to_string(p.filter));
  if (p.min_points > 4)
    refuse("control.min_points",
           "the servo tracks 4 points, the file says " + std::to_string(p.min_points));
  const int rate = static_cast<int>(p.rate_hz);
  if (rate != p.rate_hz || (rate != 125 && rate != 250 && rate != 500 && rate != 1000))
    refuse("control.rate_hz", "must be 125, 250, 500 or 1000 (a whole number of cycles in 8 ms)");
  f.given = true;
  f.rate = rate;
  f.tuning = {p.gain,
              p.integral_gain,
              p.stale_timeout_s,
              p.min_points,
              p.measurement_sigma_px,
              p.initial_variance_px2,
              p.max_missing_frames,
              p.linear_acceleration_px,
              p.angular_acceleration};
  f.limits.max_linear = p.max_linear_speed;
  f.limits.max_angular = p.max_angular_speed;
  f.limits.max_linear_acceleration = p.max_linear_acceleration;
  f.limits.max_angular_acceleration = p.max_angular_acceleration;
  f.topics = {p.topics.features, p.topics.joint_states, p.topics.twist, p.topics.status,
              p.twist_frame};
  return f;
#else
  (void)scene;
  throw std::invalid_argument(
      "--params needs the calibration-file component (yaml-cpp), which this build does not "
      "have (Debian: libyaml-cpp-dev)");
#endif
}

/// --write-params DIR: the scene as files a servo node takes: DIR/lab_stereo.yml (the rig's
/// calibration, calib::save_stereo), DIR/servo_node.yaml (the servo parameters this process
/// runs with, and the goal s* in pixels, reading features) and DIR/servo_node_images.yaml (the
/// same, reading the cameras' images and finding the scene's markers in them) and
/// DIR/servo_node_joints.yaml (reading features, commanding the arm's joint velocities), and
/// DIR/start_joints.txt (the scene's start joints [rad], for a simulated controller).
int write_params(const Options& o) {
#ifdef PARALLAX_ROBOT_PARAMS
  const lab::Scene scene(static_cast<unsigned>(o.seed));
  const lab::RobotServo servo(scene);
  calib::StereoCalibration c;
  c.left = c.right = scene.cam.camera;
  c.rig = scene.rig;
  calib::save_stereo(o.write_params + "/lab_stereo.yml", c);
  const thesis::PredictorTuning& t = scene.tuning;
  const control::TwistLimits<double>& l = scene.arm.twist_limits;
  const auto num = [](double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    std::string s = b;
    if (s == "inf") s = ".inf";
    return s;
  };
  std::string y =
      "# The lab scene's servo (parallax_robot --write-params, seed " + std::to_string(o.seed) +
      ") for parallax_servo_node.\n"
      "parallax_servo_params: 1\ncontrol:\n  rate_hz: 1000\n  stale_timeout_s: 0.25\n"
      "  min_points: 3\nlaw:\n  kind: proportional_integral\n  gain: " +
      num(scene.setup.moving_gain) + "\n  integral_gain: " + num(scene.setup.integral_gain) +
      "\nfilter:\n  kind: ekf_coordinated_turn\n  measurement_sigma_px: " +
      num(t.measurement_sigma_px) + "\n  initial_variance_px2: " + num(t.initial_variance_px2) +
      "\n  max_missing_frames: " + std::to_string(t.max_missing_frames) +
      "\n  linear_acceleration_px: " + num(t.ct_linear_accel_px) +
      "\n  angular_acceleration: " + num(t.ct_angular_accel) +
      "\nlimits:\n  max_linear_speed: " + num(l.max_linear) +
      "\n  max_angular_speed: " + num(l.max_angular) +
      "\n  max_linear_acceleration: " + num(l.max_linear_acceleration) +
      "\n  max_angular_acceleration: " + num(l.max_angular_acceleration) +
      "\nrig:\n  calibration: lab_stereo.yml\ntopics:\n  twist: /parallax/twist\n"
      "  status: /parallax/status\n  features: /parallax/features\n  joint_states: "
      "/joint_states\n";
  std::string rest = "frames:\n  twist: parallax_sensor\ngoal:\n  desired_px:\n";
  const double* d = servo.desired_px();
  for (int i = 0; i < 4; ++i)
    rest += "    - [" + num(d[4 * i]) + ", " + num(d[4 * i + 1]) + ", " + num(d[4 * i + 2]) + ", " +
            num(d[4 * i + 3]) + "]\n";
  const auto save = [&](const std::string& name, const std::string& text) {
    const std::string path = o.write_params + "/" + name;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr || std::fputs(text.c_str(), f) < 0 || std::fclose(f) != 0)
      throw std::runtime_error("cannot write " + path);
  };
  const std::string twist_out = "output:\n  kind: twist\n";
  save("servo_node.yaml", y + rest + "input:\n  kind: features\n" + twist_out);
  // the images of parallax_vision --publish-images, paired within half a frame period
  save(
      "servo_node_images.yaml",
      y +
          "  left_image: /left/image_raw\n  right_image: /right/image_raw\n"
          "  left_camera_info: /left/camera_info\n  right_camera_info: /right/camera_info\n" +
          rest +
          "input:\n  kind: images\n  target: markers\n  markers: default\n  pairing_tolerance_s: " +
          num(0.5 / scene.cam.frame_rate) + "\n" + twist_out);
  // the arm's joint velocities for a ros2_control velocity controller, at its joint states
  const Eigen::Quaterniond fq(scene.arm.flange_T_sensor.linear());
  const Vec3<double> ft = scene.arm.flange_T_sensor.translation();
  std::string names;
  for (const std::string& n : lab::kJointNames) names += (names.empty() ? "" : ", ") + n;
  save("servo_node_joints.yaml",
       y + "  joint_commands: /forward_velocity_controller/commands\n" + rest +
           "input:\n  kind: features\noutput:\n  kind: joint_velocities\n  robot: "
           "denso_vp6242\n  joint_names: [" +
           names + "]\n  flange_T_sensor: [" + num(ft.x()) + ", " + num(ft.y()) + ", " +
           num(ft.z()) + ", " + num(fq.x()) + ", " + num(fq.y()) + ", " + num(fq.z()) + ", " +
           num(fq.w()) + "]\n  damping: 0.01\n  joint_state_timeout_s: 0.1\n");
  // where the arm starts, for a simulated controller (ros2_peer velocity-controller)
  std::string q0;
  for (int i = 0; i < 6; ++i) q0 += (i > 0 ? " " : "") + num(scene.arm.q0(i));
  save("start_joints.txt", q0 + "\n");
  std::printf(
      "parallax_robot: wrote %s/lab_stereo.yml, servo_node.yaml, servo_node_images.yaml, "
      "servo_node_joints.yaml and start_joints.txt\n",
      o.write_params.c_str());
  return 0;
#else
  (void)o;
  throw std::invalid_argument(
      "--write-params needs the calibration-file component (yaml-cpp), which this build does "
      "not have (Debian: libyaml-cpp-dev)");
#endif
}

int run(const Options& o_in) {
  const lab::Scene scene(static_cast<unsigned>(o_in.seed));
  const FromParams from = read_params(o_in, scene);
  Options o = o_in;
  if (from.given) o.rate = from.rate;
  const double duration = o.duration > 0 ? o.duration : scene.sc.duration;
  const double dt = 1.0 / o.rate;
  const int send_every = static_cast<int>(std::lround(0.008 * o.rate));  // b-CAP: every 8 ms
  // the servo of the in-process run (robot_servo.hpp), tuned by --params when given
  lab::RobotServo servo(scene, from.given ? &from.tuning : nullptr);
  const control::TwistLimits<double>& twist_limits = from.limits;
  const auto& arm = scene.arm.arm;
  if (from.given)
    std::printf(
        "parallax_robot: parameters from %s: %d Hz, gain %g, integral gain %g, watchdog %g s, "
        "at least %d points, twist within %g m/s and %g rad/s\n",
        o.params.c_str(), o.rate, from.tuning.gain, from.tuning.integral_gain,
        from.tuning.stale_timeout_s, from.tuning.min_points, twist_limits.max_linear,
        twist_limits.max_angular);

  const std::unique_ptr<lab::RobotLinks> links =
      lab::robot_links(o.transport, o.host, o.feature_port, o.joint_port, from.topics);
  io::FeatureReceiver truth(o.host, static_cast<std::uint16_t>(o.truth_port));

  const io::RealtimeReport rt = io::try_realtime();
  std::printf("parallax_robot: %s\n", rt.notice.c_str());
  io::bcap::Client client(
      io::UdpSocket::connect(o.rc8_host, static_cast<std::uint16_t>(o.rc8_port)),
      {o.timeout_ms, o.attempts});
  io::bcap::Session bcap(client);
  if (!bcap_report::open("parallax_robot", bcap, o.rc8_host, o.rc8_port)) return 1;
  io::JointCommandWriter::Joints q_start;
  for (int i = 0; i < 6; ++i) q_start(i) = bcap.start_joints_deg()[i] * (M_PI / 180.0);
  io::JointCommandWriter::Config wc;
  wc.period = dt;
  wc.command_timeout = 0.05;
  wc.limits = {arm.lower(), arm.upper(), arm.max_velocity(), scene.arm.max_acceleration};
  if (!wc.limits.within(q_start)) {
    std::fprintf(
        stderr,
        "parallax_robot: the controller's joints are outside the arm's limits; not streaming\n");
    return 1;
  }
  io::JointCommandWriter writer(wc, q_start, io::UdpSocket());
  const std::int64_t epoch = lab::world_epoch_ns(o.epoch_file, 500'000'000);
  std::printf(
      "parallax_robot: b-CAP session to %s:%d open; servo at %d Hz, b-CAP every %d cycles; world "
      "time "
      "%.2f s\n",
      o.rc8_host.c_str(), o.rc8_port, o.rate, send_every,
      1e-9 * static_cast<double>(io::monotonic_ns() - epoch));
  std::fflush(stdout);

  const Eigen::Map<const Eigen::Matrix<double, 16, 1>> desired_px(servo.desired_px());
  std::array<Prediction, 512> ring{};
  io::PeriodicLoop loop(static_cast<std::int64_t>(std::llround(1e9 * dt)));
  Twist<double> last_twist = Twist<double>::Zero();
  io::framed::JointCommand state;
  state.count = 6;
  long ok_cycles = 0, stopped_cycles = 0, observed = 0, older_acted = 0, tracked_frames = 0,
       accepted_points = 0;
  long gaps = 0, resumes = 0;
  std::int64_t last_capture = 0, last_feature_ns = 0;
  double max_track = 0, sum_sq = 0, max_hold_ms = 0, final_err = INFINITY;
  long n_sq = 0;
  bool in_gap = false, held = false;
  std::string link_problems;
  loop.start();
  for (long k = 0; !cli::stop_requested() && bcap.streaming(); ++k) {
    const std::int64_t now = loop.wait();
    const double t = 1e-9 * static_cast<double>(now - epoch);
    if (t > duration) break;
    if (links->poll_features(now) > 0) {
      const io::framed::StereoPixels& f = links->features();
      const std::int64_t capture = static_cast<std::int64_t>(f.capture_ns);
      if (capture <= last_capture) ++older_acted;  // the gate must make this impossible
      last_capture = capture;
      last_feature_ns = now;
      double left[4][2], right[4][2];
      bool left_valid[4], right_valid[4];
      for (std::size_t i = 0; i < 4; ++i) {
        left[i][0] = f.px[i][0];
        left[i][1] = f.px[i][1];
        right[i][0] = f.px[i][2];
        right[i][1] = f.px[i][3];
        left_valid[i] = f.left_valid[i];
        right_valid[i] = f.right_valid[i];
      }
      servo.observe(1e-9 * static_cast<double>(capture - epoch), left, right, left_valid,
                    right_valid);
      ++observed;
      if (in_gap) {
        in_gap = held = false;
        ++resumes;
      }
    }
    // The exact pixels of each frame against what the servo predicted at its capture cycle.
    if (truth.poll(0, now) > 0) {
      const io::framed::StereoPixels& f = truth.latest();
      const double tc = 1e-9 * static_cast<double>(static_cast<std::int64_t>(f.capture_ns) - epoch);
      const Prediction& p =
          ring[static_cast<std::size_t>(std::llround(std::max(tc, 0.0) * o.rate)) % ring.size()];
      if (p.t >= 0 && std::abs(p.t - tc) <= 0.6 * dt && tc >= scene.sc.tracking_start_s) {
        double track = 0;
        for (int i = 0; i < 4; ++i) {
          const auto& x = f.px[static_cast<std::size_t>(i)];
          if (!p.used[i] || !f.left_valid[static_cast<std::size_t>(i)] ||
              !f.right_valid[static_cast<std::size_t>(i)])
            continue;
          for (int c = 0; c < 4; ++c) {
            const double d = p.px[4 * i + c] - x[static_cast<std::size_t>(c)];
            track = std::max(track, std::abs(d));
            sum_sq += d * d;
            n_sq += 1;
          }
        }
        max_track = std::max(max_track, track);
        ++tracked_frames;
      }
      Eigen::Matrix<double, 16, 1> tp;
      for (int i = 0; i < 4; ++i)
        for (int c = 0; c < 4; ++c)
          tp(4 * i + c) = f.px[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)];
      final_err = (tp - desired_px).cwiseAbs().maxCoeff();
    }
    Twist<double> v;
    const Status st = servo.update(t, v);
    (st == Status::ok ? ok_cycles : stopped_cycles)++;
    // Before world time 0 the loop already streams (slave mode wants a point every cycle).
    Prediction& here =
        ring[static_cast<std::size_t>(std::llround(std::max(t, 0.0) * o.rate)) % ring.size()];
    here.t = -1;
    lab::ServoReport report;
    report.status = st;
    report.holding = st != Status::ok;
    report.feature_age_s = last_capture > 0 ? 1e-9 * static_cast<double>(now - last_capture) : 0;
    if (st == Status::ok && t >= 0) {
      here.t = t;
      servo.predicted(here.px, here.used);
      for (int i = 0; i < 4; ++i) {
        if (!here.used[i]) continue;
        ++report.points_used;
        for (int c = 0; c < 4; ++c)
          report.feature_error_px = std::max(report.feature_error_px,
                                             std::abs(here.px[4 * i + c] - desired_px(4 * i + c)));
      }
    }
    (void)twist_limits.limit(v, last_twist, dt);
    last_twist = v;
    links->publish_servo(v, last_capture, report);
    io::JointCommandWriter::Joints qd_cmd;
    (void)robot::twist_to_joints(arm, writer.position(), scene.arm.flange_T_sensor, v,
                                 scene.arm.dls, qd_cmd);
    writer.command_velocity(qd_cmd, now);
    (void)writer.advance(now);
    const Twist<double> executed =
        velocity_twist(scene.arm.flange_T_sensor.inverse(Eigen::Isometry)) *
        (arm.jacobian_flange(writer.position()) * writer.velocity());
    servo.set_executed_twist(executed);
    // A feature gap: how long from the last feature to standing still.
    const double since_ms = 1e-6 * static_cast<double>(now - last_feature_ns);
    if (last_feature_ns > 0 && since_ms > 100 && !in_gap) {
      in_gap = true;
      ++gaps;
    }
    if (in_gap && !held && writer.velocity().cwiseAbs().maxCoeff() == 0.0) {
      held = true;
      max_hold_ms = std::max(max_hold_ms, since_ms);
      std::printf(
          "parallax_robot: no features for %.0f ms: holding still (%.0f ms after the last "
          "feature)\n",
          since_ms, since_ms);
      std::fflush(stdout);
    }
    // Once a second: a type or QoS mismatch on the links, said once each time it changes.
    if (k % o.rate == 0) {
      std::string p = links->problems();
      if (p != link_problems) {
        std::printf("parallax_robot: links: %s\n", p.empty() ? "no mismatch" : p.c_str());
        std::fflush(stdout);
        link_problems = std::move(p);
      }
    }
    if (k % send_every == 0) {
      double deg[io::bcap::kMaxJoints] = {};
      for (int i = 0; i < 6; ++i) deg[i] = writer.position()(i) * (180.0 / M_PI);
      const io::bcap::MoveResult m = bcap.move(deg);
      if (m.kind == io::bcap::MoveResult::Kind::accepted && m.count >= 6) {
        ++accepted_points;
        for (std::size_t i = 0; i < 6; ++i) state.q[i] = m.joints_deg[i] * (M_PI / 180.0);
        state.timestamp_ns = static_cast<std::uint64_t>(now);
        ++state.sequence;
        links->send_joints(state, now);
      }
    }
  }
  const io::JitterStats j = loop.stats();
  std::printf(
      "parallax_robot: control loop %ld cycles at %d Hz: wake-up lateness p50 %.0f us, p99 %.0f "
      "us, max "
      "%.0f us; %ld overruns\n",
      j.cycles, o.rate, j.p50_us, j.p99_us, j.max_us, j.overruns);
  std::printf(
      "parallax_robot: features accepted %ld; rejected %ld late, %ld duplicate, %ld reordered, %ld "
      "malformed, %ld out of window; %ld observed, %ld older than the one before (must be 0)\n",
      links->accepted(), links->rejected(io::Rejection::late),
      links->rejected(io::Rejection::duplicate), links->rejected(io::Rejection::reordered),
      links->rejected(io::Rejection::malformed), links->rejected(io::Rejection::out_of_window),
      observed, older_acted);
  std::printf(
      "parallax_robot: servo ok %ld cycles, stopped %ld; feature gaps %ld, resumed %ld; longest "
      "time to "
      "a hold %.0f ms (bound: 250 ms watchdog + 125 ms braking)\n",
      ok_cycles, stopped_cycles, gaps, resumes, max_hold_ms);
  std::printf(
      "parallax_robot: tracking error after %.1f s, at %ld frames: max %.2f px, rms %.2f px; final "
      "feature error %.2f px\n",
      scene.sc.tracking_start_s, tracked_frames, max_track,
      n_sq ? std::sqrt(sum_sq / static_cast<double>(n_sq)) : 0.0, final_err);
  return bcap_report::close("parallax_robot", bcap, accepted_points);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  cli::Parser cli(
      "parallax_robot",
      "[--host H] [--feature-port P] [--joint-port P] [--truth-port P] [--rc8-host H] [--rc8-port "
      "P]\n"
      "       [--rate HZ] [--seed N] [--epoch-file F] [--duration S] [--timeout-ms MS] [--attempts "
      "N]\n"
      "       [--transport udp|dds] [--params FILE] | --write-params DIR [--seed N]",
      "The robot PC of the thesis's two-PC system: reads features from parallax_vision, runs the\n"
      "stereo EKF servo in a real-time loop and streams the joints to the RC8 over b-CAP\n"
      "(parallax_rc8_sim or a real controller); sends the controller's joints back to vision.");
  cli.text("--host", &o.host, "H", "parallax_vision's address (and this process's)");
  cli.integer("--feature-port", &o.feature_port, "[1, 65535]", "UDP port of the features");
  cli.integer("--joint-port", &o.joint_port, "[1, 65535]",
              "UDP port parallax_vision reads the joint state on");
  cli.integer("--truth-port", &o.truth_port, "[1, 65535]",
              "UDP port of the exact pixels, for the report");
  cli.text("--rc8-host", &o.rc8_host, "H", "the controller's address");
  cli.integer("--rc8-port", &o.rc8_port, "[1, 65535]", "the controller's b-CAP port");
  cli.integer("--rate", &o.rate, "[125, 1000]",
              "control rate [Hz]: 125, 250, 500 or 1000 (b-CAP goes out every 8 ms)");
  cli.integer("--seed", &o.seed, "[1, 1000000]", "the scene's seed (as parallax_vision's)");
  cli.text("--epoch-file", &o.epoch_file, "F", "world time 0, shared with parallax_vision");
  cli.number("--duration", &o.duration, "[0, 600]", "s",
             "world time to run to (0: the scenario's 15 s)");
  cli.integer("--timeout-ms", &o.timeout_ms, "[1, 60000]", "b-CAP: per attempt of a request");
  cli.integer("--attempts", &o.attempts, "[1, 7]", "b-CAP: attempts per request (DENSO: 1 to 7)");
  cli.text("--transport", &o.transport, "udp|dds",
           "features in and joints out over UDP, or over ROS 2 topics on DDS (domain: "
           "ROS_DOMAIN_ID), with the twist and status published too");
  cli.text("--params", &o.params, "FILE",
           "a servo parameter file: rate, gains, watchdog, fewest points, twist limits, topics");
  cli.text("--write-params", &o.write_params, "DIR",
           "write the scene's rig calibration and servo parameters (with its goal) for "
           "parallax_servo_node to DIR, and exit");
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;
  if (o.rate != 125 && o.rate != 250 && o.rate != 500 && o.rate != 1000) {
    std::fprintf(stderr,
                 "parallax_robot: --rate %d: must be 125, 250, 500 or 1000 (a whole number of "
                 "cycles in 8 ms)\n",
                 o.rate);
    return 2;
  }
  cli::install_stop_signals();
  try {
    if (!o.write_params.empty()) return write_params(o);
    return run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "parallax_robot: %s\n", e.what());
    return 1;
  }
}
