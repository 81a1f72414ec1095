// parallax_servo_node: the stereo servo as a ROS 2 node over DDS (without ROS 2). It takes
// everything that moves the arm from a servo parameter file (calib/servo_params.hpp: rate,
// watchdog, fewest points, law and gains, filter and its noise, twist limits, the stereo
// rig's calibration, the goal s* in pixels, the topics and the twist's frame), subscribes the
// marker pixels of each stereo frame (parallax_msgs/StereoPixels on topics.features, as
// parallax_vision --transport dds publishes them) or, with input.kind images, each camera's
// sensor_msgs/Image and CameraInfo (finding the colour markers itself on a thread of its own,
// pairing the cameras by capture time; servo_node_input.cpp), and publishes at the control rate
// geometry_msgs/TwistStamped on topics.twist (MoveIt Servo's input, m/s and rad/s in the
// sensor frame) and parallax_msgs/ServoStatus on topics.status (every 10th cycle and on every
// change). docs/ros2.md, "The servo node".
//
//   parallax_servo_node --params FILE [--duration S] [--log-features FILE]
//
// The cyclic path (take, check, gate, servo, limits, publish) allocates nothing on
// Parallax's side. Each twist is stamped with the capture time of the features it came from.
// The watchdog is the servo's: features older than control.stale_timeout_s (or none yet)
// give a zero twist and status stale_input. With output.kind twist the node assumes the arm
// executes the twist it publishes (its executed-twist input is the command). With
// output.kind joint_velocities it reads the arm's sensor_msgs/JointState and also publishes
// the joints' velocities as std_msgs/Float64MultiArray on topics.joint_commands (ros2_control's
// forward command controller; servo_node_output.cpp), and the twist those make is the
// executed one; a joint state older than output.joint_state_timeout_s stops the joints.
// The control loop takes the image thread's newest stereo frame under a try-lock.
#include "servo_node.hpp"

using namespace parallax;

int main(int argc, char** argv) {
  servo_node::Options o;
  cli::Parser cli(
      "parallax_servo_node", "--params FILE [--duration S] [--log-features FILE]",
      "The stereo servo as a ROS 2 node over DDS: marker pixels (StereoPixels) or images\n"
      "(Image and CameraInfo per camera) in,\n"
      "TwistStamped and ServoStatus out, everything that moves the arm from a servo\n"
      "parameter file (docs/ros2.md). DDS domain: ROS_DOMAIN_ID.");
  cli.text("--params", &o.params, "FILE", "the servo parameter file (with rig and goal)");
  cli.number("--duration", &o.duration, "[0, 86400]", "s",
             "stop after this long (0: until SIGINT)");
  cli.text("--log-features", &o.log_features, "FILE",
           "write every stereo frame the servo took to FILE (CSV; for tests and diagnosis)");
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;
  if (o.params.empty()) {
    std::fprintf(stderr, "parallax_servo_node: --params FILE is required\n");
    return 2;
  }
  cli::install_stop_signals();
  try {
    const calib::ServoParams p = calib::load_servo_params(o.params, {true, true, true, true});
    if (p.desired_px.size() != 4)
      throw std::invalid_argument("goal.desired_px: this node tracks 4 points, the file has " +
                                  std::to_string(p.desired_px.size()));
    if (p.min_points > 4)
      throw std::invalid_argument("control.min_points: this node tracks 4 points, the file says " +
                                  std::to_string(p.min_points));
    if (p.filter == calib::ServoParams::Filter::none) return servo_node::run(o, p, predict::None{});
    return servo_node::run_with_bank(o, p);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "parallax_servo_node: %s\n", e.what());
    return 1;
  }
}
