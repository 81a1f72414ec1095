/// @file
/// The task of a closed-loop run: the target's points and motion, where the sensor starts, the
/// grasp pose, the duration and rates, and the thresholds the metrics use.
#pragma once

#include <Eigen/Core>

#include "parallax/core/types.hpp"
#include "parallax/sim/target_motion.hpp"

namespace parallax::sim {

/// The task: target geometry and motion, where the sensor starts and where it should end.
struct Scenario {
  /// The target's points in its own frame [m], one per column, in the servo's feature order;
  /// as many as the servo has points (checked by `run_closed_loop`).
  Eigen::Matrix3Xd target_points;
  Pose<double> sensor_T_target0 =
      Pose<double>::Identity();  ///< the target as the sensor sees it at t = 0
  Pose<double> target_T_grasp =
      Pose<double>::Identity();  ///< the sensor pose at the grasp, in the target frame
  TargetMotion motion = TargetMotion::fixed(Vec3<double>::Zero());  ///< displacement of the target
  double duration = 10.0;                                           ///< [s]
  double control_rate = 1000.0;                                     ///< [Hz]
  double converged_px = 5.0;        ///< convergence: max feature error below this [px]
  double grasp_tolerance_mm = 5.0;  ///< grasped: sensor within this of the grasp pose
  /// A catch (`Metrics::caught`) also needs the sensor's orientation within this of the grasp
  /// pose's [deg], both held for `grasp_dwell_s` [s] (a gripper's closing time).
  double grasp_tolerance_deg = 2.0;
  double grasp_dwell_s = 0.3;
  /// A run that ends farther than this from the grasp pose [mm] is a miss (the catch
  /// Monte Carlo checks that `Metrics::final_status` is then not ok).
  double miss_mm = 20.0;
  /// The servo also checks its pose: the sensor's offset from the grasp pose, from each frame
  /// the servo was shown and s* — triangulated for a stereo servo with 3 or more points
  /// (`servo::stereo_pose_offset`), fitted at the servo's fixed depth Z* for a mono one with 4
  /// or more (`servo::mono_pose_offset`) — and averaged over the frames of the last
  /// `grasp_dwell_s` (the mean offset, so that the noise of single frames averages out). Above
  /// this [mm] the final status is not_converged even if the feature error is small (an orbit
  /// about the target, which the image points show as a fraction of a pixel). Infinity turns it
  /// off.
  double pose_check_mm = 15.0;
  /// The pose check asks the offset to be within `pose_check_mm` by this many of its standard
  /// deviations (`Metrics::pose_offset_sd_mm`, from the image noise the fits' residuals show):
  /// one camera can hardly tell a tilt and shift of a small target from no offset at all, and
  /// then cannot vouch for its grasp. 0 checks the offset alone.
  double pose_check_sigmas = 3.0;
  /// The pose check also allows for what no frame showed: the time since the newest frame the
  /// servo was shown was captured (`Metrics::unseen_s`, a frame's latency and up to a frame
  /// period). The target may have turned back then at the fastest speed the servo's pose fits
  /// have shown since `feature_start_s` (`Metrics::unseen_motion_mm`), so the pose check's
  /// bound plus that must be within `miss_mm`. false (or the pose check off) turns this part
  /// off.
  bool unseen_motion_check = true;
  /// `Metrics::max_tracking_error_after_start_px` counts from this time on [s]: past a
  /// predictor's start-up (two frames for its first velocity, then its transient).
  double tracking_start_s = 0.5;
  /// The feature error percentiles (`Metrics::feature_p95_px`, …) count from this time on
  /// [s], past the servo's approach, and only while the target moves (faster than 1 mm/s).
  double feature_start_s = 3.0;
};

}  // namespace parallax::sim
