/// @file
/// A recorded target trajectory from a CSV file, for the closed-loop simulator and
/// `parallax_catch --trajectory`. The format (docs/simulation.md, "Recorded trajectories"):
///
///     t,x,y,z,qx,qy,qz,qw
///     0,0.41,0.02,0.18,0,0,0,1
///     0.01,0.41,0.0202,0.18,0,0,0,1
///
/// one header line exactly as above, then one pose per line: t in seconds from 0, increasing,
/// at any rate (the motion interpolates); x, y, z the target frame's origin in the robot base
/// [m]; qx, qy, qz, qw the target frame's orientation in the robot base (a unit quaternion,
/// Hamilton convention, as ROS's geometry_msgs/Quaternion and Eigen::Quaterniond). Blank
/// lines and `\r` line ends are accepted. A bad file is refused whole with its name, the line
/// and the reason. Not on the control path.
#pragma once

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallax/sim/target_motion.hpp"

namespace parallax::sim {

namespace trajectory_detail {

inline void fail(const std::string& name, long line, const std::string& why) {
  throw std::invalid_argument("parallax::sim::trajectory: " + name +
                              (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + why);
}

inline std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return s.substr(a, b - a);
}

}  // namespace trajectory_detail

/// The trajectory in `in` (`name` is the file name used in error messages).
inline TargetMotion read_trajectory(std::istream& in, const std::string& name = "<stream>") {
  using trajectory_detail::fail;
  static const char* const kColumns[8] = {"t", "x", "y", "z", "qx", "qy", "qz", "qw"};
  std::string line;
  long n = 0;
  bool header = false;
  std::vector<TargetMotion::Waypoint> poses;
  while (std::getline(in, line)) {
    ++n;
    const std::string text = trajectory_detail::trim(line);
    if (text.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream ss(text);
    std::string f;
    while (std::getline(ss, f, ',')) fields.push_back(trajectory_detail::trim(f));
    if (!text.empty() && text.back() == ',') fields.emplace_back();
    if (!header) {
      bool ok = fields.size() == 8;
      for (std::size_t i = 0; ok && i < 8; ++i) ok = fields[i] == kColumns[i];
      if (!ok) fail(name, n, "the header must be t,x,y,z,qx,qy,qz,qw, not '" + text + "'");
      header = true;
      continue;
    }
    if (fields.size() != 8)
      fail(name, n,
           "expected 8 values (t,x,y,z,qx,qy,qz,qw), found " + std::to_string(fields.size()));
    double v[8];
    for (int i = 0; i < 8; ++i) {
      const std::string& s = fields[static_cast<std::size_t>(i)];
      char* end = nullptr;
      v[i] = s.empty() ? NAN : std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size())
        fail(name, n, std::string("column ") + kColumns[i] + " is not a number: '" + s + "'");
      if (!std::isfinite(v[i]))
        fail(name, n, std::string("column ") + kColumns[i] + " is not finite: '" + s + "'");
    }
    if (poses.empty() && std::abs(v[0]) > 1e-9)
      fail(name, n, "the first pose must be at t = 0, not " + fields[0]);
    if (!poses.empty() && !(v[0] > poses.back().t))
      fail(name, n, "t = " + fields[0] + " does not increase");
    if (std::abs(v[1]) > 100 || std::abs(v[2]) > 100 || std::abs(v[3]) > 100)
      fail(name, n, "a position is more than 100 m from the base");
    const double qn = std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
    if (std::abs(qn - 1) > 1e-3)
      fail(name, n, "the quaternion is not a unit one (norm " + std::to_string(qn) + ")");
    TargetMotion::Waypoint w;
    w.t = v[0];
    w.position = Vec3<double>(v[1], v[2], v[3]);
    w.orientation = Eigen::Quaterniond(v[7], v[4], v[5], v[6]).normalized();
    poses.push_back(w);
  }
  if (in.bad()) fail(name, n, "read error");
  if (!header) fail(name, 0, "empty: no header line t,x,y,z,qx,qy,qz,qw");
  if (poses.size() < 2) fail(name, 0, "needs at least two poses");
  return TargetMotion::recorded(std::move(poses));
}

/// The trajectory in the file at `path` (throws std::invalid_argument naming the file, the
/// line and the reason).
inline TargetMotion load_trajectory(const std::string& path) {
  std::ifstream in(path);
  if (!in) trajectory_detail::fail(path, 0, "cannot be opened");
  return read_trajectory(in, path);
}

}  // namespace parallax::sim
