/// @file
/// The simulated cameras of the closed loop: the pinhole model every camera of the rig shares,
/// pixel noise, quantization, frame rate and latency, a true rig apart from the servo's
/// calibration, and the front-end hook that replaces exact projections (e.g. by rendered and
/// detected images).
#pragma once

#include <optional>

#include "parallax/camera/pinhole.hpp"
#include "parallax/camera/stereo_rig.hpp"
#include "parallax/core/types.hpp"

namespace parallax::sim {

/// What a simulated camera frame delivers, when it is not the exact projection plus noise:
/// e.g. `sim::PixelFrontEnd` (sim/pixel_front_end.hpp) renders the images and detects the
/// markers in them. Called once per camera frame by `run_closed_loop`.
class FrontEnd {
 public:
  virtual ~FrontEnd() = default;
  /// The frame at time `t` [s]: `camera_T_target[k]` is the true pose of the target in camera
  /// k (`cameras` = 1: the mono camera; 2: left, right). Writes `px` and `valid` for the
  /// `points` target points in the simulator's order (mono: p1, p2, …, 2 doubles each;
  /// stereo: l1, r1, l2, r2, …), pixels as `PinholeCamera::project` gives them (distorted).
  /// A point the front end did not find is `valid = false` (its pixels are then ignored).
  virtual void measure(double t, const Pose<double>* camera_T_target, int cameras, int points,
                       double* px, bool* valid) = 0;
};

/// The simulated cameras (every camera of the rig is this one).
struct CameraModel {
  PinholeCamera<double> camera = PinholeCamera<double>::thesis_simulation();
  double noise_px = 0.0;     ///< σ of Gaussian pixel noise (exact projections only)
  bool quantize = false;     ///< round pixels to integers (exact projections only)
  double frame_rate = 30.0;  ///< [Hz]
  double latency = 0.0;      ///< capture → servo [s]
  /// Each frame's latency is `latency` plus a uniform draw in [0, latency_jitter] [s]; frames
  /// still reach the servo in capture order (a late one holds up the next).
  double latency_jitter = 0.0;
  double drop_probability = 0.0;  ///< each frame is lost whole with this probability
  /// One target point hidden from every camera from `occlusion_from` to `occlusion_to` [s]
  /// (as if a hand covered one marker); −1: none.
  int occluded_point = -1;
  double occlusion_from = 0.0, occlusion_to = 0.0;
  /// The seed of the pixel noise; latency jitter, dropped frames use their own stream of it,
  /// so that turning them on does not change the noise.
  unsigned seed = 1;
  /// Where the rig's cameras really are, if not where the servo's calibration
  /// (`Config::features.rig`) puts them: a calibration error (thesis §5.6.2). The
  /// images and the metrics' true pixels come from this rig (and s*, see `taught_desired`);
  /// the servo's interaction matrix and triangulation from its own.
  std::optional<StereoRig<double>> true_rig;
  /// With `true_rig`: true, s* is taught by showing (what the true cameras see at the grasp
  /// pose); false, s* is computed from the servo's calibrated rig, as pixels written down
  /// from the model would be.
  bool taught_desired = true;
  /// If set, each frame's pixels come from it, not from the exact projection (`noise_px` and
  /// `quantize` are then not applied). Not owned; one front end per concurrent run.
  FrontEnd* front_end = nullptr;
};

}  // namespace parallax::sim
