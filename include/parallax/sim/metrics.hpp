/// @file
/// What a closed-loop run measures (thesis Table 4.1's columns and ours) and one row of its
/// trace.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "parallax/core/types.hpp"

namespace parallax::sim {

/// Thesis Table 4.1's columns and ours.
struct Metrics {
  /// The first time the max feature error |s − s*| (true pixels) is below `converged_px`.
  double convergence_time_s = INFINITY;
  /// From then on it stays below (inf if it is above at the end, or the servo stopped).
  double settling_time_s = INFINITY;
  double final_error_px = INFINITY;  ///< max feature error at the end [px]
  double steady_error_px = 0;        ///< max feature error over the last third of the run [px]
  double angular_speed_t0_deg_s = 0, linear_speed_t0_cm_s = 0;
  double max_tracking_error_px = 0, rms_tracking_error_px = 0;
  /// The same max, over the cycles from `Scenario::tracking_start_s` on [px].
  double max_tracking_error_after_start_px = 0;
  double grasp_error_mm = INFINITY, grasp_time_s = INFINITY;
  bool grasped = false;
  int limit_events = 0;    ///< control cycles in which a joint limit acted
  int stopped_cycles = 0;  ///< control cycles in which the servo answered other than ok
  /// Camera frames in which some image point was not delivered (out of view, or not found by
  /// the front end).
  int lost_point_frames = 0;
  /// The mean commanded sensor twist (after the twist limits) over the last third of the run
  /// (vx, vy, vz [m/s], ωx, ωy, ωz [rad/s]): what persists once the servo has settled,
  /// e.g. the ω_z a rig calibration error leaves (thesis §5.6.2).
  Twist<double> steady_twist = Twist<double>::Zero();
  bool limits_respected = true;  ///< no joint ever outside its position limits

  /// A catch a gripper could make: the sensor within `Scenario::grasp_tolerance_mm` and
  /// `grasp_tolerance_deg` of the target-relative grasp pose for `grasp_dwell_s` on end, at
  /// some time of the run.
  bool caught = false;
  double catch_time_s = INFINITY;  ///< when that dwell ended (the gripper closed) [s]
  /// Position error [mm] and orientation error [deg] at `catch_time_s`, or at the end if no
  /// catch.
  double catch_error_mm = INFINITY, catch_error_deg = INFINITY;
  double final_angle_deg = INFINITY;  ///< orientation error at the end [deg]
  /// Tracking error (predicted − true image point, the larger over the points of a cycle,
  /// Euclidean [px]) over the cycles from `Scenario::tracking_start_s` on: p50, p95, max.
  double track_p50_px = 0, track_p95_px = 0, track_max_px = 0;
  /// Feature error |s − s*| (true image point − desired, the larger over the points of a
  /// cycle, Euclidean [px]) over the cycles from `Scenario::feature_start_s` on in which the
  /// target moves: p50, p95, max (0 if there are none).
  double feature_p50_px = 0, feature_p95_px = 0, feature_max_px = 0;
  int dropped_frames = 0;  ///< camera frames lost whole (`CameraModel::drop_probability`)
  /// The servo's pose offset from the grasp [mm], from the frames it was shown in the last
  /// `Scenario::grasp_dwell_s`: the length of the mean of their offsets (`servo::
  /// stereo_pose_offset`, or `servo::mono_pose_offset` at a fixed depth with 4 or more points);
  /// NaN for other servos or with no such frame.
  double pose_offset_mm = NAN;
  /// How far `pose_offset_mm` can be trusted: the standard deviation [mm] of the mean offset
  /// along its least certain direction, for the image noise the fits' own residuals show
  /// (`servo::PoseOffset::translation_covariance`, `residual_sq`); NaN where `pose_offset_mm`
  /// is.
  double pose_offset_sd_mm = NAN;
  /// The time from the capture of the newest frame the servo was shown to the end of the run
  /// [s]: what the target did then, no camera has seen.
  double unseen_s = NAN;
  /// How far the target may have gone in `unseen_s` beyond where the servo expects it [mm]:
  /// (the speed its pose fits show in the last `Scenario::grasp_dwell_s` + the fastest such
  /// speed since `Scenario::feature_start_s`) × `unseen_s`, a turn back at the fastest speed
  /// seen; infinite if the fits showed no speed. NaN where `pose_offset_mm` is, or with
  /// `Scenario::unseen_motion_check` or the pose check off.
  double unseen_motion_mm = NAN;
  /// Image points of the newest frame the servo was shown that its predictor refused as
  /// outliers, outside its filter's gate (`predict::FeatureBank::point_status`; 0 for a
  /// predictor that reports none): the newest image contradicts what the servo predicts.
  int newest_frame_outliers = 0;
  /// The servo's last answer; not_converged if that is ok but the servo's own last feature
  /// error (its predicted s − s*, the larger component over the points [px]) is above
  /// `Scenario::converged_px`, `pose_offset_mm` plus `Scenario::pose_check_sigmas` times
  /// `pose_offset_sd_mm` is above `Scenario::pose_check_mm`, that bound plus
  /// `unseen_motion_mm` is above `Scenario::miss_mm`, or
  /// `newest_frame_outliers` is above 0: what the servo itself knows, with no ground truth, so
  /// that a run ending far from the grasp (more than `Scenario::miss_mm`) is not reported ok.
  Status final_status = Status::ok;
};

/// One row of a run's trace.
struct TraceRow {
  double t;
  Eigen::VectorXd q;             ///< joints [rad or m]
  Vec3<double> sensor_position;  ///< in the robot base [m]
  Twist<double> twist;           ///< sensor frame
  Eigen::VectorXd features_px;   ///< true pixels now
  Eigen::VectorXd predicted_px;  ///< what the servo used
  Eigen::VectorXd error_px;      ///< e in pixels
  Status status = Status::ok;    ///< the servo's answer this cycle
  int visible = 0;               ///< image points in view
  /// The sensor against the target-relative grasp pose: distance [mm] and angle [deg].
  double grasp_error_mm = 0, grasp_error_deg = 0;
  /// A joint limit (position, speed or acceleration) cut the arm's command this cycle.
  bool limited = false;
};

}  // namespace parallax::sim
