/// @file
/// An N-joint serial chain in standard Denavit–Hartenberg form: forward kinematics, the
/// geometric Jacobian in base and flange frames, joint position and velocity limits
/// (thesis eqs 2.23–2.24 use it as ⁰J_R).
#pragma once

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "parallax/core/twist.hpp"
#include "parallax/core/types.hpp"

namespace parallax::robot {

/// One standard-DH row: T = Rz(q + offset) · Tz(d) · Tx(a) · Rx(alpha) [rad, m, m, rad].
template <class S>
struct DhRow {
  S offset = S(0), d = S(0), a = S(0), alpha = S(0);
};

/// A revolute serial chain. `forward(q)` is the flange pose in the base frame.
template <class S, int N>
class SerialChain {
 public:
  using Scalar = S;
  static constexpr int kJoints = N;
  using Joints = Eigen::Matrix<S, N, 1>;
  using Jacobian = Eigen::Matrix<S, 6, N>;

  /// @param lower, upper joint position limits [rad]; @param max_velocity > 0 [rad/s].
  /// Throws `std::invalid_argument` naming the joint and the bad value.
  SerialChain(const std::array<DhRow<S>, N>& dh, const Joints& lower, const Joints& upper,
              const Joints& max_velocity)
      : dh_(dh), lower_(lower), upper_(upper), max_velocity_(max_velocity) {
    for (int i = 0; i < N; ++i) {
      const DhRow<S>& r = dh[i];
      if (!is_finite(r.offset) || !is_finite(r.d) || !is_finite(r.a) || !is_finite(r.alpha))
        fail(i, "DH parameters must be finite");
      if (!(is_finite(lower(i)) && is_finite(upper(i)) && lower(i) < upper(i)))
        fail(i, "position limits must be finite with lower < upper [rad]");
      set_max_velocity(i, max_velocity(i));
    }
  }

  /// With a status: non_finite_input for a NaN or infinite joint, invalid_argument
  /// for q outside the position limits; `pose` is then the identity, never non-finite.
  Status forward(const Joints& q, Pose<S>& pose) const noexcept {
    pose = Pose<S>::Identity();
    const Status st = check(q);
    if (st != Status::ok) return st;
    pose = forward(q);
    return Status::ok;
  }

  /// As `jacobian_base` / `jacobian_flange` with the status of `forward(q, pose)`; `j` is zero
  /// unless ok.
  Status jacobian_base(const Joints& q, Jacobian& j) const noexcept {
    j.setZero();
    const Status st = check(q);
    if (st != Status::ok) return st;
    j = jacobian_base(q);
    return Status::ok;
  }
  Status jacobian_flange(const Joints& q, Jacobian& j) const noexcept {
    j.setZero();
    const Status st = check(q);
    if (st != Status::ok) return st;
    j = jacobian_flange(q);
    return Status::ok;
  }

  /// ok, non_finite_input (a NaN or infinite joint) or invalid_argument (outside the limits).
  Status check(const Joints& q) const noexcept {
    if (!all_finite(q)) return Status::non_finite_input;
    return within_limits(q) ? Status::ok : Status::invalid_argument;
  }

  /// Flange pose in the base frame for joint angles q [rad]. Unchecked: a NaN joint gives a
  /// non-finite pose; use the overload with a status when q comes from outside.
  Pose<S> forward(const Joints& q) const noexcept {
    Pose<S> t = Pose<S>::Identity();
    for (int i = 0; i < N; ++i) t = t * link(i, q(i));
    return t;
  }

  /// Geometric Jacobian in the base frame: rows (v of the flange origin, ω), both in base,
  /// columns the joints: J_v,i = z_{i−1} × (p_N − p_{i−1}), J_ω,i = z_{i−1}.
  Jacobian jacobian_base(const Joints& q) const noexcept {
    std::array<Vec3<S>, N> z, p;
    Pose<S> t = Pose<S>::Identity();
    for (int i = 0; i < N; ++i) {
      z[i] = t.linear().col(2);
      p[i] = t.translation();
      t = t * link(i, q(i));
    }
    const Vec3<S> pn = t.translation();
    Jacobian j;
    for (int i = 0; i < N; ++i) {
      j.template block<3, 1>(0, i) = z[i].cross(pn - p[i]);
      j.template block<3, 1>(3, i) = z[i];
    }
    return j;
  }

  /// Geometric Jacobian in the flange frame: the flange's twist expressed in its own frame,
  /// `[Rᵀ 0; 0 Rᵀ] J_base` with R the flange orientation.
  Jacobian jacobian_flange(const Joints& q) const noexcept {
    const Mat3<S> rt = forward(q).linear().transpose();
    const Jacobian jb = jacobian_base(q);
    Jacobian j;
    j.template topRows<3>().noalias() = rt * jb.template topRows<3>();
    j.template bottomRows<3>().noalias() = rt * jb.template bottomRows<3>();
    return j;
  }

  const Joints& lower() const noexcept { return lower_; }
  const Joints& upper() const noexcept { return upper_; }
  const Joints& max_velocity() const noexcept { return max_velocity_; }
  const std::array<DhRow<S>, N>& dh() const noexcept { return dh_; }
  /// Sets joint i's speed limit [rad/s] (> 0, finite); throws otherwise.
  void set_max_velocity(int i, S v) {
    if (i < 0 || i >= N) throw std::invalid_argument("parallax::robot::SerialChain: no such joint");
    if (!(is_finite(v) && v > S(0))) fail(i, "max velocity must be finite and > 0 [rad/s]");
    max_velocity_(i) = v;
  }
  /// True when every joint is within its position limits.
  bool within_limits(const Joints& q) const noexcept {
    return all_finite(q) && (q.array() >= lower_.array()).all() &&
           (q.array() <= upper_.array()).all();
  }

 private:
  Pose<S> link(int i, S q) const noexcept {
    const DhRow<S>& r = dh_[i];
    const S th = q + r.offset;
    const S ct = std::cos(th), st = std::sin(th), ca = std::cos(r.alpha), sa = std::sin(r.alpha);
    Pose<S> t = Pose<S>::Identity();
    t.linear() << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, S(0), sa, ca;
    t.translation() << r.a * ct, r.a * st, r.d;
    return t;
  }

  [[noreturn]] static void fail(int i, const char* what) {
    std::ostringstream m;
    m << "parallax::robot::SerialChain: joint " << (i + 1) << ": " << what;
    throw std::invalid_argument(m.str());
  }

  std::array<DhRow<S>, N> dh_;
  Joints lower_, upper_, max_velocity_;
};

}  // namespace parallax::robot
