/// @file
/// Umbrella header of the library proper: every public header of core/, camera/, depth/,
/// interaction/, predict/, control/ and robot/, calib/hand_eye.hpp (Eigen only, unlike the
/// file loaders of calib/), and version.hpp. Two groups are left out on
/// purpose and have umbrellas of their own:
/// - `parallax/io.hpp` — the wire codecs and the UDP links (io/): POSIX sockets, not portable
///   C++, and not needed by a program that only computes twists;
/// - `parallax/sim.hpp` — the closed-loop simulator (sim/): allocates, pulls in <random> and
///   <deque>, and is for offline runs, not for the control path;
/// - `parallax/vision.hpp` — images and colour-marker detection (vision/): a program
///   that receives features over the wire does not pay for the pixel code.
/// `tests/CMakeLists.txt` checks that every public header is reached by exactly these four.
#pragma once

#include "parallax/calib/hand_eye.hpp"
#include "parallax/camera/distortion.hpp"
#include "parallax/camera/features.hpp"
#include "parallax/camera/pinhole.hpp"
#include "parallax/camera/stereo_rig.hpp"
#include "parallax/control/guards.hpp"
#include "parallax/control/law.hpp"
#include "parallax/control/limits.hpp"
#include "parallax/core/clock.hpp"
#include "parallax/core/pinv.hpp"
#include "parallax/core/twist.hpp"
#include "parallax/core/types.hpp"
#include "parallax/depth/fixed.hpp"
#include "parallax/depth/triangulation.hpp"
#include "parallax/interaction/choice.hpp"
#include "parallax/interaction/point.hpp"
#include "parallax/interaction/stereo.hpp"
#include "parallax/predict/ekf.hpp"
#include "parallax/predict/feature_bank.hpp"
#include "parallax/predict/filter.hpp"
#include "parallax/predict/filters.hpp"
#include "parallax/predict/imm.hpp"
#include "parallax/predict/kalman.hpp"
#include "parallax/predict/rls.hpp"
#include "parallax/predict/turn.hpp"
#include "parallax/predict/ukf.hpp"
#include "parallax/robot/denso_vp6242.hpp"
#include "parallax/robot/joint_limits.hpp"
#include "parallax/robot/joint_space.hpp"
#include "parallax/robot/puma_260.hpp"
#include "parallax/robot/serial_chain.hpp"
#include "parallax/servo/ego_history.hpp"
#include "parallax/servo/feature.hpp"
#include "parallax/servo/feature_stack.hpp"
#include "parallax/servo/image_points.hpp"
#include "parallax/servo/pose_check.hpp"
#include "parallax/servo/servo.hpp"
#include "parallax/servo/stereo_point_3d.hpp"
#include "parallax/version.hpp"
