// Units of extension, each defined only in this test and servoed with by the unchanged host:
// a feature type (mono points in pixels rather than normalized coordinates, s = K·x), a
// control law (a proportional law whose command is capped in norm), a filter (an α–β tracker
// in the library's predictor bank) and a robot (a Cartesian gantry with a Z-Y-X wrist, in the
// simulator). docs/extending.md walks through each.
#include "parallax/predict/kalman.hpp"
#include "parallax/servo/feature_stack.hpp"
#include "parallax/servo/servo.hpp"
#include "parallax/sim/closed_loop.hpp"
#include "servo_util.hpp"

namespace {

using namespace parallax;

/// N mono points in pixels: s = (fx·x + cx, fy·y + cy) per point; the measurement stays the
/// normalized image point, so the predictors are unchanged. L_px = diag(fx, fy)·L (eq 2.21).
template <class S, int N>
struct PixelFeature : servo::Feature<PixelFeature<S, N>> {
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
    if (!(fx > 0 && fy > 0)) throw std::invalid_argument("PixelFeature: fx, fy must be > 0");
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

static_assert(servo::is_feature_v<PixelFeature<double, 4>>);
static_assert(!servo::is_feature_v<int>);

TEST(FeatureExtension, AHostOverATestLocalFeatureConverges) {
  using ServoT = servo::Servo<PixelFeature<double, 4>, depth::Fixed>;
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

/// A 10 cm square target 0.4 m in front, yawed 0.2 rad and offset 1 cm; the grasp 0.25 m in
/// front of it; 15 s.
sim::Scenario square_scenario() {
  sim::Scenario sc;
  sc.target_points.resize(3, 4);
  sc.target_points << -0.05, 0.05, 0.05, -0.05, -0.05, -0.05, 0.05, 0.05, 0, 0, 0, 0;
  sc.sensor_T_target0.linear() =
      Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  sc.sensor_T_target0.translation() = Eigen::Vector3d(0.01, -0.01, 0.4);
  sc.target_T_grasp.translation() = Eigen::Vector3d(0, 0, -0.25);
  sc.duration = 15;
  return sc;
}

// The same feature in the closed-loop simulator on the DENSO arm: the simulator, too, knows no
// feature type (it forms s* through the feature's own `features`).
TEST(FeatureExtension, TheSimulatorRunsATestLocalFeature) {
  using ServoT = servo::Servo<PixelFeature<double, 4>, depth::Fixed>;
  const sim::Scenario sc = square_scenario();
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

// The test-local feature stacked beside the library's mono points (two points each): the
// stack, too, is a feature type the host and the simulator run unchanged.
TEST(FeatureExtension, ATestLocalFeatureStacksWithALibraryOne) {
  using Stack = servo::FeatureStack<servo::MonoPoints<double, 2>, PixelFeature<double, 2>>;
  static_assert(Stack::kRowsPerGroup == 2 && Stack::kGroups == 4);
  using ServoT = servo::Servo<Stack, depth::Fixed>;
  const sim::Scenario sc = square_scenario();
  const sim::CameraModel cam;
  ServoT::Config c;
  c.depth.z = 0.25;
  PixelFeature<double, 2>& px = c.features.part<1>();
  px.fx = cam.camera.fx;
  px.fy = cam.camera.fy;
  px.cx = cam.camera.cx;
  px.cy = cam.camera.cy;
  c.law = control::Proportional{control::Gain::constant(1.0)};
  c.desired = sim::desired_features<ServoT>(c, cam, sc);
  // The last two points' s* is in pixels, the first two's normalized.
  EXPECT_GT(c.desired.tail<4>().cwiseAbs().minCoeff(), 10.0);
  EXPECT_LT(c.desired.head<4>().cwiseAbs().maxCoeff(), 1.0);
  ServoT servo(c);
  const sim::Metrics m = sim::run_closed_loop(servo, cam, sim::ArmModel(), sc);
  EXPECT_LT(m.convergence_time_s, 10.0);
  EXPECT_LT(m.grasp_error_mm, 1.0);
  EXPECT_EQ(m.stopped_cycles, 0);
}

/// A law of this test: v = −λ L̂⁺ e, its linear part scaled down to at most `max_speed` [m/s].
struct CappedProportional {
  double gain = 0.5, max_speed = 0.05;
  void validate() const {
    if (!(gain > 0 && max_speed > 0)) throw std::invalid_argument("CappedProportional: > 0");
  }
  template <class S, int M>
  struct Memory {
    void reset() noexcept {}
  };
  template <class S, int M>
  Twist<S> compute(const control::LawInput<S, M>& in, Memory<S, M>&) const noexcept {
    Twist<S> v = -S(gain) * (in.pseudo_inverse * in.error);
    const S n = v.template head<3>().norm();
    if (n > S(max_speed)) v *= S(max_speed) / n;
    return v;
  }
};

/// A filter of this test: an α–β tracker of one image point (position and the target's own
/// velocity; the camera's ego-motion added as a known input), with the interface
/// `predict::FeatureBank` uses. Its config is the shared `FilterConfig` (max_dt, min_dt).
template <class S>
class AlphaBeta {
 public:
  struct Model {};
  using Scalar = S;
  AlphaBeta(const Model& = Model(), const predict::FilterConfig<S>& c = {}) : config_(c) {}
  Status reset(const Vec2<S>& z) noexcept {
    p_ = z;
    v_.setZero();
    return Status::ok;
  }
  Status predict(S dt, const Vec2<S>& ego) noexcept {
    if (!(dt > 0 && dt <= config_.max_dt)) return Status::invalid_argument;
    p_ += (v_ + ego) * dt;
    dt_ = dt;
    return Status::ok;
  }
  Status update(const Vec2<S>& z) noexcept {
    const Vec2<S> r = z - p_;
    p_ += S(0.5) * r;
    v_ += (S(0.1) / dt_) * r;
    return Status::ok;
  }
  Vec2<S> position_ahead(S tau, const Vec2<S>& ego) const noexcept {
    return tau > 0 ? Vec2<S>(p_ + (v_ + ego) * tau) : p_;
  }
  Vec2<S> velocity() const noexcept { return v_; }
  const predict::FilterConfig<S>& config() const noexcept { return config_; }

 private:
  predict::FilterConfig<S> config_;
  Vec2<S> p_ = Vec2<S>::Zero(), v_ = Vec2<S>::Zero();
  S dt_ = S(1);
};

// The law and the filter of this test in one servo on stereo image points, a target moving at
// constant speed: the command never exceeds the cap, and the servo ends on the moving goal.
TEST(FeatureExtension, ATestLocalLawAndFilterServoAMovingTarget) {
  using ServoT =
      servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated, interaction::Current,
                   predict::Bank<AlphaBeta<double>>, CappedProportional>;
  const auto target0 = ptest::square_target();
  const StereoRig<double> rig = StereoRig<double>::parallel(0.08);
  const Eigen::Vector3d drift(0.005, 0.0, 0.0);  // the target moves 5 mm/s along the world x
  ServoT::Config c;
  c.features.rig = rig;
  c.law.gain = 1.0;
  c.desired = ptest::stereo_features(rig, ptest::view(0.35, 0, 0, 0), target0);
  ServoT servo(c);
  Pose<double> pose = ptest::view(0.5, 0.2, 0.04, -0.03, 0.05);
  double max_speed = 0, t = 0;
  for (int k = 0; k < 3000; ++k, t += 0.01) {  // 30 s at 100 Hz, a frame every cycle
    Points<double, 4> target = target0;
    target.colwise() += drift * t;
    ASSERT_EQ(servo.observe(t, ptest::stereo_features(rig, pose, target)), Status::ok);
    Twist<double> v;
    ASSERT_EQ(servo.update(t, v), Status::ok) << t;
    max_speed = std::max(max_speed, v.head<3>().norm());
    pose = pose * twist_exp(v, 0.01);
  }
  EXPECT_LE(max_speed, 0.05 + 1e-12);
  Pose<double> goal = ptest::view(0.35, 0, 0, 0);
  goal.translation() += drift * t;
  EXPECT_LT((pose.translation() - goal.translation()).norm(), 5e-3);
}

/// A robot of this test: three prismatic axes (x, y, z [m]) and a Z-Y-X wrist (a, b, c
/// [rad]); flange = Trans(x, y, z) · Rz(a) · Ry(b) · Rx(c). The chain interface of the
/// simulator and `robot::twist_to_joints`.
struct Gantry {
  using Scalar = double;
  static constexpr int kJoints = 6;
  using Joints = Eigen::Matrix<double, 6, 1>;
  Joints lower() const { return (Joints() << -1, -1, 0, -3, -1.4, -3).finished(); }
  Joints upper() const { return (Joints() << 1, 1, 1.5, 3, 1.4, 3).finished(); }
  Joints max_velocity() const { return (Joints() << 0.5, 0.5, 0.5, 1, 1, 1).finished(); }
  bool within_limits(const Joints& q) const {
    return all_finite(q) && (q.array() >= lower().array()).all() &&
           (q.array() <= upper().array()).all();
  }
  static Mat3<double> rotation(const Joints& q) {
    return (Eigen::AngleAxisd(q(3), Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(q(4), Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(q(5), Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  }
  Pose<double> forward(const Joints& q) const {
    Pose<double> p = Pose<double>::Identity();
    p.linear() = rotation(q);
    p.translation() = q.head<3>();
    return p;
  }
  /// The flange's twist in its own frame: (Rᵀ ṗ, Rᵀ ω) with ω = ẑ ȧ + Rz(a) ŷ ḃ + Rz(a)Ry(b) x̂ ċ.
  Eigen::Matrix<double, 6, 6> jacobian_flange(const Joints& q) const {
    const Mat3<double> r = rotation(q);
    const Mat3<double> rz = Eigen::AngleAxisd(q(3), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Mat3<double> ry = Eigen::AngleAxisd(q(4), Eigen::Vector3d::UnitY()).toRotationMatrix();
    Mat3<double> w;
    w.col(0) = Eigen::Vector3d::UnitZ();
    w.col(1) = rz * Eigen::Vector3d::UnitY();
    w.col(2) = rz * ry * Eigen::Vector3d::UnitX();
    Eigen::Matrix<double, 6, 6> j = Eigen::Matrix<double, 6, 6>::Zero();
    j.topLeftCorner<3, 3>() = r.transpose();
    j.bottomRightCorner<3, 3>() = r.transpose() * w;
    return j;
  }
};

// The test's own robot is right before it is used: its Jacobian against finite differences of
// its forward kinematics (the flange twist in the flange frame, from flange⁻¹ · d flange).
TEST(FeatureExtension, TheTestLocalRobotsJacobianIsItsKinematics) {
  const Gantry g;
  Gantry::Joints q;
  q << 0.1, -0.2, 0.6, 0.4, -0.3, 0.7;
  const Eigen::Matrix<double, 6, 6> j = g.jacobian_flange(q);
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Gantry::Joints dq = Gantry::Joints::Zero();
    dq(k) = h;
    const Eigen::Matrix4d d = (g.forward(q).inverse() * g.forward(q + dq)).matrix() -
                              (g.forward(q).inverse() * g.forward(q - dq)).matrix();
    Eigen::Matrix<double, 6, 1> fd;
    fd << d(0, 3), d(1, 3), d(2, 3), d(2, 1), d(0, 2), d(1, 0);
    fd /= 2 * h;
    EXPECT_LT((j.col(k) - fd).cwiseAbs().maxCoeff(), 1e-8) << "joint " << k;
  }
}

// The simulator and the joint mapping take it as they take the DENSO arm: a stereo servo on
// the gantry grasps a fixed target.
TEST(FeatureExtension, TheSimulatorRunsATestLocalRobot) {
  using ServoT = servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated>;
  sim::ArmModelOf<Gantry> arm{Gantry{}};
  arm.q0 << 0.0, 0.0, 0.8, 0.0, 0.0, 0.0;
  arm.flange_T_sensor.linear() =
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // looking down
  arm.max_acceleration = Gantry::Joints::Constant(4.0);
  sim::Scenario sc;
  sc.target_points.resize(3, 4);
  sc.target_points << -0.05, 0.05, 0.05, -0.05, -0.05, -0.05, 0.05, 0.05, 0, 0, 0, 0;
  sc.sensor_T_target0.linear() =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  sc.sensor_T_target0.translation() = Eigen::Vector3d(0.03, -0.02, 0.45);
  sc.target_T_grasp.translation() = Eigen::Vector3d(0, 0, -0.25);
  sc.duration = 15;
  const sim::CameraModel cam;
  ServoT::Config c;
  c.features.rig = StereoRig<double>::parallel(0.08);
  c.law.gain = control::Gain::constant(1.0);
  c.desired = sim::desired_features<ServoT>(c, cam, sc);
  ServoT servo(c);
  const sim::Metrics m = sim::run_closed_loop(servo, cam, arm, sc);
  EXPECT_LT(m.grasp_error_mm, 1.0);
  EXPECT_TRUE(m.limits_respected);
  EXPECT_EQ(m.stopped_cycles, 0);
}

}  // namespace
