// build_cost.sh: one default 4-point mono servo (fixed depth, current L, no predictor,
// P law, pinv::Guarded), observe + update.
#include <parallax/servo/servo.hpp>

using MonoServo =
    parallax::servo::Servo<parallax::servo::MonoPoints<double, 4>, parallax::depth::Fixed>;

parallax::Status mono_step(MonoServo& servo, const MonoServo::FeatureVector& s, double t,
                           parallax::Twist<double>& twist) {
  servo.observe(t, s);
  return servo.update(t, twist);
}
