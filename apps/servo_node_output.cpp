// parallax_servo_node's joint output (servo_node_output.hpp): the DENSO VP-6242 model or a
// 6-joint URDF chain, the twist mapped to joint velocities at the measured joint state.
#include "servo_node_output.hpp"

#include <array>
#include <cstdio>
#include <parallax/core/pinv.hpp>
#include <parallax/robot/denso_vp6242.hpp>
#include <parallax/robot/joint_space.hpp>
#include <parallax/ros2/convert.hpp>
#include <parallax/ros2/lab_topics.hpp>
#include <stdexcept>
#ifdef PARALLAX_HAVE_URDF
#include <parallax/robot/urdf.hpp>
#endif

namespace servo_node {

namespace {

constexpr int kJoints = 6;

template <class Chain>
class JointVelocities final : public JointOutput {
  using Joints = Eigen::Matrix<double, kJoints, 1>;

 public:
  JointVelocities(ros2::Participant& node, const calib::ServoParams& p, Chain chain)
      : chain_(std::move(chain)),
        flange_T_sensor_(p.flange_T_sensor),
        sensor_T_flange_(p.flange_T_sensor.inverse(Eigen::Isometry)),
        dls_(p.damping, 2 * p.damping),
        timeout_ns_(static_cast<std::int64_t>(1e9 * p.joint_state_timeout_s)),
        joints_in_(node, p.topics.joint_states, ros2::Qos::sensor_data()),
        out_(node, p.topics.joint_commands) {
    for (int i = 0; i < kJoints; ++i)
      names_[static_cast<std::size_t>(i)] = p.joint_names[static_cast<std::size_t>(i)];
  }

  Status command(const Twist<double>& v, std::int64_t now,
                 Twist<double>& executed) noexcept override {
    while (joints_in_.take_next()) {
      Joints q;
      const ros2::SampleCheck c =
          ros2::joint_positions_from<kJoints>(joints_in_.latest(), names_, q);
      if (!c.ok()) {
        ++refused_;
        last_refusal_ = c.what;
        continue;
      }
      q_ = q;
      received_ns_ = now;
      have_ = true;
      ++taken_;
    }
    Joints qdot = Joints::Zero();
    Status st = Status::stale_input;
    if (have_ && now - received_ns_ <= timeout_ns_) {
      st = robot::twist_to_joints(chain_, q_, flange_T_sensor_, v, dls_, qdot);
      // into the joints' speed limits, the direction kept
      double over = 1.0;
      for (int i = 0; i < kJoints; ++i) {
        const double r = std::abs(qdot(i)) / chain_.max_velocity()(i);
        if (r > over) over = r;
      }
      if (over > 1.0) {
        qdot /= over;
        ++scaled_;
      }
    } else {
      ++stale_;
    }
    executed =
        have_
            ? Twist<double>(velocity_twist(sensor_T_flange_) * (chain_.jacobian_flange(q_) * qdot))
            : Twist<double>::Zero();
    if (!all_finite(executed)) executed.setZero();
    sample_.set(qdot);
    published_ += out_.write(sample_.msg()) ? 1 : 0;
    return st;
  }

  void add_to(ros2::NodeGraphEntry& graph) const override {
    graph.add(joints_in_);
    graph.add(out_);
  }
  std::string summary() const override {
    char b[400];
    std::snprintf(b, sizeof b,
                  "joint states taken %ld, refused %ld%s%s%s; joint commands published %ld (%ld "
                  "without a fresh joint state, %ld scaled into the speed limits)",
                  taken_, refused_, last_refusal_ != nullptr ? " (last: " : "",
                  last_refusal_ != nullptr ? last_refusal_ : "",
                  last_refusal_ != nullptr ? ")" : "", published_, stale_, scaled_);
    return b;
  }
  std::string problems() const override { return joints_in_.mismatch() + out_.mismatch(); }

 private:
  Chain chain_;
  Pose<double> flange_T_sensor_, sensor_T_flange_;
  pinv::DampedLeastSquares dls_;
  std::int64_t timeout_ns_;
  std::array<std::string, kJoints> names_;
  ros2::Reader<ros2::msg::JointState> joints_in_;
  ros2::Writer<ros2::msg::Float64MultiArray> out_;
  ros2::JointCommandSample<kJoints> sample_;
  Joints q_ = Joints::Zero();
  std::int64_t received_ns_ = 0;
  bool have_ = false;
  long taken_ = 0, refused_ = 0, stale_ = 0, scaled_ = 0, published_ = 0;
  const char* last_refusal_ = nullptr;
};

}  // namespace

std::unique_ptr<JointOutput> make_joint_output(ros2::Participant& node,
                                               const calib::ServoParams& p) {
  if (p.output != calib::ServoParams::Output::joint_velocities) return nullptr;
  if (p.joint_names.size() != kJoints)
    throw std::invalid_argument("output.joint_names: this node drives 6 joints, the file names " +
                                std::to_string(p.joint_names.size()));
  if (p.robot == "denso_vp6242")
    return std::make_unique<JointVelocities<robot::SerialChain<double, kJoints>>>(
        node, p, robot::denso_vp6242<double>());
#ifdef PARALLAX_HAVE_URDF
  std::unique_ptr<robot::FixedUrdfChain<kJoints>> chain;
  try {
    chain = std::make_unique<robot::FixedUrdfChain<kJoints>>(
        robot::fixed_size<kJoints>(robot::load_urdf(p.robot, p.base_link, p.tip_link)));
  } catch (const std::exception& e) {  // UrdfError, or a chain of another joint count
    throw std::invalid_argument(std::string("output.robot: ") + e.what());
  }
  // the command's order is the chain's: a name in another place would drive the wrong joint
  for (int i = 0; i < kJoints; ++i)
    if (chain->joint(i).name != p.joint_names[static_cast<std::size_t>(i)])
      throw std::invalid_argument("output.joint_names[" + std::to_string(i) + "]: '" +
                                  p.joint_names[static_cast<std::size_t>(i)] +
                                  "' is not the chain's joint " + std::to_string(i) + ", '" +
                                  chain->joint(i).name + "'");
  return std::make_unique<JointVelocities<robot::FixedUrdfChain<kJoints>>>(node, p, *chain);
#else
  throw std::invalid_argument(
      "output.robot: a URDF needs the URDF component, which this build does not have (Debian: "
      "liburdfdom-dev)");
#endif
}

}  // namespace servo_node
