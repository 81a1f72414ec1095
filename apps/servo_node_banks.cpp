// The filter banks of parallax_servo_node (servo_node.hpp): the servo loop with the
// constant-velocity KF or the coordinated-turn EKF per image point.
#include "servo_node.hpp"

namespace servo_node {

int run_with_bank(const Options& o, const calib::ServoParams& p) {
  const double f = p.rig.left.fx;  // the filters run in normalized coordinates
  switch (p.filter) {
    case calib::ServoParams::Filter::none:
      break;  // servo_node.cpp runs it
    case calib::ServoParams::Filter::kf_constant_velocity: {
      predict::Bank<predict::KalmanFilter<predict::ConstantVelocity<double>>> b;
      b.model = predict::ConstantVelocity<double>(p.acceleration_px / f);
      b.config.measurement_sigma = p.measurement_sigma_px / f;
      b.config.initial_variance = p.initial_variance_px2 / (f * f);
      b.max_missing_frames = p.max_missing_frames;
      return run(o, p, b);
    }
    case calib::ServoParams::Filter::ekf_coordinated_turn: {
      predict::Bank<predict::ExtendedKalmanFilter<predict::CoordinatedTurn<double>>> b;
      b.model =
          predict::CoordinatedTurn<double>(p.linear_acceleration_px / f, p.angular_acceleration);
      b.config.measurement_sigma = p.measurement_sigma_px / f;
      b.config.initial_variance = p.initial_variance_px2 / (f * f);
      b.max_missing_frames = p.max_missing_frames;
      return run(o, p, b);
    }
  }
  return 1;
}

}  // namespace servo_node
