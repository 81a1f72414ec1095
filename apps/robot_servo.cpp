// parallax_robot's servo (apps/robot_servo.hpp): the servo of the in-process run
// (thesis/experiments_impl.hpp, run_one with the coordinated-turn EKF bank and the PI law).
#include "robot_servo.hpp"

#include "thesis/experiments_impl.hpp"

namespace lab {

namespace {
using Filter = predict::ExtendedKalmanFilter<predict::CoordinatedTurn<double>>;
using ServoT =
    servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated, interaction::Current,
                 predict::Bank<Filter>, control::ProportionalIntegral, pinv::DampedLeastSquares>;

ServoT::Config config_for(const Scene& scene, const RobotServo::Tuning* tuning) {
  thesis::PredictorTuning noise = scene.tuning;
  if (tuning != nullptr) {
    noise.measurement_sigma_px = tuning->measurement_sigma_px;
    noise.initial_variance_px2 = tuning->initial_variance_px2;
    noise.max_missing_frames = tuning->max_missing_frames;
    noise.ct_linear_accel_px = tuning->linear_acceleration_px;
    noise.ct_angular_accel = tuning->angular_acceleration;
  }
  const thesis::detail::MovingArgs args{thesis::Camera::verged,
                                        thesis::MovingLaw::integral,
                                        scene.sc,
                                        scene.setup,
                                        noise,
                                        scene.cam,
                                        scene.arm,
                                        false,
                                        1};
  ServoT::Config cfg;
  cfg.features.rig = scene.rig;
  cfg.predictor = thesis::detail::make_bank<Filter>(thesis::detail::turn_model(args), noise,
                                                    scene.cam.camera.fx, scene.setup.ego_motion);
  cfg.law.gain = control::Gain::constant(scene.setup.moving_gain);
  cfg.law.integral_gain = scene.setup.integral_gain;
  cfg.desired = thesis::desired_features<ServoT>(cfg, scene.cam, scene.sc);
  cfg.min_points = 3;  // as the in-process run: "at least 3 feature points in view" (§4.2.2)
  if (tuning != nullptr) {
    cfg.law.gain = control::Gain::constant(tuning->gain);
    cfg.law.integral_gain = tuning->integral_gain;
    cfg.stale_timeout = tuning->stale_timeout_s;
    cfg.min_points = tuning->min_points;
  }
  return cfg;
}
}  // namespace

struct RobotServo::Impl {
  Impl(const Scene& s, const RobotServo::Tuning* tuning)
      : camera(s.cam.camera),
        servo(config_for(s, tuning)),
        desired(sim::detail::to_pixels<16>(s.cam, servo.config().desired)) {}
  PinholeCamera<double> camera;
  ServoT servo;
  Eigen::Matrix<double, 16, 1> desired;
};

RobotServo::RobotServo(const Scene& scene, const Tuning* tuning)
    : impl_(std::make_unique<Impl>(scene, tuning)) {}
RobotServo::~RobotServo() = default;

void RobotServo::observe(double t_capture, const double left_px[4][2], const double right_px[4][2],
                         const bool left_valid[4], const bool right_valid[4]) noexcept {
  PixelPoints<double, 4> left, right;
  for (int i = 0; i < 4; ++i) {
    left.col(i) << left_px[i][0], left_px[i][1];
    right.col(i) << right_px[i][0], right_px[i][1];
  }
  ServoT::FeatureVector s;
  ServoT::Mask valid;
  (void)stereo_features(impl_->camera, impl_->camera, left, right, s, valid);
  for (std::size_t i = 0; i < 4; ++i) {
    valid[2 * i] = valid[2 * i] && left_valid[i];
    valid[2 * i + 1] = valid[2 * i + 1] && right_valid[i];
  }
  (void)impl_->servo.observe(t_capture, s, valid);
}

Status RobotServo::update(double t, Twist<double>& v) noexcept { return impl_->servo.update(t, v); }

void RobotServo::set_executed_twist(const Twist<double>& v) noexcept {
  (void)impl_->servo.set_executed_twist(v);
}

void RobotServo::predicted(double px[16], bool used[4]) const noexcept {
  const ServoT::FeatureVector& s = impl_->servo.state().features;
  for (int i = 0; i < 8; ++i) {
    const Vec2<double> p = impl_->camera.to_pixel(Vec2<double>(s.segment<2>(2 * i)));
    px[2 * i] = p(0);
    px[2 * i + 1] = p(1);
  }
  for (int i = 0; i < 4; ++i)
    used[i] = !impl_->servo.predictor().lost(2 * i) && !impl_->servo.predictor().lost(2 * i + 1);
}

const double* RobotServo::desired_px() const noexcept { return impl_->desired.data(); }

}  // namespace lab
