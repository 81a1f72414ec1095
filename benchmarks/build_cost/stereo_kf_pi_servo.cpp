// build_cost.sh: a 4-point stereo servo with a constant-velocity KF bank and the PI law,
// observe + update.
#include <parallax/predict/kalman.hpp>
#include <parallax/servo/servo.hpp>

using KfBank = parallax::predict::Bank<
    parallax::predict::KalmanFilter<parallax::predict::ConstantVelocity<double>>>;
using KfPiServo =
    parallax::servo::Servo<parallax::servo::StereoPoints<double, 4>, parallax::depth::Triangulated,
                           parallax::interaction::Current, KfBank,
                           parallax::control::ProportionalIntegral>;

parallax::Status kf_pi_step(KfPiServo& servo, const KfPiServo::FeatureVector& s, double t,
                            parallax::Twist<double>& twist) {
  servo.observe(t, s);
  return servo.update(t, twist);
}
