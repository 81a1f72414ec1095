// What parallax_servo_node reads, behind one interface for its control loop: the marker pixels
// of each stereo frame (parallax_msgs/StereoPixels, as parallax_vision publishes them), or each
// camera's sensor_msgs/Image and CameraInfo, the markers found in the images on a thread of
// their own and the two cameras paired by capture time (servo_node_input.cpp).
// docs/ros2.md, "The servo node".
#pragma once
#include <cstdint>
#include <memory>
#include <parallax/calib/servo_params.hpp>
#include <parallax/io/framed.hpp>
#include <parallax/ros2/dds.hpp>
#include <parallax/ros2/graph.hpp>
#include <string>

namespace servo_node {

using namespace parallax;

/// The newest stereo frame's pixels, for the control loop: `poll` and `latest` are noexcept
/// and allocate nothing.
class FeatureInput {
 public:
  virtual ~FeatureInput() = default;
  /// Takes what is waiting (at `now`, monotonic); 1 if `latest()` holds a newer frame.
  virtual int poll(std::int64_t now) noexcept = 0;
  /// The newest frame, its capture time monotonic [ns].
  virtual const io::framed::StereoPixels& latest() const noexcept = 0;
  /// The newest frame's header stamp as received [ns, ROS time] (of a stereo pair's images,
  /// the later): the twists computed from it carry it exactly.
  virtual std::int64_t latest_stamp_ns() const noexcept = 0;
  /// The topics it reads, for the node's graph entry.
  virtual void add_to(ros2::NodeGraphEntry& graph) const = 0;
  /// What it took and refused, in words, for the end of the run.
  virtual std::string summary() const = 0;
  /// Why its topics do not match their writers ("" if nothing). Allocates: a health check.
  virtual std::string problems() const = 0;
};

/// The input the parameter file names (`input.kind`), on the node's participant. Throws
/// std::invalid_argument when it cannot serve the file's rig and goal (images: a marker count
/// other than 4).
std::unique_ptr<FeatureInput> make_input(ros2::Participant& node, const calib::ServoParams& p);

}  // namespace servo_node
