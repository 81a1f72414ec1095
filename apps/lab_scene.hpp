// The scene both processes of the thesis's two-PC system know: the §5.6 moving
// target from images — the C270 rig verged 15° per camera, 30 Hz with one frame of
// latency, the random planar target motion of `seed`, the parallax setting's stereo EKF bank
// and PI law — exactly as the in-process run `run_pixel_experiment(parallax, moving, verged,
// ekf, pixels, seed)` builds it, so that the three-process run stands beside that one.
// Not part of the library: a helper of parallax_vision and parallax_robot.
#pragma once

#include <cstdio>
#include <parallax/io/rt_loop.hpp>
#include <string>

#include "thesis/pixels.hpp"

namespace lab {

using namespace parallax;

struct Scene {
  thesis::PixelSetup px;
  thesis::ThesisSetup setup;
  thesis::PredictorTuning tuning;
  thesis::CameraModel cam;
  thesis::ArmModel arm;
  thesis::Scenario sc;
  StereoRig<double> rig;       ///< the servo's (calibrated) rig
  StereoRig<double> true_rig;  ///< where the cameras really are (the same: no calibration error)
  unsigned seed;

  explicit Scene(unsigned s)
      : setup(thesis::pixel_thesis_setup(thesis::Setting::parallax, px)),
        tuning(thesis::tuning_for(thesis::Setting::parallax)),
        cam(thesis::pixel_camera(px, s)),
        rig(thesis::rig_for(thesis::Camera::verged, setup, thesis::Task::moving)),
        true_rig(thesis::true_rig(thesis::Camera::verged, px)),
        seed(s) {
    cam.true_rig = true_rig;
    cam.taught_desired = px.taught_desired;
    sc = thesis::pixel_scenario(thesis::Task::moving, px, setup, cam, arm, s);
  }

  /// The target in the robot base at world time t [s].
  Pose<double> w_T_target(double t) const {
    Pose<double> p = arm.arm.forward(arm.q0) * arm.flange_T_sensor * sc.sensor_T_target0;
    p.translation() += sc.motion.state(t).position - sc.motion.state(0).position;
    return p;
  }
};

/// World time 0 on CLOCK_MONOTONIC, shared by every process of a run through a file: the first
/// process to start writes it, a process that (re)starts later reads it, so that a vision
/// process started again after a fault sees the target where it is by then.
inline std::int64_t world_epoch_ns(const std::string& path, std::int64_t start_delay_ns) {
  if (path.empty()) return io::monotonic_ns() + start_delay_ns;
  if (std::FILE* f = std::fopen(path.c_str(), "r")) {
    long long v = 0;
    const int got = std::fscanf(f, "%lld", &v);
    std::fclose(f);
    if (got == 1 && v > 0) return static_cast<std::int64_t>(v);
  }
  const std::int64_t e = io::monotonic_ns() + start_delay_ns;
  if (std::FILE* f = std::fopen(path.c_str(), "w")) {
    std::fprintf(f, "%lld\n", static_cast<long long>(e));
    std::fclose(f);
  }
  return e;
}

}  // namespace lab
