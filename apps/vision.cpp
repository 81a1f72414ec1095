// 10 — parallax_vision: the thesis's vision PC (§5.1–5.2) as a process. It plays the
// world too: at 30 Hz it renders both cameras' images of the moving target from the arm's
// joint state that parallax_robot sends it (the controller's measured joints), detects the
// markers (HSV, thesis §5.5) and sends the stereo features over the feature channel, one frame
// after their capture (the one frame of latency of the in-process run). For the report only,
// it also sends the exact pixels of each frame on a truth port (a real lab has no such thing;
// the servo never reads it). At the end it prints the grasp error at the measured joints.
//
//   parallax_vision [--host H] [--feature-port P] [--joint-port P] [--truth-port P] [--seed N]
//                   [--epoch-file F] [--duration S] [--source SOURCE] [--target markers|apriltag]
//                   [--family F] [--tags IDS] [--record DIR] [--log-sent FILE]
//                   [--transport udp|dds] [--publish-images]
//   parallax_vision --reference [--seed N]    the same scene in one process (run_pixel_experiment)
//
// --source render (the default) renders the scene from the joints; a recorded or live stereo
// pair instead: images:DIR (DIR/cam0 and DIR/cam1 in the EuRoC layout), video:LEFT,RIGHT (each
// video's capture times from the file beside it with the extension .csv, if there is one), or
// v4l2:DEV,DEV (two cameras). Left and right frames are paired by capture time (half a frame
// period); a recording is sent at its own pace, its first frame at world time 0, each pair one
// frame period after its capture. --target apriltag finds AprilTags instead of the colour
// markers, --tags naming the four points: "0,1,2,3" the centres of those tags (the default),
// "corners:ID" one tag's corners. --record DIR writes the rendered frames as such a recording.
// --transport dds sends the features on /parallax/features and reads the joints on
// /joint_states (ROS 2 topics over DDS, lab_links.hpp); the exact pixels stay on UDP. With
// --publish-images it also publishes each rendered pair as a ROS 2 stereo camera driver would
// (sensor_msgs/Image rgb8 and CameraInfo per camera, sensor-data QoS), at the features' time.
//
// The scene: apps/lab_scene.hpp (§5.6 moving target, verged C270 rig, parallax setting).
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <parallax/io/feature_channel.hpp>
#include <parallax/vision/frame_source.hpp>
#include <parallax/vision/stereo_pairing.hpp>
#include <string>
#ifdef PARALLAX_HAVE_OPENCV
#include <parallax/vision/opencv_capture.hpp>
#endif
#ifdef PARALLAX_HAVE_APRILTAG
#include <parallax/vision/apriltag.hpp>
#endif

#include "cli.hpp"
#include "feature_csv.hpp"
#include "lab_links.hpp"
#include "lab_scene.hpp"
#include "point_finder.hpp"

namespace {

using namespace parallax;

struct Options {
  std::string host = "127.0.0.1", epoch_file, transport = "udp";
  int feature_port = 47700, joint_port = 47701, truth_port = 47702;
  int seed = 1;
  double duration = 0;  // 0: the scenario's
  bool reference = false, publish_images = false;
  std::string source = "render", target = "markers", family = "tag36h11", tags = "0,1,2,3", record,
              log_sent;
};

/// `text` split at commas.
std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t comma = text.find(',', at);
    out.push_back(text.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
    if (comma == std::string::npos) return out;
    at = comma + 1;
  }
}

vision::Image read_frame_image(const std::string& path) {
#ifdef PARALLAX_HAVE_OPENCV
  return vision::read_image(path);  // PNG, JPEG, PPM, …
#else
  return vision::read_pnm(path);
#endif
}

/// --record DIR: the rendered frames as a stereo recording in the EuRoC layout (PNG with
/// OpenCV, else PPM), times in ns of world time.
class Recorder {
 public:
  explicit Recorder(const std::string& dir) {
    for (int k = 0; k < 2; ++k) {
      const std::string cam = dir + (k == 0 ? "/cam0" : "/cam1");
      for (const std::string& d : {dir, cam, cam + "/data"})
        if (::mkdir(d.c_str(), 0755) != 0 && errno != EEXIST)
          throw std::runtime_error("--record: cannot create " + d);
      dirs_[k] = cam;
      csv_[k] = std::fopen((cam + "/data.csv").c_str(), "w");
      if (csv_[k] == nullptr)
        throw std::runtime_error("--record: cannot write " + cam + "/data.csv");
      std::fprintf(csv_[k], "#timestamp [ns],filename\n");
    }
  }
  ~Recorder() {
    for (std::FILE* f : csv_)
      if (f != nullptr) std::fclose(f);
  }
  void write(int k, std::int64_t world_ns, const vision::Image& img) {
#ifdef PARALLAX_HAVE_OPENCV
    const char* ext = "png";
#else
    const char* ext = "ppm";
#endif
    const std::string name = std::to_string(world_ns) + "." + ext;
#ifdef PARALLAX_HAVE_OPENCV
    vision::write_image(dirs_[k] + "/data/" + name, img.view());
#else
    vision::write_pnm(dirs_[k] + "/data/" + name, img.view());
#endif
    std::fprintf(csv_[k], "%lld,%s\n", static_cast<long long>(world_ns), name.c_str());
  }

 private:
  std::string dirs_[2];
  std::FILE* csv_[2] = {nullptr, nullptr};
};

/// The four image points of each image: the colour markers of the scene, or the AprilTags
/// --family and --tags name.
lab::PointFinder point_finder(const Options& o, vision::DetectorConfig markers) {
  if (o.target != "apriltag") return lab::PointFinder(vision::default_markers(), markers);
#ifdef PARALLAX_HAVE_APRILTAG
  vision::TagFamily family = vision::TagFamily::tag36h11;  // set by parse_tag_family
  if (!vision::parse_tag_family(o.family, &family))
    throw std::invalid_argument("--family: '" + o.family +
                                "' is not tag36h11, tag25h9, tag16h5 or tagStandard41h12");
  if (o.tags.rfind("corners:", 0) == 0)
    return lab::PointFinder(family, vision::TagTarget<4>::corners(std::stoi(o.tags.substr(8))));
  const std::vector<std::string> ids = split(o.tags);
  if (ids.size() != 4) throw std::invalid_argument("--tags: four tag ids, or corners:ID");
  return lab::PointFinder(
      family, vision::TagTarget<4>::centres(
                  {std::stoi(ids[0]), std::stoi(ids[1]), std::stoi(ids[2]), std::stoi(ids[3])}));
#else
  throw std::invalid_argument(
      "--target apriltag needs the AprilTag component, which this build does not have "
      "(Debian: libapriltag-dev)");
#endif
}

/// The two cameras of --source (not render).
struct StereoSource {
  std::unique_ptr<vision::FrameSource> left, right;
  bool live = false;
};

StereoSource open_source(const std::string& spec) {
  StereoSource s;
  const std::size_t colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : spec.substr(colon + 1);
  if (kind == "images" && !rest.empty()) {
    s.left = std::make_unique<vision::ImageSequence>(rest + "/cam0", read_frame_image);
    s.right = std::make_unique<vision::ImageSequence>(rest + "/cam1", read_frame_image);
    return s;
  }
  const std::vector<std::string> two = split(rest);
  if ((kind == "video" || kind == "v4l2") && (two.size() != 2 || two[0].empty() || two[1].empty()))
    throw std::invalid_argument("--source " + kind + ": two " +
                                (kind == "video" ? "files" : "devices") + ", comma-separated");
#ifdef PARALLAX_HAVE_OPENCV
  if (kind == "video") {
    for (int k = 0; k < 2; ++k) {
      const std::string& v = two[static_cast<std::size_t>(k)];
      const std::size_t dot = v.rfind('.');
      const std::string times = (dot == std::string::npos ? v : v.substr(0, dot)) + ".csv";
      struct stat st;
      auto src = vision::VideoSource::file(v, ::stat(times.c_str(), &st) == 0 ? times : "");
      (k == 0 ? s.left : s.right) = std::move(src);
    }
    return s;
  }
  if (kind == "v4l2") {
    s.left = vision::VideoSource::device(two[0]);
    s.right = vision::VideoSource::device(two[1]);
    s.live = true;
    return s;
  }
#else
  if (kind == "video" || kind == "v4l2")
    throw std::invalid_argument("--source " + kind +
                                " needs the OpenCV component, which this build does not have "
                                "(Debian: libopencv-dev)");
#endif
  throw std::invalid_argument("--source: '" + spec +
                              "' is not render, images:DIR, video:LEFT,RIGHT or v4l2:DEV,DEV");
}

/// The measured joint state parallax_robot sends: the newest one, read without waiting.
struct JointsIn {
  lab::VisionLinks& links;
  thesis::ArmModel::Joints q;
  bool have = false;
  long packets = 0;
  /// Reads every state waiting; keeps the last valid 6-joint one.
  void drain() {
    double a[6];
    if (const int n = links.drain_joints(a); n > 0) {
      for (int i = 0; i < 6; ++i) q(i) = a[i];
      have = true;
      packets += n;
    }
  }
};

/// Every 30th frame: a type or QoS mismatch on the links, said once each time it changes.
void report_links(const lab::VisionLinks& links, long frame, std::string& last) {
  if (frame % 30 != 0) return;
  std::string p = links.problems();
  if (p == last) return;
  std::printf("parallax_vision: links: %s\n", p.empty() ? "no mismatch" : p.c_str());
  std::fflush(stdout);
  last = std::move(p);
}

double grasp_error_mm(const lab::Scene& scene, const thesis::ArmModel::Joints& q, double t) {
  const Pose<double> w_T_s = scene.arm.arm.forward(q) * scene.arm.flange_T_sensor;
  const Pose<double> s_T_target = w_T_s.inverse(Eigen::Isometry) * scene.w_T_target(t);
  return (s_T_target.inverse(Eigen::Isometry).translation() - scene.sc.target_T_grasp.translation())
             .norm() *
         1000;
}

int run_reference(const Options& o) {
  const thesis::PixelRun r = thesis::run_pixel_experiment(
      thesis::Setting::parallax, thesis::Task::moving, thesis::Camera::verged, thesis::Ekf::id,
      thesis::Feed::pixels, static_cast<unsigned>(o.seed));
  const thesis::Metrics& m = r.run.metrics;
  std::printf(
      "parallax_vision (in-process reference, seed %d): grasp error %.2f mm (%s); max tracking "
      "error "
      "after 0.5 s %.2f px; rms %.2f px; first within 5 px at %.2f s\n",
      o.seed, m.grasp_error_mm, m.grasped ? "grasped" : "NOT grasped",
      m.max_tracking_error_after_start_px, m.rms_tracking_error_px, m.convergence_time_s);
  return 0;
}

int run_vision(const Options& o) {
  const lab::Scene scene(static_cast<unsigned>(o.seed));
  const double duration = o.duration > 0 ? o.duration : scene.sc.duration;
  thesis::RenderConfig render = scene.px.render;
  render.seed = static_cast<unsigned>(o.seed);
  vision::DetectorConfig detector;
  detector.method = scene.px.method;
  thesis::PixelFrontEnd front_end(
      scene.cam.camera, thesis::square_markers(scene.px.target_side, scene.px.marker_radius),
      render, detector);
  const std::unique_ptr<lab::VisionLinks> links =
      lab::vision_links(o.transport, o.host, o.feature_port, o.joint_port, o.publish_images,
                        &scene.cam.camera, &scene.cam.camera);
  JointsIn joints{*links, scene.arm.q0};
  io::FeatureSender truth(o.host, static_cast<std::uint16_t>(o.truth_port));
  std::unique_ptr<Recorder> recorder;
  if (!o.record.empty()) recorder = std::make_unique<Recorder>(o.record);
  lab::FeatureCsv sent(o.log_sent, "--log-sent", "capture_world_ns");  // world time
  const std::int64_t epoch = lab::world_epoch_ns(o.epoch_file, 500'000'000);
  long frames = 0, lost_points = 0;
  io::framed::StereoPixels held, held_truth;
  bool holding = false;
  std::string link_problems;
  io::PeriodicLoop loop(static_cast<std::int64_t>(std::llround(1e9 / scene.cam.frame_rate)));
  // Start on the world's frame grid: frame k at epoch + k / 30 s.
  while (io::monotonic_ns() < epoch - loop.period_ns() && !cli::stop_requested()) {
    timespec ts{0, 10'000'000};
    nanosleep(&ts, nullptr);
  }
  std::printf("parallax_vision: rendering at %.0f Hz, seed %d, world time %.2f s\n",
              scene.cam.frame_rate, o.seed, 1e-9 * static_cast<double>(io::monotonic_ns() - epoch));
  std::fflush(stdout);
  loop.start();
  double t = 0;
  while (!cli::stop_requested()) {
    const std::int64_t now = loop.wait();
    t = 1e-9 * static_cast<double>(now - epoch);
    if (t > duration) break;
    if (holding) {  // the frame captured one period ago: one frame of latency
      links->send_features(held, now);
      links->send_images();  // --publish-images: the same frame's images
      sent.write(held, epoch);
      (void)truth.send(held_truth, now);
      holding = false;
    }
    joints.drain();  // the newest measured joints
    report_links(*links, frames, link_problems);
    if (t < 0) continue;  // before world time 0
    const Pose<double> w_T_s = scene.arm.arm.forward(joints.q) * scene.arm.flange_T_sensor;
    const Pose<double> s_T_target = w_T_s.inverse(Eigen::Isometry) * scene.w_T_target(t);
    const Pose<double> c_T_t[2] = {scene.true_rig.left_T_sensor * s_T_target,
                                   scene.true_rig.right_T_sensor * s_T_target};
    double px[16];
    bool found[8];
    front_end.measure(t, c_T_t, 2, 4, px, found);
    if (recorder)
      for (int k = 0; k < 2; ++k) recorder->write(k, now - epoch, front_end.image(k));
    links->stage_images(front_end.image(0).view(), front_end.image(1).view(), now);
    Eigen::Matrix<double, 16, 1> exact;
    std::array<bool, 8> visible;
    sim::detail::view<16, true>(scene.cam, scene.true_rig, s_T_target, scene.sc.target_points,
                                exact, visible);
    held = {};
    held_truth = {};
    held.count = held_truth.count = 4;
    held.capture_ns = held_truth.capture_ns = static_cast<std::uint64_t>(now);
    for (std::size_t i = 0; i < 4; ++i) {
      for (std::size_t c = 0; c < 4; ++c) {
        const double v = px[4 * i + c];
        held.px[i][c] = std::isfinite(v) ? v : 0.0;
        held_truth.px[i][c] = std::isfinite(exact(static_cast<int>(4 * i + c)))
                                  ? exact(static_cast<int>(4 * i + c))
                                  : 0.0;
      }
      held.left_valid[i] = found[2 * i] && std::isfinite(px[4 * i]) && std::isfinite(px[4 * i + 1]);
      held.right_valid[i] =
          found[2 * i + 1] && std::isfinite(px[4 * i + 2]) && std::isfinite(px[4 * i + 3]);
      held_truth.left_valid[i] = visible[2 * i];
      held_truth.right_valid[i] = visible[2 * i + 1];
      lost_points += !held.left_valid[i] + !held.right_valid[i];
    }
    holding = true;
    ++frames;
  }
  const double err = grasp_error_mm(scene, joints.q, std::min(t, duration));
  const bool grasped = joints.have && err < scene.sc.grasp_tolerance_mm;
  const thesis::FrontEndStats& fs = front_end.stats();
  std::printf(
      "parallax_vision: %ld frames rendered and detected (%ld image points not found, detection "
      "error "
      "mean %.3f px), %ld joint states received\n",
      frames, lost_points, fs.mean_error_px, joints.packets);
  std::printf(
      "parallax_vision: at t = %.2f s the measured joints put the sensor %.2f mm from the grasp "
      "pose: %s\n",
      std::min(t, duration), err, grasped ? "grasped" : "NOT grasped");
  return cli::exit_code(0);
}

/// --source other than render: a recorded or live stereo pair, paired by time, its points
/// found in each image and sent as the renderer's are.
int run_replay(const Options& o) {
  const lab::Scene scene(static_cast<unsigned>(o.seed));
  StereoSource src = open_source(o.source);
  vision::DetectorConfig detector;
  detector.method = scene.px.method;
  lab::PointFinder finder = point_finder(o, detector);
  const std::unique_ptr<lab::VisionLinks> links =
      lab::vision_links(o.transport, o.host, o.feature_port, o.joint_port);
  JointsIn joints{*links, scene.arm.q0};
  lab::FeatureCsv sent(o.log_sent, "--log-sent", "capture_world_ns");  // world time
  const std::int64_t epoch = lab::world_epoch_ns(o.epoch_file, 500'000'000);
  const std::int64_t period = static_cast<std::int64_t>(std::llround(1e9 / scene.cam.frame_rate));
  auto pairer = vision::StereoPairer<vision::Frame>::for_frame_rate(scene.cam.frame_rate);
  long pairs_sent = 0, lost_points = 0;
  bool failed = false;
  auto pull = [&](vision::FrameSource& s, vision::Frame& f) {
    const vision::SourceStatus st = s.next(f);
    if (st == vision::SourceStatus::failed) {
      std::fprintf(stderr, "parallax_vision: %s\n", s.error().c_str());
      failed = true;
    }
    return st == vision::SourceStatus::ok;
  };
  std::printf("parallax_vision: %s, %s, frames paired within %.1f ms\n", o.source.c_str(),
              o.target == "apriltag" ? "AprilTags" : "colour markers",
              1e-6 * static_cast<double>(pairer.tolerance_ns()));
  std::fflush(stdout);
  vision::Frame fl, fr;
  bool more_l = pull(*src.left, fl), more_r = pull(*src.right, fr);
  bool have_first = false;
  std::int64_t first_ns = 0;
  std::int64_t find_sum_ns = 0, find_max_ns = 0, latency_sum_ns = 0, latency_max_ns = 0;
  double t = 0;
  const double duration = o.duration > 0 ? o.duration : 1e9;
  while ((more_l || more_r) && !failed && !cli::stop_requested() && t <= duration) {
    const bool take_left = !more_r || (more_l && fl.capture_ns <= fr.capture_ns);
    if (take_left) {
      const std::int64_t c = fl.capture_ns;
      pairer.push(vision::Side::left, c, std::move(fl));
      more_l = pull(*src.left, fl);
    } else {
      const std::int64_t c = fr.capture_ns;
      pairer.push(vision::Side::right, c, std::move(fr));
      more_r = pull(*src.right, fr);
    }
    vision::StereoPair<vision::Frame> pair;
    while (pairer.pop(pair)) {
      double uv[2][4][2];
      bool found[2][4];
      const std::int64_t t_pair = io::monotonic_ns();
      const bool ok_l = finder.find(pair.left.image.view(), uv[0], found[0]);
      const bool ok_r = finder.find(pair.right.image.view(), uv[1], found[1]);
      const std::int64_t find_ns = io::monotonic_ns() - t_pair;
      find_sum_ns += find_ns;
      find_max_ns = std::max(find_max_ns, find_ns);
      // A recording keeps its own pace, its first pair at world time 0, sent a frame after its
      // capture (the renderer's latency); a live pair is sent now, at its driver's time.
      std::int64_t capture = pair.capture_ns, send_at = io::monotonic_ns();
      if (!src.live) {
        if (!have_first) {
          first_ns = pair.capture_ns;
          have_first = true;
        }
        capture = epoch + (pair.capture_ns - first_ns);
        send_at = capture + period;
        t = 1e-9 * static_cast<double>(capture - epoch);
        if (t > duration) break;
      }
      io::framed::StereoPixels m{};
      m.count = 4;
      m.capture_ns = static_cast<std::uint64_t>(capture);
      for (std::size_t i = 0; i < 4; ++i) {
        for (int k = 0; k < 2; ++k) {
          const bool f = (k == 0 ? ok_l : ok_r) && found[k][i] && std::isfinite(uv[k][i][0]) &&
                         std::isfinite(uv[k][i][1]);
          m.px[i][2 * k] = f ? uv[k][i][0] : 0.0;
          m.px[i][2 * k + 1] = f ? uv[k][i][1] : 0.0;
          (k == 0 ? m.left_valid[i] : m.right_valid[i]) = f;
          lost_points += !f;
        }
      }
      while (!cli::stop_requested()) {  // to the pair's send time, reading joints meanwhile
        joints.drain();
        const std::int64_t left_ns = send_at - io::monotonic_ns();
        if (left_ns <= 0) break;
        timespec ts{0, static_cast<long>(std::min<std::int64_t>(left_ns, 5'000'000))};
        nanosleep(&ts, nullptr);
      }
      const std::int64_t sent_at = io::monotonic_ns();
      links->send_features(m, sent_at);
      sent.write(m, epoch);
      ++pairs_sent;
      if (src.live) {  // capture (the driver's clock) to the wire
        const std::int64_t lat = sent_at - capture;
        latency_sum_ns += lat;
        latency_max_ns = std::max(latency_max_ns, lat);
      }
    }
  }
  joints.drain();
  const vision::PairingStats& ps = pairer.stats();
  std::printf(
      "parallax_vision: %ld pairs sent (%ld left and %ld right frames unpaired, skew mean %.2f ms, "
      "max %.2f ms), %ld image points not found, %ld joint states received\n",
      pairs_sent, ps.dropped_left, ps.dropped_right, 1e-6 * ps.mean_skew_ns(),
      1e-6 * static_cast<double>(ps.max_skew_ns), lost_points, joints.packets);
  if (pairs_sent > 0) {
    const double n = static_cast<double>(pairs_sent);
    std::printf("parallax_vision: finding the points of a pair took mean %.2f ms, max %.2f ms\n",
                1e-6 * static_cast<double>(find_sum_ns) / n,
                1e-6 * static_cast<double>(find_max_ns));
    if (src.live)
      std::printf("parallax_vision: capture to the wire: mean %.2f ms, max %.2f ms\n",
                  1e-6 * static_cast<double>(latency_sum_ns) / n,
                  1e-6 * static_cast<double>(latency_max_ns));
  }
  if (joints.have && !src.live) {
    const double err = grasp_error_mm(scene, joints.q, t);
    std::printf(
        "parallax_vision: at t = %.2f s the measured joints put the sensor %.2f mm from the grasp "
        "pose: %s\n",
        t, err, err < scene.sc.grasp_tolerance_mm ? "grasped" : "NOT grasped");
  }
  if (failed) return 1;
  return cli::exit_code(0);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  cli::Parser cli(
      "parallax_vision",
      "[--host H] [--feature-port P] [--joint-port P] [--truth-port P] [--seed N] [--epoch-file "
      "F]\n"
      "       [--duration S] [--source SOURCE] [--target markers|apriltag] [--family F] [--tags "
      "IDS]\n"
      "       [--record DIR] [--log-sent FILE] [--transport udp|dds] | --reference [--seed N]",
      "The vision PC of the thesis's two-PC system: renders the §5.6 moving target at 30 Hz\n"
      "from the joint state it is sent, detects the markers and sends the features to\n"
      "parallax_robot. --reference runs the same scene in one process instead.");
  cli.text("--host", &o.host, "H", "parallax_robot's address (and this process's)");
  cli.integer("--feature-port", &o.feature_port, "[1, 65535]",
              "UDP port parallax_robot reads features on");
  cli.integer("--joint-port", &o.joint_port, "[1, 65535]",
              "UDP port this process reads the joint state on");
  cli.integer("--truth-port", &o.truth_port, "[1, 65535]",
              "UDP port of the exact pixels, for the report");
  cli.integer("--seed", &o.seed, "[1, 1000000]", "the target's motion and the image noise");
  cli.text("--epoch-file", &o.epoch_file, "F", "world time 0, shared with a restarted process");
  cli.number("--duration", &o.duration, "[0, 600]", "s",
             "world time to run to (0: the scenario's 15 s; from a recording, all of it)");
  cli.flag("--reference", &o.reference,
           "run the in-process simulation of the same scene and print it");
  cli.text("--source", &o.source, "SOURCE",
           "render (default), images:DIR (DIR/cam0, DIR/cam1, EuRoC layout), video:LEFT,RIGHT or "
           "v4l2:DEV,DEV");
  cli.choice("--target", &o.target, {"markers", "apriltag"},
             "colour markers (default) or AprilTags (not with render)");
  cli.text("--family", &o.family, "F", "AprilTag family (tag36h11)");
  cli.text("--tags", &o.tags, "IDS",
           "the four points: 'A,B,C,D' the centres of those tags (0,1,2,3), or 'corners:ID'");
  cli.text("--record", &o.record, "DIR", "write the rendered frames to DIR as a recording");
  cli.text("--log-sent", &o.log_sent, "FILE", "write every feature message sent to FILE (CSV)");
  cli.text("--transport", &o.transport, "udp|dds",
           "features out and joints in over UDP, or over ROS 2 topics on DDS (domain: "
           "ROS_DOMAIN_ID)");
  cli.flag("--publish-images", &o.publish_images,
           "with --transport dds and --source render: also publish each frame pair's images "
           "and camera_info (/left/image_raw, /left/camera_info, /right/...), as a ROS 2 stereo "
           "camera driver does");
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;
  if (o.source == "render" && o.target != "markers") {
    std::fprintf(stderr,
                 "parallax_vision: the rendered scene has colour markers: --target "
                 "apriltag needs a recorded or live --source\n");
    return 2;
  }
  if (o.publish_images && (o.source != "render" || o.transport != "dds")) {
    std::fprintf(stderr,
                 "parallax_vision: --publish-images publishes the rendered frames over DDS: only "
                 "with --source render and --transport dds\n");
    return 2;
  }
  if (o.source != "render" && !o.record.empty()) {
    std::fprintf(stderr,
                 "parallax_vision: --record writes rendered frames: only with --source "
                 "render\n");
    return 2;
  }
  cli::install_stop_signals();
  try {
    if (o.reference) return run_reference(o);
    return o.source == "render" ? run_vision(o) : run_replay(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "parallax_vision: %s\n", e.what());
    return 1;
  }
}
