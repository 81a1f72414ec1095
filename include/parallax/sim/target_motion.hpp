/// @file
/// Motions of a rigid target in the world (the robot's base frame) for the closed-loop
/// simulator: fixed, the thesis's sinusoidal path at a given linear speed (§4.2.2), a circle,
/// constant velocity, a random smooth manoeuvre like the thesis's hand-moved targets
/// (§5.6.2), the bounded path families of the catch Monte Carlo (`PathFamily`: sinusoid,
/// circle, straight line, Singer random acceleration, stop-and-go, abrupt turns), and a
/// recorded trajectory (poses in the robot base, e.g. read by sim/trajectory_file.hpp). Each
/// gives the target's centre position and velocity at any time; all but the recorded one keep
/// the target's orientation and are displacements from where the scenario puts the target at
/// t = 0. Not on the control path.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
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
  /// The target's orientation in the robot base: only a recorded motion (`absolute()`) has
  /// one; the others keep the orientation the scenario gives it (identity here).
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

/// The bounded path families of the catch Monte Carlo (`TargetMotion::family`): each moves
/// at the given path speed in a plane and stays inside a square of half-width
/// `FamilyParams::half_width` around its start (it reflects off the square's sides like a
/// billiard ball), so that a fast target stays within the arm's reach.
enum class PathFamily {
  sinusoid,      ///< the thesis's wave (§4.2.2): a sideways sine along a heading
  circle,        ///< a circle of radius `FamilyParams::radius`
  line,          ///< straight at constant velocity (reflecting at the square)
  singer,        ///< Singer-model random acceleration (time constant τ), speed held near v
  stop_and_go,   ///< a straight line, moving 1–3 s then stopped 0.5–2 s (0.2 s ramps)
  abrupt_turns,  ///< straight legs of 1–3 s with a sudden 60–150° turn between them
};

/// A short stable name: sinusoid, circle, line, singer, stop_and_go, abrupt_turns.
inline const char* to_string(PathFamily f) noexcept {
  switch (f) {
    case PathFamily::sinusoid:
      return "sinusoid";
    case PathFamily::circle:
      return "circle";
    case PathFamily::line:
      return "line";
    case PathFamily::singer:
      return "singer";
    case PathFamily::stop_and_go:
      return "stop_and_go";
    case PathFamily::abrupt_turns:
      return "abrupt_turns";
  }
  return "?";
}

/// The parameters of `TargetMotion::family`. The plane is spanned by unit vectors u, v.
struct FamilyParams {
  double speed = 0.02;      ///< path speed while moving [m/s], ≥ 0
  double half_width = 0.1;  ///< the square the path stays in, around its start [m]
  double radius = 0.05;     ///< circle radius [m] (≤ half_width / 2: it spans 2 r from its start)
  double amplitude = 0.01, wavelength = 0.10;  ///< sinusoid [m]
  double singer_tau = 2.0;                     ///< Singer manoeuvre time constant [s]
  double duration = 30;                        ///< sampled this long [s]; held after
  Vec3<double> u = Vec3<double>::UnitX(), v = Vec3<double>::UnitY();
  unsigned seed = 1;  ///< heading, turn times and angles, Singer accelerations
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
      case Kind::recorded:
        return recorded_at(t);
    }
    return {origin_, Vec3<double>::Zero()};
  }

  /// true for a recorded motion: `state(t)` is the target's pose in the robot base, not a
  /// displacement from the scenario's start.
  bool absolute() const noexcept { return kind_ == Kind::recorded; }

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

  /// A bounded path of family `f` starting at `start` (see `PathFamily`), sampled every
  /// millisecond; the same seed gives the same path.
  static TargetMotion family(PathFamily f, const Vec3<double>& start, const FamilyParams& p) {
    require(p.speed >= 0 && std::isfinite(p.speed), "family: speed must be finite and >= 0");
    require(p.half_width > 0 && std::isfinite(p.half_width), "family: half_width must be > 0");
    require(p.duration > 0 && p.duration <= 3600, "family: duration must be in (0, 3600] s");
    require(p.singer_tau > 0, "family: singer_tau must be > 0");
    if (f == PathFamily::circle) {
      // The circle starts at `start` and spans 2 r from it.
      require(p.radius > 0 && p.radius <= p.half_width / 2,
              "family: radius must be in (0, half_width / 2]");
      TargetMotion m = circle(start, p.radius, p.speed, p.u, p.v);
      return m;
    }
    TargetMotion m;
    m.kind_ = Kind::sinusoid;  // sampled
    m.origin_ = start;
    const Vec3<double> u = p.u.normalized();
    const Vec3<double> v = (p.v - p.v.dot(u) * u).normalized();
    std::mt19937_64 gen(p.seed);
    std::uniform_real_distribution<double> uni(0, 1);
    std::normal_distribution<double> normal(0, 1);
    double heading = 2 * M_PI * uni(gen);  // in the u–v plane
    double x = 0, y = 0;                   // position in the plane
    double vx = p.speed * std::cos(heading), vy = p.speed * std::sin(heading);
    double arc = 0;                                    // sinusoid: distance along the heading
    double leg_end = 1 + 2 * uni(gen), stop_end = -1;  // stop-and-go, abrupt turns
    double ramp = 1;                                   // stop-and-go speed factor
    const double dt = m.dt_;
    // Singer: the acceleration is a first-order Gauss–Markov process of time constant τ
    // (a_{k+1} = ρ a_k + σ √(1 − ρ²) w, ρ = e^{−Δt/τ}); σ = v/τ makes a manoeuvre of one τ
    // change the velocity by about the speed itself.
    const double rho = std::exp(-dt / p.singer_tau);
    const double sigma_a = p.speed / p.singer_tau;
    double ax = 0, ay = 0;
    for (double t = 0; t <= p.duration + 1e-9; t += dt) {
      m.samples_.push_back(start + x * u + y * v);
      double step_x = 0, step_y = 0;
      switch (f) {
        case PathFamily::sinusoid: {
          const double k = 2 * M_PI / p.wavelength;
          const double slope = p.amplitude * k * std::cos(k * arc);
          const double ds = p.speed * dt / std::sqrt(1 + slope * slope);
          const double side = p.amplitude * (std::sin(k * (arc + ds)) - std::sin(k * arc));
          arc += ds;
          step_x = ds * std::cos(heading) - side * std::sin(heading);
          step_y = ds * std::sin(heading) + side * std::cos(heading);
          break;
        }
        case PathFamily::line:
          step_x = vx * dt;
          step_y = vy * dt;
          break;
        case PathFamily::singer: {
          ax = rho * ax + sigma_a * std::sqrt(1 - rho * rho) * normal(gen);
          ay = rho * ay + sigma_a * std::sqrt(1 - rho * rho) * normal(gen);
          vx += ax * dt;
          vy += ay * dt;
          const double n = std::hypot(vx, vy);
          if (n > 1e-12) {  // the speed held at v: the manoeuvre turns the target
            vx *= p.speed / n;
            vy *= p.speed / n;
          }
          step_x = vx * dt;
          step_y = vy * dt;
          break;
        }
        case PathFamily::stop_and_go: {
          if (stop_end < 0 && t >= leg_end) stop_end = t + 0.5 + 1.5 * uni(gen);  // stop
          if (stop_end >= 0 && t >= stop_end) {                                   // go again
            leg_end = t + 1 + 2 * uni(gen);
            stop_end = -1;
          }
          const double want = stop_end >= 0 ? 0.0 : 1.0;
          ramp += std::clamp(want - ramp, -dt / 0.2, dt / 0.2);
          step_x = ramp * vx * dt;
          step_y = ramp * vy * dt;
          break;
        }
        case PathFamily::abrupt_turns: {
          if (t >= leg_end) {
            const double turn = (60 + 90 * uni(gen)) * M_PI / 180 * (uni(gen) < 0.5 ? -1 : 1);
            heading += turn;
            vx = p.speed * std::cos(heading);
            vy = p.speed * std::sin(heading);
            leg_end = t + 1 + 2 * uni(gen);
          }
          step_x = vx * dt;
          step_y = vy * dt;
          break;
        }
        case PathFamily::circle:
          break;
      }
      x += step_x;
      y += step_y;
      // Reflect off the square's sides: the position mirrored, the velocity and heading too.
      const double w = p.half_width;
      if (std::abs(x) > w) {
        x = std::copysign(2 * w, x) - x;
        vx = -vx;
        ax = -ax;
        heading = M_PI - heading;
      }
      if (std::abs(y) > w) {
        y = std::copysign(2 * w, y) - y;
        vy = -vy;
        ay = -ay;
        heading = -heading;
      }
    }
    return m;
  }

  /// One pose of a recorded trajectory: time [s], the target's position [m] and orientation
  /// in the robot base.
  struct Waypoint {
    double t = 0;
    Vec3<double> position = Vec3<double>::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  };

  /// A recorded trajectory: poses in the robot base at increasing times from t = 0 (any
  /// rate), interpolated (position linearly, orientation by slerp); held at the last pose after
  /// the end. Throws std::invalid_argument if there are fewer than two, the first is not at
  /// t = 0, the times do not increase, or a value is not finite.
  static TargetMotion recorded(std::vector<Waypoint> waypoints) {
    require(waypoints.size() >= 2, "recorded: needs at least two poses");
    require(std::abs(waypoints.front().t) <= 1e-9, "recorded: the first pose must be at t = 0");
    for (std::size_t i = 0; i < waypoints.size(); ++i) {
      Waypoint& w = waypoints[i];
      require(std::isfinite(w.t) && all_finite(w.position) && all_finite(w.orientation.coeffs()),
              "recorded: every value must be finite");
      require(i == 0 || w.t > waypoints[i - 1].t, "recorded: the times must increase");
      require(w.orientation.norm() > 1e-6, "recorded: a quaternion is zero");
      w.orientation.normalize();
    }
    TargetMotion m;
    m.kind_ = Kind::recorded;
    m.origin_ = waypoints.front().position;
    m.waypoints_ = std::move(waypoints);
    return m;
  }

 private:
  enum class Kind { fixed, constant_velocity, circle, sinusoid, random_smooth, recorded };

  TargetState recorded_at(double t) const {
    const std::vector<Waypoint>& w = waypoints_;
    if (t >= w.back().t) return {w.back().position, Vec3<double>::Zero(), w.back().orientation};
    const auto it = std::upper_bound(w.begin(), w.end(), t,
                                     [](double x, const Waypoint& p) { return x < p.t; });
    const Waypoint& b = *it;
    const Waypoint& a = *(it - 1);
    const double span = b.t - a.t, s = (t - a.t) / span;
    return {(1 - s) * a.position + s * b.position, (b.position - a.position) / span,
            a.orientation.slerp(s, b.orientation)};
  }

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
  std::vector<Waypoint> waypoints_;
};

}  // namespace parallax::sim
