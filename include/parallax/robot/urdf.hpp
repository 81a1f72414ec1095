/// @file
/// Robots from URDF: the optional component `parallax::urdf`, on urdfdom (Debian
/// `liburdfdom-dev`). `load_urdf(path, base_link, tip_link)` reads the chain from `base_link`
/// to `tip_link` into a `UrdfChain`:
/// - the joint count is known at run time, up to `kMaxUrdfJoints`;
/// - revolute, continuous and prismatic joints move; fixed joints are folded into the next
///   joint's origin (or into the tip offset);
/// - each joint has its `origin xyz rpy` and `axis` exactly as URDF defines them: the child
///   frame is parent · Trans(xyz) · Rz(y) Ry(p) Rx(r) · motion(axis, q);
/// - the position and velocity limits come from the file.
/// `forward(q)` gives the tip pose in the base frame, `jacobian_base(q)` the geometric
/// Jacobian (rows v of the tip origin, then ω, both in the base frame). Both are `noexcept` and
/// allocation-free; the Jacobian has a fixed capacity. docs/robots.md says how this relates to
/// the fixed-size `SerialChain<S, N>`.
#pragma once

#include <urdf_parser/urdf_parser.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallax/core/types.hpp"

namespace parallax::robot {

/// The most joints a `UrdfChain` holds (its Jacobian's fixed capacity).
inline constexpr int kMaxUrdfJoints = 16;

/// What went wrong loading a URDF; the message names the file, and the joint or link.
struct UrdfError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One moving joint of a chain.
struct UrdfJoint {
  enum class Type { revolute, continuous, prismatic };
  std::string name;
  Type type = Type::revolute;
  /// From the previous moving joint's frame (or the base link) to this joint's frame at q = 0:
  /// the fixed joints in between, then this joint's own origin.
  Pose<double> origin = Pose<double>::Identity();
  Vec3<double> axis = Vec3<double>::UnitX();  ///< unit, in this joint's frame (URDF's default x)
  /// Position limits [rad or m]; a continuous joint has ±inf.
  double lower = -INFINITY, upper = INFINITY;
  /// Speed limit [rad/s or m/s]; +inf if the file gives none (a continuous joint may omit it).
  double max_velocity = INFINITY;
};

namespace detail {

/// A joint's own motion by q: a rotation about its axis, or a translation along it.
inline Pose<double> urdf_motion(const UrdfJoint& jt, double q) noexcept {
  Pose<double> m = Pose<double>::Identity();
  if (jt.type == UrdfJoint::Type::prismatic)
    m.translation() = jt.axis * q;
  else
    m.linear() = Eigen::AngleAxisd(q, jt.axis).toRotationMatrix();
  return m;
}

/// The tip pose of joints j[0…n) at q, then `tip`.
template <class Q>
Pose<double> urdf_forward(const UrdfJoint* j, int n, const Pose<double>& tip, const Q& q) noexcept {
  Pose<double> t = Pose<double>::Identity();
  for (int i = 0; i < n; ++i) t = t * j[i].origin * urdf_motion(j[i], q(i));
  return t * tip;
}

/// The geometric Jacobian in the base frame at the tip into `out` (6 × n, zeroed here):
/// column i is (z_i × (p_tip − p_i), z_i) for a revolute joint, (z_i, 0) for a prismatic one.
template <class Q, class J>
void urdf_jacobian_base(const UrdfJoint* j, int n, const Pose<double>& tip, const Q& q,
                        J& out) noexcept {
  out.setZero();
  Pose<double> t = Pose<double>::Identity();
  Vec3<double> z[kMaxUrdfJoints], p[kMaxUrdfJoints];
  for (int i = 0; i < n; ++i) {
    t = t * j[i].origin;
    z[i] = t.linear() * j[i].axis;
    p[i] = t.translation();
    t = t * urdf_motion(j[i], q(i));
  }
  const Vec3<double> tip_p = (t * tip).translation();
  for (int i = 0; i < n; ++i) {
    if (j[i].type == UrdfJoint::Type::prismatic) {
      out.template block<3, 1>(0, i) = z[i];
    } else {
      out.template block<3, 1>(0, i) = z[i].cross(tip_p - p[i]);
      out.template block<3, 1>(3, i) = z[i];
    }
  }
}

/// [Rᵀ 0; 0 Rᵀ] · `j`, in place: a base-frame Jacobian expressed in the frame of rotation R.
template <class J>
void urdf_rotate_jacobian(const Mat3<double>& r, J& j) noexcept {
  const Mat3<double> rt = r.transpose();
  for (int i = 0; i < j.cols(); ++i) {
    j.template block<3, 1>(0, i) = rt * Vec3<double>(j.template block<3, 1>(0, i));
    j.template block<3, 1>(3, i) = rt * Vec3<double>(j.template block<3, 1>(3, i));
  }
}

}  // namespace detail

/// A serial chain with a run-time number of joints (design.md §3b).
class UrdfChain {
 public:
  using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxUrdfJoints>;

  UrdfChain() = default;
  UrdfChain(std::vector<UrdfJoint> joints, const Pose<double>& tip_offset)
      : joints_(std::move(joints)), tip_offset_(tip_offset) {
    if (joints_.size() > static_cast<std::size_t>(kMaxUrdfJoints))
      throw std::invalid_argument("parallax::robot::UrdfChain: more than 16 moving joints");
  }

  int joints() const { return static_cast<int>(joints_.size()); }
  const UrdfJoint& joint(int i) const { return joints_.at(static_cast<std::size_t>(i)); }
  /// The fixed transform from the last moving joint's frame to the tip link.
  const Pose<double>& tip_offset() const noexcept { return tip_offset_; }

  /// ok; invalid_argument if q has not `joints()` entries or a joint is outside its limits;
  /// non_finite_input for a NaN or infinite joint.
  Status check(const Eigen::VectorXd& q) const noexcept {
    if (q.size() != joints()) return Status::invalid_argument;
    if (!all_finite(q)) return Status::non_finite_input;
    for (int i = 0; i < joints(); ++i)
      if (!(q(i) >= joints_[static_cast<std::size_t>(i)].lower &&
            q(i) <= joints_[static_cast<std::size_t>(i)].upper))
        return Status::invalid_argument;
    return Status::ok;
  }

  /// The tip pose in the base frame. Unchecked beyond its size: a q of the wrong size gives
  /// the identity.
  Pose<double> forward(const Eigen::VectorXd& q) const noexcept {
    if (q.size() != joints()) return Pose<double>::Identity();
    return detail::urdf_forward(joints_.data(), joints(), tip_offset_, q);
  }

  /// `forward` with `check`'s status; `pose` is the identity unless ok.
  Status forward(const Eigen::VectorXd& q, Pose<double>& pose) const noexcept {
    pose = Pose<double>::Identity();
    const Status st = check(q);
    if (st == Status::ok) pose = forward(q);
    return st;
  }

  /// The geometric Jacobian in the base frame at the tip origin: column i is (z_i × (p_tip −
  /// p_i), z_i) for a revolute joint and (z_i, 0) for a prismatic one, z_i its axis and p_i
  /// its frame's origin in the base frame. Zero (joints() columns) for a q of the wrong size.
  Jacobian jacobian_base(const Eigen::VectorXd& q) const noexcept {
    Jacobian j = Jacobian::Zero(6, joints());
    if (q.size() == joints())
      detail::urdf_jacobian_base(joints_.data(), joints(), tip_offset_, q, j);
    return j;
  }

  /// The same Jacobian expressed in the tip frame: [Rᵀ 0; 0 Rᵀ] J_base.
  Jacobian jacobian_tip(const Eigen::VectorXd& q) const noexcept {
    Jacobian j = jacobian_base(q);
    detail::urdf_rotate_jacobian(forward(q).linear(), j);
    return j;
  }

 private:
  std::vector<UrdfJoint> joints_;
  Pose<double> tip_offset_ = Pose<double>::Identity();
};

/// A loaded URDF chain with its joint count N fixed at compile time: the same kinematics as
/// `UrdfChain` in fixed-size types, with the interface of `SerialChain<double, N>` that
/// `twist_to_joints`, `joint_space_law` and the simulator use (`Joints`, `forward`,
/// `jacobian_base`, `jacobian_flange` at the tip, `lower`, `upper`, `max_velocity`,
/// `within_limits`). Make one with `fixed_size<N>(chain)`.
template <int N>
class FixedUrdfChain {
 public:
  using Scalar = double;
  static constexpr int kJoints = N;
  using Joints = Eigen::Matrix<double, N, 1>;
  using Jacobian = Eigen::Matrix<double, 6, N>;

  /// Throws std::invalid_argument unless `chain` has N joints, each with finite position
  /// limits (lower < upper) and a finite speed limit > 0: what the joint limits of the
  /// simulator and the writer need (a continuous joint has neither; give it limits in the
  /// URDF to use it here).
  explicit FixedUrdfChain(const UrdfChain& chain) : tip_offset_(chain.tip_offset()) {
    if (chain.joints() != N)
      throw std::invalid_argument("parallax::robot::fixed_size: the chain has " +
                                  std::to_string(chain.joints()) + " joints, not " +
                                  std::to_string(N));
    for (int i = 0; i < N; ++i) {
      const UrdfJoint& j = chain.joint(i);
      if (!(std::isfinite(j.lower) && std::isfinite(j.upper) && j.lower < j.upper) ||
          !(std::isfinite(j.max_velocity) && j.max_velocity > 0))
        throw std::invalid_argument("parallax::robot::fixed_size: joint '" + j.name +
                                    "' needs finite position limits and a finite speed limit > 0");
      joints_[static_cast<std::size_t>(i)] = j;
      lower_(i) = j.lower;
      upper_(i) = j.upper;
      max_velocity_(i) = j.max_velocity;
    }
  }

  Pose<double> forward(const Joints& q) const noexcept {
    return detail::urdf_forward(joints_.data(), N, tip_offset_, q);
  }

  /// The geometric Jacobian in the base frame at the tip (as `UrdfChain::jacobian_base`).
  Jacobian jacobian_base(const Joints& q) const noexcept {
    Jacobian j;
    detail::urdf_jacobian_base(joints_.data(), N, tip_offset_, q, j);
    return j;
  }

  /// The Jacobian in the tip frame ("flange", as `SerialChain::jacobian_flange`).
  Jacobian jacobian_flange(const Joints& q) const noexcept {
    Jacobian j = jacobian_base(q);
    detail::urdf_rotate_jacobian(forward(q).linear(), j);
    return j;
  }

  const Joints& lower() const noexcept { return lower_; }
  const Joints& upper() const noexcept { return upper_; }
  const Joints& max_velocity() const noexcept { return max_velocity_; }
  bool within_limits(const Joints& q) const noexcept {
    return all_finite(q) && (q.array() >= lower_.array()).all() &&
           (q.array() <= upper_.array()).all();
  }
  const UrdfJoint& joint(int i) const { return joints_.at(static_cast<std::size_t>(i)); }

 private:
  std::array<UrdfJoint, static_cast<std::size_t>(N)> joints_;
  Pose<double> tip_offset_;
  Joints lower_, upper_, max_velocity_;
};

/// `chain` with its joint count fixed at compile time (throws unless it has N joints with
/// finite limits; see `FixedUrdfChain`).
template <int N>
FixedUrdfChain<N> fixed_size(const UrdfChain& chain) {
  return FixedUrdfChain<N>(chain);
}

namespace detail {

[[noreturn]] inline void urdf_fail(const std::string& path, const std::string& what) {
  throw UrdfError("parallax::robot::load_urdf: " + path + ": " + what);
}

/// URDF's origin: Trans(xyz) · R(quaternion of rpy), as urdfdom stores it.
inline Pose<double> urdf_pose(const urdf::Pose& p) {
  Pose<double> t = Pose<double>::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  t.translation() = Vec3<double>(p.position.x, p.position.y, p.position.z);
  return t;
}

}  // namespace detail

/// The chain from `base_link` to `tip_link` of the URDF at `path`. Throws `UrdfError` naming
/// the file and the joint or link: a file that is not there or does not parse, a link not in
/// the model, a tip not below the base, a floating, planar or mimic joint on the chain, a
/// moving joint with a zero axis or bad limits, more than `kMaxUrdfJoints` moving joints.
inline UrdfChain load_urdf(const std::string& path, const std::string& base_link,
                           const std::string& tip_link) {
  if (!std::filesystem::is_regular_file(path)) detail::urdf_fail(path, "no such file");
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
  if (!model) detail::urdf_fail(path, "not a valid URDF (urdfdom could not parse it)");
  if (!model->getLink(base_link))
    detail::urdf_fail(path, "no link named '" + base_link + "' (the base)");
  urdf::LinkConstSharedPtr link = model->getLink(tip_link);
  if (!link) detail::urdf_fail(path, "no link named '" + tip_link + "' (the tip)");
  std::vector<urdf::JointConstSharedPtr> up;  // tip to base
  while (link->name != base_link) {
    const urdf::JointConstSharedPtr j = link->parent_joint;
    if (!j)
      detail::urdf_fail(path, "link '" + tip_link + "' is not below link '" + base_link + "'");
    up.push_back(j);
    link = model->getLink(j->parent_link_name);
    if (!link) detail::urdf_fail(path, "joint '" + j->name + "' has no parent link");
  }
  std::vector<UrdfJoint> joints;
  Pose<double> pending = Pose<double>::Identity();
  for (auto it = up.rbegin(); it != up.rend(); ++it) {
    const urdf::Joint& j = **it;
    const Pose<double> origin = detail::urdf_pose(j.parent_to_joint_origin_transform);
    if (j.type == urdf::Joint::FIXED) {
      pending = pending * origin;
      continue;
    }
    const std::string where = "joint '" + j.name + "'";
    if (j.mimic)
      detail::urdf_fail(
          path, where + " mimics '" + j.mimic->joint_name + "': mimic joints are not supported");
    UrdfJoint out;
    out.name = j.name;
    switch (j.type) {
      case urdf::Joint::REVOLUTE:
        out.type = UrdfJoint::Type::revolute;
        break;
      case urdf::Joint::CONTINUOUS:
        out.type = UrdfJoint::Type::continuous;
        break;
      case urdf::Joint::PRISMATIC:
        out.type = UrdfJoint::Type::prismatic;
        break;
      default:
        detail::urdf_fail(
            path, where + ": only revolute, continuous, prismatic and fixed joints are supported");
    }
    const Vec3<double> axis(j.axis.x, j.axis.y, j.axis.z);
    if (!all_finite(axis) || !(axis.norm() > 1e-12))
      detail::urdf_fail(path, where + ": its axis is zero or not finite");
    out.axis = axis.normalized();
    out.origin = pending * origin;
    pending = Pose<double>::Identity();
    if (j.limits) {
      if (out.type != UrdfJoint::Type::continuous) {
        out.lower = j.limits->lower;
        out.upper = j.limits->upper;
        if (!(std::isfinite(out.lower) && std::isfinite(out.upper) && out.lower < out.upper))
          detail::urdf_fail(path, where + ": its limits must be finite with lower < upper");
      }
      if (j.limits->velocity > 0)
        out.max_velocity = j.limits->velocity;
      else if (!(j.limits->velocity == 0 && out.type == UrdfJoint::Type::continuous))
        detail::urdf_fail(path, where + ": its velocity limit must be > 0");
    } else if (out.type != UrdfJoint::Type::continuous) {
      detail::urdf_fail(path, where + ": a revolute or prismatic joint needs its <limit>");
    }
    joints.push_back(out);
    if (joints.size() > static_cast<std::size_t>(kMaxUrdfJoints))
      detail::urdf_fail(
          path, "more than " + std::to_string(kMaxUrdfJoints) + " moving joints between the links");
  }
  return UrdfChain(std::move(joints), pending);
}

}  // namespace parallax::robot
