// 08 — your own cameras and robot (docs/own_robot.md): load a stereo calibration
// written by OpenCV, the hand–eye pose, and the arm from its URDF, then servo the arm onto a
// target in the simulator, with the loaded rig on the loaded arm:
//   parallax_own_robot --stereo FILE.yml --hand-eye FILE.yaml --urdf FILE.urdf --base LINK
//                      --tip LINK --q0 Q1,Q2,... [--moving] [--duration S]
// The arm may have 6 or 7 joints (fixed at compile time: the servo's fast path); a file or
// option that is wrong exits 1 or 2 with a message naming it. Prints the result and exits 0
// when the sensor reached the grasp pose (within 5 mm).
#include "own_robot.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"

namespace {

using namespace parallax;
using own_robot::Options;

/// "a,b,c" → numbers; false on anything else.
bool parse_list(const std::string& text, std::vector<double>& out) {
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v)) return false;
    out.push_back(v);
  }
  return !out.empty();
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  cli::Parser cli(
      "parallax_own_robot",
      "--stereo FILE.yml --hand-eye FILE.yaml --urdf FILE.urdf --base LINK --tip LINK --q0 "
      "Q1,Q2,... "
      "[--moving] [--duration S]",
      "Loads an OpenCV stereo calibration, a hand-eye pose and an arm from its URDF (6 or 7\n"
      "joints), and servos the arm onto a 4-point target in the simulator. Exits 0 if it grasps.");
  cli.text("--stereo", &o.stereo, "FILE.yml", "OpenCV stereo calibration (K1 D1 K2 D2 R T)");
  cli.text("--hand-eye", &o.hand_eye, "FILE.yaml", "flange_T_sensor (docs/calibration.md)");
  cli.text("--urdf", &o.urdf, "FILE.urdf", "the arm");
  cli.text("--base", &o.base, "LINK", "the URDF's base link");
  cli.text("--tip", &o.tip, "LINK", "the URDF's tip link (the flange the hand-eye pose is on)");
  cli.text("--q0", &o.q0, "Q1,Q2,...", "the start joints [rad or m], one per joint");
  cli.flag("--moving", &o.moving, "the target moves at 1 cm/s (else it stands still)");
  cli.number("--duration", &o.duration, "(1, 120]", "s", "run length");
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;
  for (const auto& [value, name] : {std::pair{&o.stereo, "--stereo"},
                                    {&o.hand_eye, "--hand-eye"},
                                    {&o.urdf, "--urdf"},
                                    {&o.base, "--base"},
                                    {&o.tip, "--tip"},
                                    {&o.q0, "--q0"}})
    if (value->empty()) {
      std::fprintf(stderr, "parallax_own_robot: %s is required (--help)\n", name);
      return 2;
    }
  std::vector<double> q0;
  if (!parse_list(o.q0, q0)) {
    std::fprintf(stderr, "parallax_own_robot: --q0 must be a comma-separated list of numbers\n");
    return 2;
  }
  try {
    const calib::StereoCalibration pair = calib::load_stereo(o.stereo);
    const Pose<double> flange_T_sensor = calib::load_hand_eye(o.hand_eye);
    const robot::UrdfChain chain = robot::load_urdf(o.urdf, o.base, o.tip);
    std::printf(
        "loaded: rig baseline %.4f m, left fx %.1f px, %d x %d; hand-eye t = (%.3f, %.3f, %.3f) m; "
        "%d joints from %s to %s\n",
        pair.rig.baseline(), pair.left.fx, pair.left.width, pair.left.height,
        flange_T_sensor.translation().x(), flange_T_sensor.translation().y(),
        flange_T_sensor.translation().z(), chain.joints(), o.base.c_str(), o.tip.c_str());
    if (static_cast<int>(q0.size()) != chain.joints()) {
      std::fprintf(stderr, "parallax_own_robot: --q0 has %zu values, the arm %d joints\n",
                   q0.size(), chain.joints());
      return 2;
    }
    return own_robot::run(o, pair, flange_T_sensor, chain, q0);
  } catch (const calib::FileError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  } catch (const robot::UrdfError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "parallax_own_robot: %s\n", e.what());
    return 1;
  }
}
