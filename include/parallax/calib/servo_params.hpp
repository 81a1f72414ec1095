/// @file
/// The servo parameter file: one YAML file for everything that moves the arm — the control
/// rate and watchdog, the law and its gains, the filter, the twist limits, the stereo rig's
/// calibration — and the ROS 2 topics and frame it speaks on. Part of the component
/// `parallax::calib` (yaml-cpp). Docs: docs/ros2.md, "The servo parameter file".
///
/// No default for anything: every key of every section the program reads must be there, and
/// every key there must be known. A missing key, an unknown key, a value of the wrong kind or
/// out of its range throws `FileError` naming the file, the key and the problem, and nothing
/// is half-loaded. A program that does not read a section (parallax_robot servos the simulated
/// scene's rig, so it reads no `rig`) says so in `ServoParamSections`, and the section is then
/// refused if present, so a file never holds a value that is silently ignored.
///
/// ```yaml
/// parallax_servo_params: 1          # the format's version
/// control:
///   rate_hz: 1000                   # control rate [Hz], 1 … 10000
///   stale_timeout_s: 0.25           # features older than this stop the arm [s], (0, 10]
///   min_points: 3                   # fewest points in both images to go on, 3 … 8
/// law:
///   kind: proportional_integral     # proportional | proportional_integral
///   gain: 0.8                       # λ [1/s], (0, 100]
///   integral_gain: 0.05             # [1/s²], [0, 100]; only with proportional_integral
/// filter:
///   kind: ekf_coordinated_turn      # none | kf_constant_velocity | ekf_coordinated_turn
///   # with a filter (not none): the noise, in pixels of the left camera
///   measurement_sigma_px: 5         # σ of each measured coordinate [px], (0, 1000]
///   initial_variance_px2: 100       # P0 of the states a measurement does not set, (0, 1e8]
///   max_missing_frames: 15          # frames a point may go unseen before it is lost, 0 … 1000
///   # kf_constant_velocity:  acceleration_px: 100        σ of the acceleration [px/s²]
///   # ekf_coordinated_turn:  linear_acceleration_px: 50  σ_a [px/s²], (0, 1e6]
///   #                        angular_acceleration: 2     σ_α [rad/s²], (0, 1000]
/// limits:
///   max_linear_speed: 0.25          # [m/s], (0, 10]
///   max_angular_speed: 1.0          # [rad/s], (0, 100]
///   max_linear_acceleration: 1.0    # [m/s²], (0, +inf]: .inf says "unlimited"
///   max_angular_acceleration: 4.0   # [rad/s²], (0, +inf]
/// rig:
///   calibration: stereo.yaml        # calib::load_stereo's file, relative to this file
/// topics:                           # ROS 2 names (absolute)
///   twist: /parallax/twist
///   status: /parallax/status
///   features: /parallax/features
///   joint_states: /joint_states
/// frames:
///   twist: parallax_sensor          # the twist's header.frame_id
/// goal:                             # only for a program that reads it (ServoParamSections)
///   desired_px:                     # s*: per point [u_left, v_left, u_right, v_right] [px]
///     - [150.2, 110.9, 170.3, 111.0]  # 3 … 8 points
/// input:                            # only for a program that reads it (ServoParamSections)
///   kind: images                    # features: parallax_msgs/StereoPixels on topics.features
///                                   # images: each camera's sensor_msgs/Image and CameraInfo
///   # images only:
///   pairing_tolerance_s: 0.0167     # largest |t_left − t_right| of a stereo pair [s], (0, 1]
///   target: markers                 # markers | apriltag: what the images show
///   markers: default                # markers: the colour markers in point order, default
///                                   # (the lab scene's) or a marker file
///                                   # (vision/marker_file.hpp), relative to this file
///   # apriltag:  family: tag36h11   # tag36h11 | tag25h9 | tag16h5 | tagStandard41h12
///   #            tags: [0, 1, 2, 3] # the points: the centres of 3 … 8 tags, in order; or
///   #                               # one id, that tag's four corners
/// # and with input.kind images, four more topics:
/// #   left_image: /left/image_raw, right_image: /right/image_raw,
/// #   left_camera_info: /left/camera_info, right_camera_info: /right/camera_info
/// output:                           # only for a program that reads it (ServoParamSections)
///   kind: joint_velocities          # twist: the twist on topics.twist alone (MoveIt Servo's
///                                   # input); joint_velocities: also the joints' velocities
///                                   # [rad/s] on topics.joint_commands (ros2_control)
///   # joint_velocities only:
///   robot: denso_vp6242             # denso_vp6242 or a URDF file, relative to this file
///   base_link: base_link            # a URDF's chain (with a URDF only)
///   tip_link: tool0
///   joint_names: [joint_1, joint_2, joint_3, joint_4, joint_5, joint_6]
///                                   # the command's order, read by name from joint_states
///   flange_T_sensor: [0, 0, 0.1, 0, 0, 0, 1]  # the sensor frame in the flange (tip) frame:
///                                   # x y z [m], then a unit quaternion qx qy qz qw
///   damping: 0.01                   # μ of the Jacobian's damped least squares, (0, 1],
///                                   # ramping in below σ_min = 2μ (robot/joint_space.hpp)
///   joint_state_timeout_s: 0.1      # a joint state older than this stops the arm, (0, 10]
/// # and with output.kind joint_velocities, one more topic:
/// #   joint_commands: /forward_velocity_controller/commands
/// ```
#pragma once

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "parallax/calib/files.hpp"
#include "parallax/ros2/names.hpp"
#include "parallax/vision/color.hpp"
#include "parallax/vision/marker_file.hpp"

namespace parallax::calib {

/// Which optional sections a program reads (the others always are).
struct ServoParamSections {
  bool rig = true;      ///< false: the program has its own rig; a `rig` section is refused
  bool goal = false;    ///< true: the program takes s* from the file; else `goal` is refused
  bool input = false;   ///< true: the program takes its input kind from the file (`input`)
  bool output = false;  ///< true: the program takes its output kind from the file (`output`)
};

/// The values of a servo parameter file (see the file comment for the keys and ranges).
struct ServoParams {
  double rate_hz = 0;
  double stale_timeout_s = 0;
  int min_points = 0;

  enum class Law { proportional, proportional_integral };
  Law law = Law::proportional;
  double gain = 0;
  double integral_gain = 0;  ///< 0 with the proportional law

  enum class Filter { none, kf_constant_velocity, ekf_coordinated_turn };
  Filter filter = Filter::none;
  /// The filter's noise (not with `none`): pixels of the left camera.
  double measurement_sigma_px = 0, initial_variance_px2 = 0;
  int max_missing_frames = 0;
  double acceleration_px = 0;                                   ///< kf_constant_velocity
  double linear_acceleration_px = 0, angular_acceleration = 0;  ///< ekf_coordinated_turn

  double max_linear_speed = 0, max_angular_speed = 0;
  double max_linear_acceleration = 0, max_angular_acceleration = 0;

  bool has_rig = false;
  StereoCalibration rig;  ///< when `has_rig`
  std::string rig_file;   ///< the calibration file as resolved

  struct Topics {
    std::string twist, status, features, joint_states;
    /// With `Input::images` only.
    std::string left_image, right_image, left_camera_info, right_camera_info;
    std::string joint_commands;  ///< with `Output::joint_velocities` only
  } topics;

  /// What the servo sends: `none` when the program reads no `output` section.
  enum class Output { none, twist, joint_velocities };
  Output output = Output::none;
  /// With `Output::joint_velocities`: the robot ("denso_vp6242", or a URDF file as resolved)
  /// and a URDF's chain, the joints in the command's order, the sensor in the flange frame,
  /// the inverse's damping and the joint state's timeout [s].
  std::string robot, base_link, tip_link;
  std::vector<std::string> joint_names;
  Pose<double> flange_T_sensor = Pose<double>::Identity();
  double damping = 0, joint_state_timeout_s = 0;

  /// What the servo reads: `none` when the program reads no `input` section.
  enum class Input { none, features, images };
  Input input = Input::none;
  /// With `Input::images`: the marker colours in point order, and the file they came from
  /// ("default": `vision::default_markers()`).
  enum class Target { markers, apriltag };
  Target target = Target::markers;
  std::vector<vision::MarkerColor> markers;  ///< with Target::markers
  std::string markers_file;
  /// With Target::apriltag: the family, and the points: the centres of `tag_ids` in order,
  /// or (`tag_corners_of` ≥ 0) that tag's four corners in the AprilTag library's order.
  std::string tag_family;
  std::vector<int> tag_ids;
  int tag_corners_of = -1;
  double pairing_tolerance_s = 0;  ///< with `Input::images` [s]
  std::string twist_frame;

  /// s* per point: u_left, v_left, u_right, v_right [px] (when the program reads `goal`).
  std::vector<std::array<double, 4>> desired_px;
};

constexpr const char* to_string(ServoParams::Law l) noexcept {
  return l == ServoParams::Law::proportional ? "proportional" : "proportional_integral";
}
constexpr const char* to_string(ServoParams::Filter f) noexcept {
  switch (f) {
    case ServoParams::Filter::none:
      return "none";
    case ServoParams::Filter::kf_constant_velocity:
      return "kf_constant_velocity";
    case ServoParams::Filter::ekf_coordinated_turn:
      return "ekf_coordinated_turn";
  }
  return "unknown";
}

namespace detail {

/// The mapping `key` of `root`, every one of its keys in `known` (else "unknown key").
inline YAML::Node section(const YAML::Node& root, const std::string& path, const std::string& key,
                          const std::vector<std::string>& known) {
  const YAML::Node n = need(root, path, key);
  if (n.IsNull()) return YAML::Node(YAML::NodeType::Map);  // "key:" alone: each key missing
  if (!n.IsMap()) fail(path, key, "not a mapping of keys");
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    for (const std::string& c : known) ok = ok || c == k;
    if (!ok) {
      std::string list;
      for (const std::string& c : known) list += (list.empty() ? "" : ", ") + c;
      fail(path, key + "." + k, "unknown key (" + key + " has: " + list + ")");
    }
  }
  return n;
}

/// `v` with the fewest digits that read back as `v` ("0.8", not "0.80000000000000004").
/// `file` relative to the directory of the file at `path` (unless absolute).
inline std::string beside(const std::string& path, const std::string& file) {
  if (file.empty() || file.front() == '/') return file;
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? file : path.substr(0, slash + 1) + file;
}

inline std::string shortest(double v) {
  char buf[32];
  if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

inline double in_range(const YAML::Node& sec, const std::string& path, const std::string& key,
                       const std::string& name, double lo, bool lo_open, double hi) {
  const YAML::Node n = sec[name];
  if (!n) fail(path, key + "." + name, "missing");
  const double v = number(n, path, key + "." + name);
  if (std::isnan(v) || (lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi))
    fail(path, key + "." + name,
         std::string("must be in ") + (lo_open ? "(" : "[") + shortest(lo) + ", " + shortest(hi) +
             "], got " + shortest(v));
  return v;
}

inline std::string word(const YAML::Node& sec, const std::string& path, const std::string& key) {
  if (!sec || !sec.IsScalar()) fail(path, key, sec ? "not a word" : "missing");
  return sec.Scalar();
}

}  // namespace detail

/// Reads a servo parameter file (see the file comment); throws `FileError` on any problem.
inline ServoParams load_servo_params(const std::string& path, ServoParamSections read = {}) {
  using detail::fail;
  const YAML::Node root = detail::parse(path);
  std::vector<std::string> top = {
      "parallax_servo_params", "control", "law", "filter", "limits", "topics", "frames"};
  if (read.rig) top.push_back("rig");
  if (read.goal) top.push_back("goal");
  if (read.input) top.push_back("input");
  if (read.output) top.push_back("output");
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    for (const std::string& c : top) ok = ok || c == k;
    if (!ok) {
      if (k == "rig") fail(path, k, "this program takes no rig section (it has its own rig)");
      if (k == "goal") fail(path, k, "this program takes no goal section (it has its own goal)");
      if (k == "input")
        fail(path, k, "this program takes no input section (it reads features only)");
      if (k == "output")
        fail(path, k, "this program takes no output section (it drives its own robot)");
      std::string list;
      for (const std::string& c : top) list += (list.empty() ? "" : ", ") + c;
      fail(path, k, "unknown key (the file has: " + list + ")");
    }
  }
  const YAML::Node version = detail::need(root, path, "parallax_servo_params");
  if (!version.IsScalar() || version.Scalar() != "1")
    fail(path, "parallax_servo_params",
         "this is version 1 of the format, got '" +
             (version.IsScalar() ? version.Scalar() : std::string("(not a scalar)")) + "'");

  ServoParams p;
  const YAML::Node control =
      detail::section(root, path, "control", {"rate_hz", "stale_timeout_s", "min_points"});
  p.rate_hz = detail::in_range(control, path, "control", "rate_hz", 1, false, 10000);
  p.stale_timeout_s = detail::in_range(control, path, "control", "stale_timeout_s", 0, true, 10);
  const double mp = detail::in_range(control, path, "control", "min_points", 3, false, 8);
  if (mp != std::floor(mp))
    fail(path, "control.min_points", "not a whole number: " + detail::shortest(mp));
  p.min_points = static_cast<int>(mp);

  const YAML::Node law = detail::section(root, path, "law", {"kind", "gain", "integral_gain"});
  const std::string kind = detail::word(law["kind"], path, "law.kind");
  if (kind == "proportional")
    p.law = ServoParams::Law::proportional;
  else if (kind == "proportional_integral")
    p.law = ServoParams::Law::proportional_integral;
  else
    fail(path, "law.kind", "'" + kind + "' is not proportional or proportional_integral");
  p.gain = detail::in_range(law, path, "law", "gain", 0, true, 100);
  if (p.law == ServoParams::Law::proportional_integral)
    p.integral_gain = detail::in_range(law, path, "law", "integral_gain", 0, false, 100);
  else if (law["integral_gain"])
    fail(path, "law.integral_gain", "only with law.kind proportional_integral");

  const YAML::Node filter_node = detail::need(root, path, "filter");
  const std::string fk = detail::word(filter_node["kind"], path, "filter.kind");
  if (fk == "none")
    p.filter = ServoParams::Filter::none;
  else if (fk == "kf_constant_velocity")
    p.filter = ServoParams::Filter::kf_constant_velocity;
  else if (fk == "ekf_coordinated_turn")
    p.filter = ServoParams::Filter::ekf_coordinated_turn;
  else
    fail(path, "filter.kind",
         "'" + fk + "' is not none, kf_constant_velocity or ekf_coordinated_turn");
  {
    std::vector<std::string> keys = {"kind"};
    if (p.filter != ServoParams::Filter::none)
      keys.insert(keys.end(),
                  {"measurement_sigma_px", "initial_variance_px2", "max_missing_frames"});
    if (p.filter == ServoParams::Filter::kf_constant_velocity) keys.push_back("acceleration_px");
    if (p.filter == ServoParams::Filter::ekf_coordinated_turn)
      keys.insert(keys.end(), {"linear_acceleration_px", "angular_acceleration"});
    const YAML::Node f = detail::section(root, path, "filter", keys);
    if (p.filter != ServoParams::Filter::none) {
      p.measurement_sigma_px =
          detail::in_range(f, path, "filter", "measurement_sigma_px", 0, true, 1000);
      p.initial_variance_px2 =
          detail::in_range(f, path, "filter", "initial_variance_px2", 0, true, 1e8);
      const double mm = detail::in_range(f, path, "filter", "max_missing_frames", 0, false, 1000);
      if (mm != std::floor(mm))
        fail(path, "filter.max_missing_frames", "not a whole number: " + detail::shortest(mm));
      p.max_missing_frames = static_cast<int>(mm);
    }
    if (p.filter == ServoParams::Filter::kf_constant_velocity)
      p.acceleration_px = detail::in_range(f, path, "filter", "acceleration_px", 0, true, 1e6);
    if (p.filter == ServoParams::Filter::ekf_coordinated_turn) {
      p.linear_acceleration_px =
          detail::in_range(f, path, "filter", "linear_acceleration_px", 0, true, 1e6);
      p.angular_acceleration =
          detail::in_range(f, path, "filter", "angular_acceleration", 0, true, 1000);
    }
  }

  const YAML::Node limits =
      detail::section(root, path, "limits",
                      {"max_linear_speed", "max_angular_speed", "max_linear_acceleration",
                       "max_angular_acceleration"});
  p.max_linear_speed = detail::in_range(limits, path, "limits", "max_linear_speed", 0, true, 10);
  p.max_angular_speed = detail::in_range(limits, path, "limits", "max_angular_speed", 0, true, 100);
  p.max_linear_acceleration =
      detail::in_range(limits, path, "limits", "max_linear_acceleration", 0, true, INFINITY);
  p.max_angular_acceleration =
      detail::in_range(limits, path, "limits", "max_angular_acceleration", 0, true, INFINITY);

  if (read.rig) {
    const YAML::Node rig = detail::section(root, path, "rig", {"calibration"});
    const std::string file =
        detail::beside(path, detail::word(rig["calibration"], path, "rig.calibration"));
    try {
      p.rig = load_stereo(file);
    } catch (const FileError& e) {
      fail(path, "rig.calibration", std::string("the calibration cannot be read: ") + e.what());
    }
    p.rig_file = file;
    p.has_rig = true;
  }

  if (read.input) {
    const YAML::Node input = detail::need(root, path, "input");
    const std::string ik = detail::word(input["kind"], path, "input.kind");
    if (ik == "features")
      p.input = ServoParams::Input::features;
    else if (ik == "images")
      p.input = ServoParams::Input::images;
    else
      fail(path, "input.kind", "'" + ik + "' is not features or images");
    if (p.input == ServoParams::Input::features) {
      (void)detail::section(root, path, "input", {"kind"});
    } else {
      const YAML::Node target = input["target"];
      const std::string tk = detail::word(target, path, "input.target");
      if (tk != "markers" && tk != "apriltag")
        fail(path, "input.target", "'" + tk + "' is not markers or apriltag");
      p.target = tk == "markers" ? ServoParams::Target::markers : ServoParams::Target::apriltag;
      std::vector<std::string> keys = {"kind", "target", "pairing_tolerance_s"};
      if (p.target == ServoParams::Target::markers)
        keys.push_back("markers");
      else
        keys.insert(keys.end(), {"family", "tags"});
      const YAML::Node in = detail::section(root, path, "input", keys);
      p.pairing_tolerance_s =
          detail::in_range(in, path, "input", "pairing_tolerance_s", 0, true, 1);
      if (p.target == ServoParams::Target::markers) {
        std::string file = detail::word(in["markers"], path, "input.markers");
        if (file == "default") {
          p.markers = vision::default_markers();
        } else {
          file = detail::beside(path, file);
          try {
            p.markers = vision::read_marker_colors(file);
          } catch (const vision::MarkerFileError& e) {
            fail(path, "input.markers", std::string("the markers cannot be read: ") + e.what());
          }
        }
        p.markers_file = file;
      } else {
        p.tag_family = detail::word(in["family"], path, "input.family");
        if (p.tag_family != "tag36h11" && p.tag_family != "tag25h9" && p.tag_family != "tag16h5" &&
            p.tag_family != "tagStandard41h12")
          fail(path, "input.family",
               "'" + p.tag_family + "' is not tag36h11, tag25h9, tag16h5 or tagStandard41h12");
        const YAML::Node tags = in["tags"];
        if (!tags) fail(path, "input.tags", "missing");
        const auto tag_id = [&](const YAML::Node& n) {
          const double v = detail::number(n, path, "input.tags");
          if (!(v >= 0 && v <= 65535 && v == std::floor(v)))
            fail(path, "input.tags", "a tag id must be a whole number in [0, 65535]");
          return static_cast<int>(v);
        };
        if (tags.IsScalar()) {
          p.tag_corners_of = tag_id(tags);  // one tag's four corners
        } else if (tags.IsSequence() && tags.size() >= 3 && tags.size() <= 8) {
          for (std::size_t i = 0; i < tags.size(); ++i) {  // the centres of these tags
            const int id = tag_id(tags[i]);
            for (int seen : p.tag_ids)
              if (seen == id)
                fail(path, "input.tags", "tag " + std::to_string(id) + " is named twice");
            p.tag_ids.push_back(id);
          }
        } else {
          fail(path, "input.tags",
               "must be one tag id (its four corners) or a list of 3 to 8 tag ids (their "
               "centres)");
        }
      }
    }
  }
  if (read.output) {
    const YAML::Node output = detail::need(root, path, "output");
    const std::string ok = detail::word(output["kind"], path, "output.kind");
    if (ok == "twist")
      p.output = ServoParams::Output::twist;
    else if (ok == "joint_velocities")
      p.output = ServoParams::Output::joint_velocities;
    else
      fail(path, "output.kind", "'" + ok + "' is not twist or joint_velocities");
    if (p.output == ServoParams::Output::twist) {
      (void)detail::section(root, path, "output", {"kind"});
    } else {
      const bool urdf = output["robot"] && output["robot"].IsScalar() &&
                        output["robot"].Scalar() != "denso_vp6242";
      std::vector<std::string> keys = {
          "kind", "robot", "joint_names", "flange_T_sensor", "damping", "joint_state_timeout_s"};
      if (urdf) keys.insert(keys.end(), {"base_link", "tip_link"});
      const YAML::Node out = detail::section(root, path, "output", keys);
      p.robot = detail::word(out["robot"], path, "output.robot");
      if (urdf) {
        p.robot = detail::beside(path, p.robot);
        p.base_link = detail::word(out["base_link"], path, "output.base_link");
        p.tip_link = detail::word(out["tip_link"], path, "output.tip_link");
      }
      const YAML::Node names = out["joint_names"];
      if (!names) fail(path, "output.joint_names", "missing");
      if (!names.IsSequence() || names.size() < 1 || names.size() > 32)
        fail(path, "output.joint_names", "must be a list of 1 to 32 joint names");
      for (std::size_t i = 0; i < names.size(); ++i) {
        const std::string n =
            detail::word(names[i], path, "output.joint_names[" + std::to_string(i) + "]");
        for (const std::string& seen : p.joint_names)
          if (seen == n) fail(path, "output.joint_names", "'" + n + "' is named twice");
        p.joint_names.push_back(n);
      }
      const YAML::Node t = out["flange_T_sensor"];
      if (!t) fail(path, "output.flange_T_sensor", "missing");
      if (!t.IsSequence() || t.size() != 7)
        fail(path, "output.flange_T_sensor", "must be [x, y, z, qx, qy, qz, qw]");
      double v[7];
      for (std::size_t i = 0; i < 7; ++i) {
        v[i] = detail::number(t[i], path, "output.flange_T_sensor");
        if (!std::isfinite(v[i])) fail(path, "output.flange_T_sensor", "has a non-finite value");
      }
      const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
      if (!(std::abs(q.norm() - 1.0) <= 1e-6))
        fail(path, "output.flange_T_sensor",
             "the quaternion's norm is " + detail::shortest(q.norm()) + ", not 1 (within 1e-6)");
      p.flange_T_sensor = Pose<double>::Identity();
      p.flange_T_sensor.linear() = q.normalized().toRotationMatrix();
      p.flange_T_sensor.translation() << v[0], v[1], v[2];
      p.damping = detail::in_range(out, path, "output", "damping", 0, true, 1);
      p.joint_state_timeout_s =
          detail::in_range(out, path, "output", "joint_state_timeout_s", 0, true, 10);
    }
  }
  const bool images = p.input == ServoParams::Input::images;
  const bool joints = p.output == ServoParams::Output::joint_velocities;
  std::vector<std::string> topic_keys = {"twist", "status", "features", "joint_states"};
  if (images)
    topic_keys.insert(topic_keys.end(),
                      {"left_image", "right_image", "left_camera_info", "right_camera_info"});
  if (joints) topic_keys.push_back("joint_commands");
  const bool have_topics = root["topics"] && root["topics"].IsMap();
  if (!images)
    for (const char* k : {"left_image", "right_image", "left_camera_info", "right_camera_info"})
      if (have_topics && root["topics"][k])
        fail(path, std::string("topics.") + k, "only with input.kind images");
  if (!joints && have_topics && root["topics"]["joint_commands"])
    fail(path, "topics.joint_commands", "only with output.kind joint_velocities");
  const YAML::Node topics = detail::section(root, path, "topics", topic_keys);
  const auto topic = [&](const std::string& name) {
    const std::string t = detail::word(topics[name], path, "topics." + name);
    const std::string why = ros2::topic_name_problem(t);
    if (!why.empty()) fail(path, "topics." + name, "'" + t + "' " + why);
    return t;
  };
  p.topics.twist = topic("twist");
  p.topics.status = topic("status");
  p.topics.features = topic("features");
  p.topics.joint_states = topic("joint_states");
  if (images) {
    p.topics.left_image = topic("left_image");
    p.topics.right_image = topic("right_image");
    p.topics.left_camera_info = topic("left_camera_info");
    p.topics.right_camera_info = topic("right_camera_info");
  }
  if (joints) p.topics.joint_commands = topic("joint_commands");

  const YAML::Node frames = detail::section(root, path, "frames", {"twist"});
  p.twist_frame = detail::word(frames["twist"], path, "frames.twist");
  if (p.twist_frame.empty()) fail(path, "frames.twist", "empty");

  if (read.goal) {
    const YAML::Node goal = detail::section(root, path, "goal", {"desired_px"});
    const YAML::Node d = goal["desired_px"];
    if (!d) fail(path, "goal.desired_px", "missing");
    if (!d.IsSequence() || d.size() < 3 || d.size() > 8)
      fail(path, "goal.desired_px", "must be a list of 3 to 8 points");
    for (std::size_t i = 0; i < d.size(); ++i) {
      const std::string key = "goal.desired_px[" + std::to_string(i) + "]";
      if (!d[i].IsSequence() || d[i].size() != 4)
        fail(path, key, "must be [u_left, v_left, u_right, v_right]");
      std::array<double, 4> pt{};
      for (std::size_t c = 0; c < 4; ++c) {
        pt[c] = detail::number(d[i][c], path, key);
        if (!std::isfinite(pt[c])) fail(path, key, "has a non-finite pixel");
      }
      p.desired_px.push_back(pt);
    }
  }
  return p;
}

}  // namespace parallax::calib
