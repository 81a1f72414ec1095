// parallax_servo_node's joint output (output.kind joint_velocities): the servo's twist as the
// joints' velocities at the arm's measured joint state, for ros2_control
// (servo_node_output.cpp). docs/ros2.md, "The servo node".
#pragma once
#include <cstdint>
#include <memory>
#include <parallax/calib/servo_params.hpp>
#include <parallax/core/twist.hpp>
#include <parallax/ros2/dds.hpp>
#include <parallax/ros2/graph.hpp>
#include <string>

namespace servo_node {

using namespace parallax;

/// Reads the arm's sensor_msgs/JointState and publishes std_msgs/Float64MultiArray joint
/// velocities [rad/s]. `command` is noexcept and allocates nothing.
class JointOutput {
 public:
  virtual ~JointOutput() = default;
  /// Takes the joint states waiting (received at `now`, monotonic), maps the sensor twist `v`
  /// to the joints' velocities at the newest positions (damped least squares through the
  /// flange Jacobian), scales them into the joints' speed limits, publishes them and gives in
  /// `executed` the sensor twist they make. Without a usable joint state newer than the
  /// timeout it publishes zeros and returns `stale_input`; at a joint state outside the
  /// robot's limits, zeros and `invalid_argument`.
  virtual Status command(const Twist<double>& v, std::int64_t now,
                         Twist<double>& executed) noexcept = 0;
  virtual void add_to(ros2::NodeGraphEntry& graph) const = 0;
  /// What it took, refused and published, in words, for the end of the run.
  virtual std::string summary() const = 0;
  /// Why its topics do not match their peers ("" if nothing). Allocates: a health check.
  virtual std::string problems() const = 0;
};

/// The joint output the parameter file names; null for `output.kind: twist`. Throws
/// std::invalid_argument naming the key when the robot cannot be loaded or does not fit
/// (this node drives 6 joints).
std::unique_ptr<JointOutput> make_joint_output(ros2::Participant& node,
                                               const calib::ServoParams& p);

}  // namespace servo_node
