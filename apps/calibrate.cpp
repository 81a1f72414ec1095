// parallax_calibrate: calibration steps that take files and write files.
//
//   parallax_calibrate hand-eye --poses STATIONS.yaml --out HAND_EYE.yaml
//
// hand-eye: the flange → sensor pose of an eye-in-hand rig from stations (the flange in the
// base, the target in the sensor frame; docs/calibration.md), by Park & Martin's A X = X B;
// prints the residuals and writes the hand-eye YAML that calib::load_hand_eye and the
// programs read.
#include <cmath>
#include <cstdio>
#include <exception>
#include <parallax/calib/files.hpp>
#include <parallax/calib/hand_eye.hpp>
#include <string>
#include <vector>

#include "cli.hpp"

int main(int argc, char** argv) {
  std::string poses, out;
  std::vector<std::string> command;
  cli::Parser cli("parallax_calibrate", "hand-eye --poses FILE --out FILE",
                  "hand-eye: solves A X = X B (Park & Martin) for the flange -> sensor pose\n"
                  "from stations, each the flange in the robot base and the target in the\n"
                  "sensor frame (docs/calibration.md); prints the residuals and writes the\n"
                  "hand-eye YAML. Exits 1 if the stations cannot determine the pose.");
  cli.text("--poses", &poses, "FILE", "the stations (YAML: stations: [...])");
  cli.text("--out", &out, "FILE", "where to write flange_T_sensor");
  cli.positionals(&command);
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;
  if (command.size() != 1 || command[0] != "hand-eye") {
    if (command.empty())
      std::fprintf(stderr, "parallax_calibrate: say the step: hand-eye\n");
    else
      std::fprintf(stderr, "parallax_calibrate: unexpected argument %s: the step is hand-eye\n",
                   command.back().c_str());
    return 2;
  }
  if (poses.empty() || out.empty()) {
    std::fprintf(stderr, "parallax_calibrate: hand-eye needs --poses FILE and --out FILE\n");
    return 2;
  }
  try {
    const parallax::calib::HandEyeStations st = parallax::calib::load_hand_eye_stations(poses);
    const parallax::calib::HandEye he =
        parallax::calib::solve_hand_eye(st.base_T_flange, st.sensor_T_target);
    parallax::calib::save_hand_eye(out, he.flange_T_sensor);
    const parallax::Vec3<double> t = he.flange_T_sensor.translation();
    const Eigen::AngleAxisd aa(he.flange_T_sensor.linear());
    std::printf("parallax_calibrate hand-eye: %d stations, %d motions\n", he.stations, he.motions);
    std::printf(
        "  flange_T_sensor: translation [%.6f, %.6f, %.6f] m, rotation %.4f deg about "
        "[%.4f, %.4f, %.4f]\n",
        t.x(), t.y(), t.z(), aa.angle() * 180 / M_PI, aa.axis().x(), aa.axis().y(), aa.axis().z());
    std::printf(
        "  residuals: rotation rms %.4f deg, translation rms %.3f mm, target spread "
        "%.3f mm\n",
        he.rotation_rms_rad * 180 / M_PI, he.translation_rms_m * 1e3, he.target_spread_m * 1e3);
    std::printf("  wrote %s\n", out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "parallax_calibrate: %s\n", e.what());
    return 1;
  }
  return 0;
}
