/// @file
/// Motions of a rigid target in the world (the robot's base frame) for the closed-loop
/// simulator: fixed, the thesis's sinusoidal path at a given linear speed (§4.2.2), a circle,
/// constant velocity, and a random smooth manoeuvre like the thesis's hand-moved targets
/// (§5.6.2). Each gives the target's centre position and velocity at any time; the target
/// keeps its orientation. Not on the control path.
#pragma once

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallax/core/types.hpp"

namespace parallax::sim {

/// Position [m] and velocity [m/s] of the target's centre at one instant.
struct TargetState {
  Vec3<double> position = Vec3<double>::Zero();
  Vec3<double> velocity = Vec3<double>::Zero();
};

/// A target motion: `state(t)` for t ≥ 0 [s]. Built by the factory functions below.
class TargetMotion {
 public:
  TargetState state(double t) const {
    if (!(t >= 0) || !std::isfinite(t)) t = 0;
    switch (kind_) {
      case Kind::fixed:
        return {origin_, Vec3<double>::Zero()};
      case Kind::constant_velocity:
        return {origin_ + velocity_ * t, velocity_};
      case Kind::circle: {
        const double w = speed_ / radius_;
        const Vec3<double> r = std::cos(w * t) * axis_u_ + std::sin(w * t) * axis_v_;
        const Vec3<double> dr = w * (-std::sin(w * t) * axis_u_ + std::cos(w * t) * axis_v_);
        return {origin_ + radius_ * (r - axis_u_), radius_ * dr};
      }
      case Kind::sinusoid:
      case Kind::random_smooth:
        return sampled(t);
    }
    return {origin_, Vec3<double>::Zero()};
  }

  /// A target that does not move.
  static TargetMotion fixed(const Vec3<double>& at) {
    TargetMotion m;
    m.kind_ = Kind::fixed;
    m.origin_ = at;
    return m;
  }

  /// Constant velocity [m/s] from `start`.
  static TargetMotion constant_velocity(const Vec3<double>& start, const Vec3<double>& velocity) {
    require(all_finite(start) && all_finite(velocity),
            "constant_velocity: finite start and velocity");
    TargetMotion m;
    m.kind_ = Kind::constant_velocity;
    m.origin_ = start;
    m.velocity_ = velocity;
    return m;
  }

  /// A circle of `radius` [m] at `speed` [m/s] in the plane spanned by unit vectors u, v,
  /// starting at `start` and moving along v first.
  static TargetMotion circle(const Vec3<double>& start, double radius, double speed,
                             const Vec3<double>& u = Vec3<double>::UnitX(),
                             const Vec3<double>& v = Vec3<double>::UnitY()) {
    require(radius > 0 && std::isfinite(radius), "circle: radius must be finite and > 0 [m]");
    require(speed >= 0 && std::isfinite(speed), "circle: speed must be finite and >= 0 [m/s]");
    TargetMotion m;
    m.kind_ = Kind::circle;
    m.origin_ = start;
    m.radius_ = radius;
    m.speed_ = speed;
    m.axis_u_ = u.normalized();
    m.axis_v_ = (v - v.dot(m.axis_u_) * m.axis_u_).normalized();
    return m;
  }

  /// The thesis's sinusoidal path (§4.2.2): along `direction` with a sideways sine
  /// `amplitude · sin(2π s / wavelength)` toward `side`, travelled at constant `speed` along
  /// the curve (2 cm/s in the thesis). Thesis gives only the speed; amplitude and wavelength
  /// are parameters (defaults 4 cm, 20 cm).
  static TargetMotion sinusoid(const Vec3<double>& start, double speed,
                               const Vec3<double>& direction = Vec3<double>::UnitX(),
                               const Vec3<double>& side = Vec3<double>::UnitY(),
                               double amplitude = 0.04, double wavelength = 0.20,
                               double duration = 120) {
    require(speed >= 0 && std::isfinite(speed), "sinusoid: speed must be finite and >= 0 [m/s]");
    require(amplitude >= 0 && wavelength > 0, "sinusoid: amplitude >= 0 and wavelength > 0 [m]");
    TargetMotion m;
    m.kind_ = Kind::sinusoid;
    m.origin_ = start;
    const Vec3<double> d = direction.normalized();
    const Vec3<double> n = (side - side.dot(d) * d).normalized();
    double s = 0;  // distance along `direction`
    for (double t = 0; t <= duration + 1e-9; t += m.dt_) {
      const double k = 2 * M_PI / wavelength;
      m.samples_.push_back(start + s * d + amplitude * std::sin(k * s) * n);
      const double slope = amplitude * k * std::cos(k * s);
      s += speed * m.dt_ / std::sqrt(1 + slope * slope);  // constant speed along the curve
    }
    return m;
  }

  /// A random smooth manoeuvre: each velocity component a sum of three sinusoids of random
  /// frequency (0.05–0.3 Hz), phase and amplitude (typical speed `speed` [m/s]); seeded.
  static TargetMotion random_smooth(const Vec3<double>& start, double speed, unsigned seed,
                                    double duration = 120, bool planar = true) {
    require(speed >= 0 && std::isfinite(speed), "random_smooth: speed must be finite and >= 0");
    TargetMotion m;
    m.kind_ = Kind::random_smooth;
    m.origin_ = start;
    std::mt19937_64 gen(seed);
    std::uniform_real_distribution<double> f(0.05, 0.3), ph(0, 2 * M_PI), a(0.3, 0.7);
    double fq[3][3], pq[3][3], aq[3][3];
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) {
        fq[c][k] = f(gen);
        pq[c][k] = ph(gen);
        aq[c][k] = a(gen) * speed / 1.5;
      }
    Vec3<double> p = start;
    for (double t = 0; t <= duration + 1e-9; t += m.dt_) {
      m.samples_.push_back(p);
      for (int c = 0; c < (planar ? 2 : 3); ++c) {
        double v = 0;
        for (int k = 0; k < 3; ++k) v += aq[c][k] * std::sin(2 * M_PI * fq[c][k] * t + pq[c][k]);
        p(c) += v * m.dt_;
      }
    }
    return m;
  }

 private:
  enum class Kind { fixed, constant_velocity, circle, sinusoid, random_smooth };

  static void require(bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("parallax::sim::TargetMotion::") + what);
  }

  TargetState sampled(double t) const {
    const double k = t / dt_;
    std::size_t i = static_cast<std::size_t>(k);
    if (i + 1 >= samples_.size()) {
      const std::size_t n = samples_.size();
      return {samples_.back(), (samples_[n - 1] - samples_[n - 2]) / dt_};
    }
    const double w = k - static_cast<double>(i);
    return {(1 - w) * samples_[i] + w * samples_[i + 1], (samples_[i + 1] - samples_[i]) / dt_};
  }

  Kind kind_ = Kind::fixed;
  Vec3<double> origin_ = Vec3<double>::Zero();
  Vec3<double> velocity_ = Vec3<double>::Zero();
  Vec3<double> axis_u_ = Vec3<double>::UnitX(), axis_v_ = Vec3<double>::UnitY();
  double radius_ = 1, speed_ = 0;
  double dt_ = 1e-3;
  std::vector<Vec3<double>> samples_;
};

}  // namespace parallax::sim
