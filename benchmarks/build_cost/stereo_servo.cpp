// build_cost.sh: one default 4-point stereo servo (triangulated depth, current L, no
// predictor, P law, pinv::Guarded), observe + update.
#include <parallax/servo/servo.hpp>

using StereoServo =
    parallax::servo::Servo<parallax::servo::StereoPoints<double, 4>, parallax::depth::Triangulated>;

parallax::Status stereo_step(StereoServo& servo, const StereoServo::FeatureVector& s, double t,
                             parallax::Twist<double>& twist) {
  servo.observe(t, s);
  return servo.update(t, twist);
}
