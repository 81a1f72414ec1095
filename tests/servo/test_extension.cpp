// The feature as the unit of extension: a feature type that lives only in this test (mono
// points in pixels rather than normalized coordinates, s = K·x) is one definition, and the
// unchanged host servos with it — kinematically and in the closed-loop simulator.
#include "parallax/servo/servo.hpp"
#include "parallax/sim/closed_loop.hpp"
#include "servo_util.hpp"

namespace {

using namespace parallax;

/// N mono points in pixels: s = (fx·x + cx, fy·y + cy) per point; the measurement stays the
/// normalized image point, so the predictors are unchanged. L_px = diag(fx, fy)·L (eq 2.21).
template <class S, int N>
struct PixelPoints : servo::Feature<PixelPoints<S, N>> {
  using Scalar = S;
  static constexpr int kGroups = N;
  static constexpr int kRowsPerGroup = 2;
  static constexpr int kCameras = 1;
  template <class Depth>
  static constexpr bool accepts_depth = std::is_same_v<Depth, depth::Fixed>;
  using Vector = Eigen::Matrix<S, 2 * N, 1>;
  using Mask = std::array<bool, static_cast<std::size_t>(N)>;
  S fx = S(800), fy = S(800), cx = S(320), cy = S(240);

  void validate() const {
    if (!(fx > 0 && fy > 0)) throw std::invalid_argument("PixelPoints: fx, fy must be > 0");
  }
  Status features(const depth::Fixed&, const Vector& m, const Mask& used,
                  Vector& s) const noexcept {
    for (int i = 0; i < N; ++i)
      if (used[i]) s.template segment<2>(2 * i) << fx * m(2 * i) + cx, fy * m(2 * i + 1) + cy;
    return Status::ok;
  }
  Status measurement(const Vector& s, Vector& m) const noexcept {
    for (int i = 0; i < N; ++i)
      m.template segment<2>(2 * i) << (s(2 * i) - cx) / fx, (s(2 * i + 1) - cy) / fy;
    return Status::ok;
  }
  Status interaction(const depth::Fixed& d, const Vector& s, const Mask& used,
                     Eigen::Matrix<S, 2 * N, 6>& l) const noexcept {
    l.setZero();
    for (int i = 0; i < N; ++i) {
      if (!used[i]) continue;
      Eigen::Matrix<S, 2, 6> li;
      const Status st = point_interaction((s(2 * i) - cx) / fx, (s(2 * i + 1) - cy) / fy,
                                          static_cast<S>(d.z), li);
      if (st != Status::ok) {
        l.setZero();
        return st;
      }
      l.row(2 * i) = fx * li.row(0);
      l.row(2 * i + 1) = fy * li.row(1);
    }
    return Status::ok;
  }
  // The predictors' ego input is in the measurement (normalized): L·v scaled back.
  template <class Interaction>
  void measurement_rate(const depth::Fixed&, const Vector&, const Mask&, const Interaction& l,
                        const Twist<S>& v, Vector& m_dot) const noexcept {
    m_dot.noalias() = l * v;
    for (int i = 0; i < N; ++i) {
      m_dot(2 * i) /= fx;
      m_dot(2 * i + 1) /= fy;
    }
  }
  void feature_rate(const depth::Fixed&, const Vector&, const Mask&, const Vector& m_dot,
                    Vector& s_dot) const noexcept {
    for (int i = 0; i < N; ++i)
      s_dot.template segment<2>(2 * i) << fx * m_dot(2 * i), fy * m_dot(2 * i + 1);
  }
};

static_assert(servo::is_feature_v<PixelPoints<double, 4>>);
static_assert(!servo::is_feature_v<int>);

TEST(FeatureExtension, AHostOverATestLocalFeatureConverges) {
  using ServoT = servo::Servo<PixelPoints<double, 4>, depth::Fixed>;
  const auto target = ptest::square_target();
  const auto goal = ptest::view(0.35, 0.0, 0.0, 0.0);
  ServoT::Config c;
  c.depth.z = 0.35;
  c.law = control::Proportional{control::Gain::constant(0.5)};
  const Eigen::Matrix<double, 8, 1> m_goal = ptest::mono_features(goal, target);
  for (int i = 0; i < 4; ++i)
    c.desired.segment<2>(2 * i) << 800 * m_goal(2 * i) + 320, 800 * m_goal(2 * i + 1) + 240;
  ServoT servo(c);
  EXPECT_LT((servo.desired_measurement() - m_goal).cwiseAbs().maxCoeff(), 1e-15);
  Pose<double> pose = ptest::view(0.5, 0.3, 0.05, -0.03, 0.05);
  double t = 0;
  for (; t < 40; t += 0.01) {
    ASSERT_EQ(servo.observe(t, ptest::mono_features(pose, target)), Status::ok);
    Twist<double> v;
    ASSERT_EQ(servo.update(t, v), Status::ok);
    if (servo.state().error.cwiseAbs().maxCoeff() < 0.5) break;  // half a pixel: s is in pixels
    pose = pose * twist_exp(v, 0.01);
  }
  EXPECT_LT(t, 40.0);
  EXPECT_LT((pose.translation() - goal.translation()).norm(), 2e-3);
}

// The same feature in the closed-loop simulator on the DENSO arm: the simulator, too, knows no
// feature type (it forms s* through the feature's own `features`).
TEST(FeatureExtension, TheSimulatorRunsATestLocalFeature) {
  using ServoT = servo::Servo<PixelPoints<double, 4>, depth::Fixed>;
  sim::Scenario sc;
  sc.target_points.resize(3, 4);
  sc.target_points << -0.05, 0.05, 0.05, -0.05, -0.05, -0.05, 0.05, 0.05, 0, 0, 0, 0;
  sc.sensor_T_target0.linear() =
      Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  sc.sensor_T_target0.translation() = Eigen::Vector3d(0.01, -0.01, 0.4);
  sc.target_T_grasp.translation() = Eigen::Vector3d(0, 0, -0.25);
  sc.duration = 15;
  const sim::CameraModel cam;
  ServoT::Config c;
  c.depth.z = 0.25;
  c.features.fx = cam.camera.fx;
  c.features.fy = cam.camera.fy;
  c.features.cx = cam.camera.cx;
  c.features.cy = cam.camera.cy;
  c.law = control::Proportional{control::Gain::constant(1.0)};
  c.desired = sim::desired_features<ServoT>(c, cam, sc);
  ServoT servo(c);
  const sim::Metrics m = sim::run_closed_loop(servo, cam, sim::ArmModel(), sc);
  EXPECT_LT(m.convergence_time_s, 10.0);
  EXPECT_LT(m.grasp_error_mm, 1.0);
  EXPECT_EQ(m.stopped_cycles, 0);
}

}  // namespace
