#include <gtest/gtest.h>

#include <cmath>

#include "parallax/predict/kalman.hpp"
#include "parallax/servo/ego_history.hpp"
#include "parallax/servo/servo.hpp"

namespace {

using namespace parallax;

// The mean over [t0, t1] of a velocity held piecewise over 1 ms steps is the exact integral
// of those steps; here v = (cos t, 2), so the mean is (sin t1 − sin t0)/(t1 − t0) within the
// step's O(Δt).
TEST(EgoHistory, MeanVelocityIsTheIntegralOverTheInterval) {
  servo::EgoHistory<double, 1, 512> h;
  using P = Eigen::Matrix<double, 2, 1>;
  EXPECT_EQ(h.mean_velocity(0, 1, P(7, 8)), P(7, 8));  // no history: the velocity now
  for (int k = 0; k <= 2000; ++k) {
    const double t = 1e-3 * k;
    h.advance(t, P(std::cos(t), 2));
  }
  EXPECT_EQ(h.size(), 512);  // the ring is full; the oldest entry is t = 1.489 s
  const double t0 = 1.7, t1 = 1.95;
  const P m = h.mean_velocity(t0, t1, P(0, 0));
  EXPECT_NEAR(m.x(), (std::sin(t1) - std::sin(t0)) / (t1 - t0), 1e-3);
  EXPECT_NEAR(m.y(), 2.0, 1e-12);
  // Past the newest entry the velocity now holds: half of [1.9, 2.1] at 2, half at 10.
  EXPECT_NEAR(h.mean_velocity(1.9, 2.1, P(0, 10)).y(), 6.0, 1e-9);
  // Before the oldest entry the history stops: [1.0, 2.0] counts only [1.489, 2.0].
  EXPECT_NEAR(h.mean_velocity(1.0, 2.0, P(0, 0)).y(), 2.0 * (2.0 - 1.489), 1e-9);
  // Time going back and non-finite input are ignored.
  h.advance(1.0, P(100, 100));
  h.advance(std::nan(""), P(100, 100));
  EXPECT_NEAR(h.mean_velocity(t0, t1, P(0, 0)).y(), 2.0, 1e-12);
  EXPECT_EQ(h.mean_velocity(t1, t0, P(3, 4)), P(3, 4));  // an empty interval
}

// Latency compensation by the executed motion: the camera slides along x with a velocity
// that oscillates (0.1 m/s at 2 Hz) past a still target 0.5 m ahead; frames come at 30 Hz,
// 100 ms late. Predicted to now by the executed motion, the servo's image points are within
// a hundredth of the error of the last twist held over the frame's age.
TEST(EgoHistory, ServoPredictsALateFrameByWhatTheCameraDid) {
  using Bank = predict::Bank<predict::KalmanFilter<predict::ConstantVelocity<double>>>;
  using ServoT = servo::Servo<servo::MonoPoints<double, 4>, depth::Fixed, interaction::Current,
                              Bank, control::Proportional>;
  Points<double, 4> pts;
  pts << -0.05, 0.05, 0.05, -0.05, -0.05, -0.05, 0.05, 0.05, 0.5, 0.5, 0.5, 0.5;
  auto project = [&](double x_cam) {
    Eigen::Matrix<double, 8, 1> s;
    for (int i = 0; i < 4; ++i)
      s.segment<2>(2 * i) = Vec2<double>((pts(0, i) - x_cam) / pts(2, i), pts(1, i) / pts(2, i));
    return s;
  };
  auto run = [&](bool integrate) {
    ServoT::Config c;
    c.depth.z = 0.5;  // the true depth: the ego-motion input is exact
    c.desired = project(0.02);
    c.integrate_ego_motion = integrate;
    c.predictor.config.measurement_sigma = 1e-4;
    c.predictor.model = predict::ConstantVelocity<double>(1e-3);
    ServoT servo(c);
    double x = 0, worst = 0, next_frame = 0;
    std::vector<std::pair<double, Eigen::Matrix<double, 8, 1>>> pending;
    for (int k = 0; k <= 3000; ++k) {
      const double t = 1e-3 * k;
      if (t + 1e-12 >= next_frame) {
        pending.push_back({t, project(x)});
        next_frame += 1.0 / 30;
      }
      while (!pending.empty() && pending.front().first + 0.1 <= t + 1e-12) {
        (void)servo.observe(pending.front().first, pending.front().second);
        pending.erase(pending.begin());
      }
      Twist<double> v;
      const Status st = servo.update(t, v);
      const double vx = 0.1 * std::sin(2 * M_PI * 2 * t);
      if (st == Status::ok) {
        if (t > 1)
          worst = std::max(worst, (servo.state().measurement - project(x)).cwiseAbs().maxCoeff());
        Twist<double> executed = Twist<double>::Zero();
        executed(0) = vx;
        (void)servo.set_executed_twist(executed);
      }
      x += vx * 1e-3;
    }
    return worst;
  };
  const double held = run(false), integrated = run(true);
  EXPECT_GT(held, 1e-3);  // the last velocity held over 100–133 ms: over 1 px at f = 1000
  EXPECT_LT(integrated, held / 100) << "held " << held;
}

}  // namespace
