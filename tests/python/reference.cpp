// The C++ side of the Python bindings' equality test (test_parallax.py): the same calls on the
// same literal inputs, printed as hexadecimal floats (exact) one per line, "name value ...".
// The inputs are decimal literals, which C++ and Python round to the same doubles, and the
// servo's measurements are formed by the same IEEE operations on both sides.
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "parallax/camera/pinhole.hpp"
#include "parallax/camera/stereo_rig.hpp"
#include "parallax/control/limits.hpp"
#include "parallax/depth/triangulation.hpp"
#include "parallax/interaction/point.hpp"
#include "parallax/interaction/stereo.hpp"
#include "parallax/predict/ekf.hpp"
#include "parallax/predict/feature_bank.hpp"
#include "parallax/predict/imm.hpp"
#include "parallax/predict/kalman.hpp"
#include "parallax/predict/rls.hpp"
#include "parallax/predict/ukf.hpp"
#include "parallax/robot/denso_vp6242.hpp"
#include "parallax/robot/joint_limits.hpp"
#include "parallax/robot/joint_space.hpp"
#include "parallax/robot/puma_260.hpp"
#include "parallax/servo/servo.hpp"
#include "parallax/servo/stereo_point_3d.hpp"
#include "parallax/vision/markers.hpp"
#include "parallax/vision/pnm.hpp"
#ifdef PARALLAX_REFERENCE_CATCH
#include <vector>

#include "catch/catch_runs.hpp"
#endif

namespace {

using namespace parallax;

template <class M>
void print(const char* name, const M& m) {
  std::printf("%s", name);
  for (Eigen::Index j = 0; j < m.cols(); ++j)  // column-major, as numpy's order='F'
    for (Eigen::Index i = 0; i < m.rows(); ++i) std::printf(" %a", static_cast<double>(m(i, j)));
  std::printf("\n");
}

void print_status(const char* name, Status s) { std::printf("%s %d\n", name, static_cast<int>(s)); }

/// A filter over 30 frames of a curving track, z_k = (100 + 30 t + 2 t^2, 200 - 20 t + k mod
/// 3) at t = 0.033 k (exact in both languages), with an ego-motion of (0.5, -0.25) per step,
/// printed under `name`: each step's statuses and forecast, then the final estimate.
template <class F>
void run_filter(const char* name, F f) {
  const std::string n = name;
  for (int k = 0; k < 30; ++k) {
    const double t = 0.033 * k;
    const Vec2<double> z(100 + 30 * t + 2 * t * t, 200 - 20 * t + (k % 3));
    if (k == 0) {
      print_status((n + ".reset.status").c_str(), f.reset(z));
      continue;
    }
    print_status((n + ".predict.status").c_str(), f.predict(0.033, Vec2<double>(0.5, -0.25)));
    print_status((n + ".update.status").c_str(), f.update(z));
    print((n + ".ahead").c_str(), f.position_ahead(0.05, Vec2<double>(0.5, -0.25)));
  }
  print((n + ".state").c_str(), typename F::State(f.state()));
  print((n + ".covariance").c_str(), typename F::Covariance(f.covariance()));
  print((n + ".velocity").c_str(), f.velocity());
  print((n + ".nis").c_str(), Eigen::Matrix<double, 1, 1>(f.nis()));
}

/// The marker detector (default markers, both colour tests) on the image file `path`.
void detect(const char* path) {
  const vision::Image image = vision::read_pnm(path);
  for (vision::ColorMethod method : {vision::ColorMethod::hsv, vision::ColorMethod::rgb}) {
    vision::DetectorConfig cfg;
    cfg.method = method;
    vision::MarkerDetector det(image.width, image.height, vision::default_markers(), cfg);
    const std::string m = to_string(method);
    print_status(("detect." + m + ".status").c_str(), det.detect(image.view()));
    for (const vision::Blob& b : det.blobs())
      print(("detect." + m + ".blob").c_str(),
            Eigen::Matrix<double, 5, 1>(b.u, b.v, b.u_weighted, b.v_weighted, double(b.area)));
  }
}

#ifdef PARALLAX_REFERENCE_CATCH
/// The catch run of test_parallax.py: scenario 2 with the verged rig, the thesis's KF and the
/// integral law, 3 s; its row's numbers and its trace.
void catch_run() {
  catching::Plan plan;
  plan.scenarios = 3;
  plan.space.duration = 3;
  plan.cases = catching::make_cases({"verged"}, {"kf"}, {"pi"});
  const sim::ScenarioDraw d = catching::scenario_draw(plan, 2);
  std::vector<sim::TraceRow> trace;
  const catching::RunResult r = catching::run_one(plan, 2, d, plan.cases[0], &trace);
  const sim::Metrics& m = r.metrics;
  print("catch.row",
        Eigen::Matrix<double, 6, 1>(d.speed_mps, m.catch_error_mm / 1000, m.catch_error_deg,
                                    m.track_p95_px, m.feature_p95_px, m.grasp_error_mm / 1000));
  print_status("catch.final_status", m.final_status);
  for (const sim::TraceRow& row : trace) {
    print("catch.t", Eigen::Matrix<double, 1, 1>(row.t));
    print("catch.q", row.q);
    print("catch.twist", row.twist);
    print("catch.predicted_px", row.predicted_px);
  }
}
#endif

}  // namespace

// With an image file (PPM) as argument: the detector's results on it; with "catch": the catch
// run; without: the rest.
int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "catch") {
#ifdef PARALLAX_REFERENCE_CATCH
    catch_run();
    return 0;
#else
    return 77;  // built without the catch runs
#endif
  }
  if (argc > 1) {
    detect(argv[1]);
    return 0;
  }
  PinholeCamera<double> cam;
  cam.fx = 812.5, cam.fy = 807.25, cam.cx = 321.5, cam.cy = 238.75, cam.width = 640;
  cam.height = 480;
  BrownConrady<double> d;
  d.k1 = -0.21, d.k2 = 0.083, d.p1 = 0.0011, d.p2 = -0.0007, d.k3 = -0.012;
  cam.distortion = d;
  const Projection<double> pr = cam.project(Vec3<double>(0.031, -0.022, 0.47));
  print("project.uv", pr.uv);
  print("project.xy", pr.xy);
  print_status("project.status", pr.status);
  Vec2<double> xy;
  print_status("to_normalized.status", cam.to_normalized(Vec2<double>(401.25, 190.5), xy));
  print("to_normalized.xy", xy);
  print("to_pixel", cam.to_pixel(Vec2<double>(0.12, -0.07)));

  const StereoRig<double> rig = StereoRig<double>::verged(0.11, 0.5235987755982988);
  print("rig.left", rig.left_T_sensor.matrix());
  print("rig.right", rig.right_T_sensor.matrix());
  Vec4<double> s;
  print_status("rig.project.status", rig.project(Vec3<double>(0.013, -0.021, 0.29), s));
  print("rig.project", s);
  const Triangulation<double> t =
      triangulate(rig, Vec2<double>(-0.3, 0.07), Vec2<double>(0.39, 0.071), 1e-6, 0.05);
  print("triangulate.point", t.point);
  print("triangulate.residual", Eigen::Matrix<double, 1, 1>(t.residual));
  print_status("triangulate.status", t.status);
  Eigen::Matrix<double, 2, 6> l2;
  print_status("point_interaction.status", point_interaction(0.13, -0.08, 0.61, l2));
  print("point_interaction", l2);
  Eigen::Matrix<double, 4, 6> l4;
  print_status("stereo_point_interaction.status",
               stereo_point_interaction(rig, Vec3<double>(0.013, -0.021, 0.29), l4));
  print("stereo_point_interaction", l4);

  // A mono servo on 4 points and a stereo servo on 3, 20 steps on measurements that move by a
  // fixed step: m_k = m0 + k · δ.
  {
    using ServoT = servo::Servo<servo::MonoPoints<double, 4>, depth::Fixed>;
    ServoT::Config c;
    c.depth.z = 0.8;
    c.law.gain = control::Gain::constant(0.7);
    c.desired << -0.1, -0.1, 0.1, -0.1, 0.1, 0.1, -0.1, 0.1;
    ServoT servo(c);
    Eigen::Matrix<double, 8, 1> m0, delta;
    m0 << -0.13, -0.08, 0.09, -0.12, 0.12, 0.07, -0.11, 0.13;
    delta << 0.001, 0.0005, -0.0007, 0.0011, 0.0003, -0.0009, 0.0002, 0.0004;
    for (int k = 0; k < 20; ++k) {
      const double time = k * 0.01;
      const Eigen::Matrix<double, 8, 1> m = m0 + double(k) * delta;
      (void)servo.observe(time, m);
      Twist<double> v;
      print_status("mono.status", servo.update(time, v));
      print("mono.twist", v);
    }
    print("mono.pseudo_inverse", servo.state().pseudo_inverse);
  }
  {
    using ServoT = servo::Servo<servo::StereoPoints<double, 3>, depth::Triangulated>;
    ServoT::Config c;
    c.features.rig = rig;
    c.law.gain = control::Gain::adaptive(1.2, 0.4, 9.0);
    Points<double, 3> goal;
    goal << -0.02, 0.02, 0.0, -0.015, -0.015, 0.02, 0.1, 0.1, 0.1;
    (void)rig.project(goal, c.desired);
    ServoT servo(c);
    Points<double, 3> p0;
    p0 << -0.03, 0.025, 0.004, -0.02, -0.01, 0.026, 0.13, 0.125, 0.14;
    Eigen::Matrix<double, 12, 1> m0;
    (void)rig.project(p0, m0);
    for (int k = 0; k < 20; ++k) {
      const double time = k * 0.01;
      const Eigen::Matrix<double, 12, 1> m = m0 * (1.0 + k * 0.002);
      (void)servo.observe(time, m);
      Twist<double> v;
      print_status("stereo.status", servo.update(time, v));
      print("stereo.twist", v);
    }
  }
  // A 6-point mono tracking servo with eq 2.9's feed-forward law (smoothing 0.05 s) at
  // λ = 0.8, Z = 0.6 m, and the tracking servos' bank (σ_a 0.05, σ 0.005, P0 1e-4).
  {
    using Bank = predict::Bank<predict::KalmanFilter<predict::ConstantVelocity<double>>>;
    using ServoT = servo::Servo<servo::MonoPoints<double, 6>, depth::Fixed, interaction::Current,
                                Bank, control::FeedForward>;
    ServoT::Config c;
    c.depth.z = 0.6;
    c.law.gain = control::Gain::constant(0.8);
    c.law.smoothing = 0.05;
    c.predictor.model = predict::ConstantVelocity<double>(0.05);
    c.predictor.config.measurement_sigma = 0.005;
    c.predictor.config.initial_variance = 1e-4;
    c.desired << -0.1, -0.1, 0.1, -0.1, 0.1, 0.1, -0.1, 0.1, 0.0, -0.12, 0.0, 0.12;
    ServoT servo(c);
    const Eigen::Matrix<double, 12, 1> m0 =
        c.desired * 1.2 + Eigen::Matrix<double, 12, 1>::Constant(0.01);
    Eigen::Matrix<double, 12, 1> delta;
    for (int i = 0; i < 12; ++i) delta(i) = i * 0.0002 - 0.0011;
    for (int k = 0; k < 20; ++k) {
      const double time = k * 0.01;
      (void)servo.observe(time, m0 + double(k) * delta);
      Twist<double> v;
      print_status("ff6.status", servo.update(time, v));
      print("ff6.twist", v);
    }
  }
  // A bank of 3 constant-velocity KFs (σ_a 0.1, σ 0.5, P0 4, lost after 3 missing frames):
  // 25 frames at t = 0.04 k with the ego-motion (0.3, -0.2) on every point; point 1 unseen
  // in frames 5-9.
  {
    using F = predict::KalmanFilter<predict::ConstantVelocity<double>>;
    predict::FilterConfig<double> cfg;
    cfg.measurement_sigma = 0.5;
    cfg.initial_variance = 4;
    predict::FeatureBank<F, 3> bank(predict::ConstantVelocity<double>(0.1), cfg, 3);
    Eigen::Matrix<double, 2, 3> ego;
    ego << 0.3, 0.3, 0.3, -0.2, -0.2, -0.2;
    for (int k = 0; k < 25; ++k) {
      const double t = 0.04 * k;
      Eigen::Matrix<double, 2, 3> z;
      for (int i = 0; i < 3; ++i) {
        z(0, i) = 10 * i + 5 * t + (k % 2) * 0.1;
        z(1, i) = -3 * i + 2 * t * t;
      }
      const std::array<bool, 3> valid{true, !(k >= 5 && k < 10), true};
      if (k == 0)
        print_status("bank.reset.status", bank.reset(t, z, valid));
      else
        print_status("bank.observe.status", bank.observe(t, z, valid, ego));
      print("bank.ahead", bank.positions_at(t + 0.05, ego));
      print("bank.missing", Eigen::Vector3d(bank.frames_missing(0), bank.frames_missing(1),
                                            bank.frames_missing(2)));
      for (int i = 0; i < 3; ++i) print_status("bank.point.status", bank.point_status(i));
    }
    print("bank.velocities", bank.velocities());
  }
  // The 3-D point servo: 4 points triangulated, s = P, λ = 0.8, on points that drift.
  {
    using ServoT = servo::Servo<servo::StereoPoints3D<double, 4>, depth::Triangulated>;
    ServoT::Config c;
    c.features.rig = rig;
    c.law.gain = control::Gain::constant(0.8);
    Points<double, 4> goal, p0;
    goal << -0.02, 0.02, 0.02, -0.02, -0.02, -0.02, 0.02, 0.02, 0.2, 0.2, 0.2, 0.2;
    p0 << -0.03, 0.025, 0.03, -0.01, -0.02, -0.01, 0.026, 0.03, 0.23, 0.22, 0.25, 0.24;
    for (int i = 0; i < 4; ++i) c.desired.segment<3>(3 * i) = goal.col(i);
    ServoT servo(c);
    Eigen::Matrix<double, 16, 1> m0;
    (void)rig.project(p0, m0);
    for (int k = 0; k < 20; ++k) {
      const double time = k * 0.01;
      (void)servo.observe(time, m0 * (1.0 + k * 0.002));
      Twist<double> v;
      print_status("point3d.status", servo.update(time, v));
      print("point3d.twist", v);
    }
    print("point3d.features", servo.state().features);
    print("point3d.interaction", servo.state().interaction);
  }
  // The stereo tracking servo: a constant-velocity KF bank (σ_a 0.05, σ 0.005, P0 1e-4) and
  // the predictor feed-forward law at λ = 0.9, on 4 points that drift: m_k = m0 + k · δ.
  {
    using Bank = predict::Bank<predict::KalmanFilter<predict::ConstantVelocity<double>>>;
    using ServoT = servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated,
                                interaction::Current, Bank, control::PredictorFeedForward>;
    ServoT::Config c;
    c.features.rig = rig;
    c.law.gain = control::Gain::constant(0.9);
    c.predictor.model = predict::ConstantVelocity<double>(0.05);
    c.predictor.config.measurement_sigma = 0.005;
    c.predictor.config.initial_variance = 1e-4;
    Points<double, 4> goal;
    goal << -0.02, 0.02, 0.02, -0.02, -0.02, -0.02, 0.02, 0.02, 0.1, 0.1, 0.1, 0.1;
    (void)rig.project(goal, c.desired);
    ServoT servo(c);
    Points<double, 4> p0 = goal;
    p0.row(2).array() = 0.12;
    Eigen::Matrix<double, 16, 1> m0;
    (void)rig.project(p0, m0);
    Eigen::Matrix<double, 16, 1> delta = Eigen::Matrix<double, 16, 1>::Constant(0.0004);
    for (int k = 0; k < 20; ++k) {
      const double time = k * 0.01;
      const Eigen::Matrix<double, 16, 1> m = m0 + double(k) * delta;
      (void)servo.observe(time, m);
      Twist<double> v;
      print_status("tracking.status", servo.update(time, v));
      print("tracking.twist", v);
    }
    print("tracking.target_velocity", servo.state().target_velocity);
  }
  {
    // The filters, each with a configuration of its own.
    using namespace predict;
    FilterConfig<double> c;
    c.measurement_sigma = 1.5;
    c.initial_variance = 400;
    run_filter("kf_cv", KalmanFilter<ConstantVelocity<double>>(ConstantVelocity<double>(40), c));
    run_filter("kf_ca",
               KalmanFilter<ConstantAcceleration<double>>(ConstantAcceleration<double>(300), c));
    FilterConfig<double> r = c;
    r.forgetting = 0.9;
    run_filter("rls",
               RecursiveLeastSquares<ConstantVelocity<double>>(ConstantVelocity<double>(1.0), r));
    run_filter("ekf",
               ExtendedKalmanFilter<CoordinatedTurn<double>>(CoordinatedTurn<double>(50, 2.0), c));
    FilterConfig<double> u = c;
    u.ukf_alpha = 0.5;
    run_filter("ukf",
               UnscentedKalmanFilter<CoordinatedTurn<double>>(CoordinatedTurn<double>(50, 2.0), u));
    ModelPair<ConstantVelocity<double>> pair = manoeuvring_pair(20.0, 400.0);
    pair.first_sojourn = 1.5;
    run_filter("imm", ImmFilter<ConstantVelocity<double>>(pair, c));
  }
  {
    // The robots: forward kinematics and both Jacobians at a joint vector inside the limits,
    // and the statuses of one outside them and one with a NaN.
    const robot::SerialChain<double, 6> denso = robot::denso_vp6242<double>();
    const robot::SerialChain<double, 6> puma = robot::puma_260<double>();
    Eigen::Matrix<double, 6, 1> q;
    q << 0.1, -0.3, 1.2, 0.4, -0.5, 0.6;
    for (const auto* chain : {&denso, &puma}) {
      const char* name = chain == &denso ? "denso" : "puma";
      Pose<double> pose;
      Eigen::Matrix<double, 6, 6> j;
      print_status((std::string(name) + ".forward.status").c_str(), chain->forward(q, pose));
      print((std::string(name) + ".forward").c_str(), pose.matrix());
      print_status((std::string(name) + ".jacobian_base.status").c_str(),
                   chain->jacobian_base(q, j));
      print((std::string(name) + ".jacobian_base").c_str(), j);
      print_status((std::string(name) + ".jacobian_flange.status").c_str(),
                   chain->jacobian_flange(q, j));
      print((std::string(name) + ".jacobian_flange").c_str(), j);
    }
    Eigen::Matrix<double, 6, 1> outside = q;
    outside(2) = 0.1;  // J3 below its 20°
    Pose<double> pose;
    print_status("denso.outside.status", denso.forward(outside, pose));
    outside(2) = std::nan("");
    print_status("denso.nan.status", denso.forward(outside, pose));

    // A sensor twist to joint velocities through the thesis's hand-eye pose (the
    // simulator's damped least squares), then the joint limits, then the twist limits.
    Twist<double> v;
    v << 0.05, -0.02, 0.03, 0.1, -0.2, 0.15;
    Eigen::Matrix<double, 6, 1> qdot;
    print_status("twist_to_joints.status",
                 robot::twist_to_joints(denso, q, robot::thesis_flange_T_sensor<double>(), v,
                                        pinv::DampedLeastSquares(1e-2, 2e-2), qdot));
    print("twist_to_joints", qdot);
    robot::JointLimits<double, 6> jl;
    jl.lower = denso.lower();
    jl.upper = denso.upper();
    jl.max_velocity = Eigen::Matrix<double, 6, 1>::Constant(0.3);
    jl.max_acceleration = Eigen::Matrix<double, 6, 1>::Constant(2.0);
    Eigen::Matrix<double, 6, 1> out;
    const Eigen::Matrix<double, 6, 1> previous = Eigen::Matrix<double, 6, 1>::Constant(0.01);
    print_status("joint_limits.status", jl.limit(q, qdot, previous, 0.008, out));
    print("joint_limits", out);
    control::TwistLimits<double> tl;
    tl.max_linear = 0.04;
    tl.max_linear_acceleration = 0.5;
    Twist<double> w = v;
    print_status("twist_limits.saturate.status", tl.saturate(w));
    print("twist_limits.saturate", w);
    w = v;
    print_status("twist_limits.limit.status", tl.limit(w, Twist<double>::Zero(), 0.01));
    print("twist_limits.limit", w);
  }
  return 0;
}
