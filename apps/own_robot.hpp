// The servo half of parallax_own_robot (apps/own_robot.cpp): the task and the run on the
// loaded rig and arm. Two units, so that loading files and instantiating the servo do not
// share one compile.
#pragma once
#include <parallax/calib/files.hpp>
#include <parallax/robot/urdf.hpp>
#include <string>
#include <vector>

namespace own_robot {

struct Options {
  std::string stereo, hand_eye, urdf, base, tip, q0;
  bool moving = false;
  double duration = 12;
};

/// Servos the loaded arm (6 or 7 joints) onto the task's target in the simulator and prints
/// the result. Returns the program's exit code: 0 grasped, 1 not grasped or an arm of another
/// size, 2 a --q0 outside the joint limits.
int run(const Options& o, const parallax::calib::StereoCalibration& pair,
        const parallax::Pose<double>& flange_T_sensor, const parallax::robot::UrdfChain& chain,
        const std::vector<double>& q0);

}  // namespace own_robot
