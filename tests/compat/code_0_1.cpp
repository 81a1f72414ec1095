// Code written against Parallax 0.1, with its spellings: it must still build against 0.2, with
// a deprecation warning that names each new spelling (tests/compat/check_compat.cmake).
#include <parallax/control/servo.hpp>
#include <parallax/io/framed.hpp>
#include <parallax/io/joint_command_writer.hpp>
#include <parallax/io/rc8_sim.hpp>
#include <parallax/parallax.hpp>
#include <parallax/vision.hpp>

int main() {
  using namespace parallax;
  using StereoServo = Servo<StereoPoints<double, 4>, depth::Triangulated>;
  using MonoServo = Servo<MonoPoints<double, 4>, depth::Fixed>;
  StereoServo::Config sc;
  sc.desired << 0.1, 0.1, 0.0, 0.1, -0.1, 0.1, -0.2, 0.1, -0.1, -0.1, -0.2, -0.1, 0.1, -0.1, 0.0,
      -0.1;
  StereoServo stereo(sc);
  MonoServo::Config mc;
  mc.desired << 0.1, 0.1, -0.1, 0.1, -0.1, -0.1, 0.1, -0.1;
  MonoServo mono(mc);
  const ServoState<double, 16>& state = stereo.state();
  predict::Filter<predict::ConstantVelocity<double>, predict::Method::kalman> kf;
  io::Codec codec = io::Codec::raw;
  const bool parsed = io::parse_codec("framed", &codec) && io::to_string(codec)[0] == 'f';
  const io::bcap::Rc8Sim rc8{io::bcap::Rc8Config{}};
  (void)rc8;
  const depth::FixedDepth<double> z(1.0);
  const control::JointLimits<double, 6> limits{};
  (void)limits;
  const io::framed::StereoFeatures message{};
  using Kf = predict::KalmanFilter<predict::ConstantVelocity<double>>;
  const Kf::Gain gain = Kf::Gain::Zero();
  const predict::FeatureBank<Kf, 4>::Points points = predict::FeatureBank<Kf, 4>::Points::Zero();
  Eigen::Matrix<double, 8, 1> pair_s;
  std::array<bool, 4> pair_valid{};
  vision::PairStatus<2> pair_status{};
  const Status pair_st = vision::stereo_marker_features<2>(
      {}, {}, PinholeCamera<double>{}, PinholeCamera<double>{}, StereoRig<double>::parallel(0.1),
      pair_s, pair_valid, pair_status);
  return static_cast<int>(state.features(0) + kf.position()(0) + mono.state().features(0) +
                          gain(0, 0) + points(0, 0) + parsed + z.depth() + message.count +
                          (pair_st == Status::ok));
}
