// parallax_robot's servo behind a small interface: the stereo EKF servo with the PI
// law of the in-process run, built in its own unit (robot_servo.cpp) so that the program's
// loop and its I/O compile apart from the servo's templates (build cost). Not part of
// the library: a helper of parallax_robot.
#pragma once

#include <memory>

#include "lab_scene.hpp"

namespace lab {

class RobotServo {
 public:
  /// What a servo parameter file may set (the rest is the scene's): the PI law's gains, the
  /// watchdog, the fewest points and the coordinated-turn EKF's noise [px, px², px/s², rad/s²].
  struct Tuning {
    double gain, integral_gain, stale_timeout_s;
    int min_points;
    double measurement_sigma_px, initial_variance_px2;
    int max_missing_frames;
    double linear_acceleration_px, angular_acceleration;
  };
  /// The in-process run's servo; with `tuning`, its law, watchdog and fewest points instead.
  explicit RobotServo(const Scene& scene, const Tuning* tuning = nullptr);
  ~RobotServo();
  RobotServo(const RobotServo&) = delete;
  RobotServo& operator=(const RobotServo&) = delete;

  /// One feature set: pixels per point in each image, and which were seen. Allocation-free.
  void observe(double t_capture, const double left_px[4][2], const double right_px[4][2],
               const bool left_valid[4], const bool right_valid[4]) noexcept;
  /// The twist at `t`; ok, or why not (the servo's own status). Allocation-free.
  Status update(double t, Twist<double>& v) noexcept;
  void set_executed_twist(const Twist<double>& v) noexcept;
  /// After an ok update: the predicted pixels [u_l, v_l, u_r, v_r] per point, and which points
  /// the predictor tracks in both images.
  void predicted(double px[16], bool used[4]) const noexcept;
  /// s* in pixels, in the same order.
  const double* desired_px() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lab
