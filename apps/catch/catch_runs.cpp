// The catch Monte Carlo (see catch_runs.hpp).
#include "catch/catch_runs.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace parallax::catching {

Case default_cv_case(Camera sensor) {
  Case c;
  c.sensor = sensor;
  c.name = "default_cv";
  c.predictor = Kf::id;
  c.law = MovingLaw::predictor_feedforward;
  // Mono servos at a constant depth (Z*) and lag more: the gentler tuning holds there
  // (docs/catching.md, "The default configuration").
  c.kf_accel_px = sensor == Camera::mono ? 500 : 1000;
  // From rendered images the detector's error is far below the exact feed's drawn noise: a
  // filter this fast follows the target without passing noise to the arm (docs/catching.md,
  // failure class 6). Mono keeps its gentler tuning.
  c.kf_accel_px_from_pixels = sensor == Camera::mono ? 0 : 30000;
  c.gain = sensor == Camera::mono ? 3 : 6;
  c.gain_per_frame_rate = 0.2;  // λ ≤ 0.2 × frame rate: 3 s⁻¹ at 15 Hz
  // From images, with features that clean, a faster loop lags less at the abrupt turns
  // (docs/catching.md, failure class 6): 14 s⁻¹ at 30 and 60 Hz, 7 s⁻¹ at 15 Hz.
  if (sensor != Camera::mono) {
    c.gain_from_pixels = 14;
    c.gain_per_frame_rate_from_pixels = 0.47;
  }
  c.integrate_ego_motion = true;
  // A point the cameras miss leaves e and L̂ at once while 3 others are seen: acting on its
  // prediction while it is hidden drifts the arm with the prediction's error
  // (docs/catching.md, failure class 8). Below 3, the predictions carry the servo on.
  c.prefer_measured_points = true;
  // The detection noise moves each filter's velocity; through the weakly seen orbit
  // directions of L̂⁺ that keeps the arm moving even on a still target. A damped inverse there
  // holds it still (docs/catching.md, failure class 11).
  c.damping = 0.04;
  return c;
}

Case default_case(Camera sensor) {
  // The CV configuration with the turning IMM in place of the CV KF, at the KF's σ_a: it
  // catches the circles the CV KF lags on (docs/catching.md, failure class 3).
  Case c = default_cv_case(sensor);
  c.name = "default";
  c.own_bank = Case::OwnBank::imm_turn;
  c.imm_quiet_px = c.kf_accel_px;
  c.imm_quiet_px_from_pixels = c.kf_accel_px_from_pixels;
  return c;
}

namespace {
/// λ of case `k` at most `per_rate` × the frame rate on both feeds (0: no bound).
void bound_gain_by_rate(Case& k, double per_rate) {
  k.gain_per_frame_rate = per_rate;
  k.gain_per_frame_rate_from_pixels = 0;
}

/// The IMM options of `o` on case `k`: the quiet σ (both feeds), the manoeuvring σ, the sojourns
/// of the turning IMM's regimes (`turning`) or of the CV IMM's, and the turn rate's σ.
void apply_imm_options(const CaseOptions& o, bool turning, Case& k) {
  if (o.imm_quiet > 0) k.imm_quiet_px = k.imm_quiet_px_from_pixels = o.imm_quiet;
  if (o.imm_manoeuvre > 0) k.imm_manoeuvre_px = o.imm_manoeuvre;
  double* sojourn = turning ? k.imm_turn_sojourn_s : k.imm_sojourn_s;
  if (o.imm_sojourn[0] > 0) sojourn[0] = o.imm_sojourn[0];
  if (o.imm_sojourn[1] > 0) sojourn[1] = o.imm_sojourn[1];
  if (o.imm_turn > 0) k.imm_turn_rad = o.imm_turn;
}
}  // namespace

std::vector<Case> make_cases(const std::vector<std::string>& sensors,
                             const std::vector<std::string>& predictors,
                             const std::vector<std::string>& laws, const CaseOptions& o) {
  std::vector<Case> cases;
  for (const std::string& s : sensors) {
    std::optional<Camera> sensor;
    for (Camera c : {Camera::mono, Camera::parallel, Camera::verged})
      if (s == thesis::to_string(c)) sensor = c;
    if (!sensor) throw std::invalid_argument("--sensors: unknown sensor " + s);
    for (const std::string& p : predictors) {
      if (p == "default" || p == "default_cv") {
        cases.push_back(p == "default" ? default_case(*sensor) : default_cv_case(*sensor));
        Case& k = cases.back();
        if (o.gain_per_rate >= 0) bound_gain_by_rate(k, o.gain_per_rate);
        apply_imm_options(o, true, k);
        continue;
      }
      // "ca", "imm" and "imm_turn" are the catch program's own banks (constant acceleration,
      // the IMMs); the rest are the thesis application's predictors by their names.
      const bool ca = p == "ca", turn = p == "imm_turn", imm = p == "imm" || turn;
      const auto pr =
          ca || imm ? std::optional<Predictor>(thesis::Kf::id) : thesis::ThesisPredictors::find(p);
      if (!pr) throw std::invalid_argument("--predictors: unknown predictor " + p);
      for (const std::string& l : laws) {
        if (l != "pi" && l != "ff" && l != "predictor_ff")
          throw std::invalid_argument("--laws: unknown law " + l);
        // "imm" is the default configuration with the IMM bank in place of the CV KF (its
        // gain, its bound by the frame rate, its latency compensation); the others run with
        // the setting's parameters.
        Case k = imm ? default_case(*sensor) : Case();
        k.sensor = *sensor;
        k.name = p;
        k.predictor = *pr;
        k.law = l == "pi" ? MovingLaw::integral : MovingLaw::predictor_feedforward;
        k.own_bank = ca     ? Case::OwnBank::constant_acceleration
                     : turn ? Case::OwnBank::imm_turn
                     : imm  ? Case::OwnBank::imm
                            : Case::OwnBank::none;
        if (ca && o.jerk > 0) k.jerk_px = o.jerk;
        if (imm) {  // the default KF's σ_a as the quiet model's
          k.imm_quiet_px = k.kf_accel_px;
          if (turn) k.imm_quiet_px_from_pixels = k.kf_accel_px_from_pixels;
        }
        apply_imm_options(o, turn, k);
        if (!imm || o.gain_per_rate >= 0) bound_gain_by_rate(k, std::max(0.0, o.gain_per_rate));
        cases.push_back(k);
      }
    }
  }
  return cases;
}

sim::ArmModel arm_of(const Plan& plan) {
  sim::ArmModel arm;
  if (plan.joint_speed > 0)
    for (int i = 0; i < 6; ++i) arm.arm.set_max_velocity(i, plan.joint_speed);
  if (plan.joint_accel > 0) arm.max_acceleration.setConstant(plan.joint_accel);
  return arm;
}

std::vector<int> shard_scenarios(const Plan& plan) {
  std::vector<int> out;
  for (int i = 0; i < plan.scenarios; ++i)
    if (i % plan.shards == plan.shard - 1) out.push_back(i);
  return out;
}

namespace {

/// The §5.6 scene of a draw: its start pose, target size, camera rate, latency and images.
thesis::PixelSetup pixel_setup_of(const sim::ScenarioDraw& d) {
  thesis::PixelSetup px;
  px.start_distance = d.start_distance_m;
  px.start_x = d.start_x_m;
  px.start_y = d.start_y_m;
  px.start_roll_deg = d.start_roll_deg;
  px.start_tilt_deg = d.start_tilt_deg;
  px.target_side = d.target_side_m;
  px.marker_radius = d.target_side_m / 8;  // 5 mm on the §5.6 square of 4 cm
  px.frame_rate = d.frame_rate_hz;
  px.latency_frames = d.latency_frames;
  px.moving_duration = d.duration_s;
  px.render.noise = d.render_noise;
  px.render.blur_sigma_px = d.blur_px;
  px.render.gradient = d.gradient;
  px.render.seed = d.seed;
  return px;
}

/// The scenario of a draw for the simulator.
sim::Scenario scenario_of(const Plan& plan, const sim::ScenarioDraw& d,
                          const thesis::PixelSetup& px, const thesis::ThesisSetup& setup,
                          const sim::CameraModel& cam, const sim::ArmModel& arm) {
  sim::Scenario sc = thesis::pixel_scenario(thesis::Task::moving, px, setup, cam, arm, d.seed);
  // The plane of the motion: the world's x–y plane, which faces the sensor at the start
  // (as the §5.6 scene's random path).
  sc.motion = plan.trajectory
                  ? *plan.trajectory
                  : sim::motion_of(d, plan.space, Vec3<double>::UnitX(), Vec3<double>::UnitY());
  sc.duration = d.duration_s;
  return sc;
}

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  if (!line.empty() && line.back() == ',') f.emplace_back();
  return f;
}

}  // namespace

bool grasp_within_reach(const sim::Scenario& sc, const sim::ArmModel& arm_model, double half_width,
                        double margin_rad) {
  using Joints = sim::ArmModel::Joints;
  const auto& arm = arm_model.arm;
  const Pose<double> w_T_grasp0 = arm.forward(arm_model.q0) * arm_model.flange_T_sensor *
                                  sc.sensor_T_target0 * sc.target_T_grasp;
  // Newton steps on the sensor's pose error, each joint step by damped least squares (the
  // loop's own mapping); a step out of the position limits is a failure.
  const auto solve = [&](const Vec3<double>& at, Joints& q) {
    for (int it = 0; it < 100; ++it) {
      const Pose<double> w_T_s = arm.forward(q) * arm_model.flange_T_sensor;
      const Mat3<double> s_R_w = w_T_s.linear().transpose();
      const Eigen::AngleAxisd turn(s_R_w * w_T_grasp0.linear());
      Twist<double> v;
      v << s_R_w * (w_T_grasp0.translation() + at - w_T_s.translation()),
          turn.angle() * turn.axis();
      if (v.norm() < 1e-6) return true;
      Joints qd;
      if (robot::twist_to_joints(arm, q, arm_model.flange_T_sensor, v, arm_model.dls, qd) !=
          Status::ok)
        return false;
      q += qd;
    }
    return false;
  };
  const auto clear = [&](const Joints& q) {
    return ((q - arm.lower()).array() >= margin_rad).all() &&
           ((arm.upper() - q).array() >= margin_rad).all();
  };
  Joints centre = arm_model.q0;
  if (!solve(Vec3<double>::Zero(), centre) || !clear(centre)) return false;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b) {
      if (a == 0 && b == 0) continue;
      Joints q = centre;  // walked out from the centre, as the arm follows the target
      for (int k = 1; k <= 10; ++k)
        if (!solve(Vec3<double>(a, b, 0) * (half_width * k / 10), q) || !clear(q)) return false;
    }
  return true;
}

sim::ScenarioDraw scenario_draw(const Plan& plan, int i) {
  const unsigned seed = plan.seed_base + static_cast<unsigned>(i);
  sim::ScenarioDraw d = sim::draw(plan.space, seed);
  const sim::ArmModel arm = arm_of(plan);
  for (int k = 1; k <= 100; ++k) {
    const thesis::PixelSetup px = pixel_setup_of(d);
    const thesis::ThesisSetup setup = thesis::pixel_thesis_setup(plan.setting, px);
    const sim::CameraModel cam = thesis::pixel_camera(px, d.seed);
    bool fits = false;
    try {
      const sim::Scenario sc =
          thesis::pixel_scenario(thesis::Task::moving, px, setup, cam, arm, d.seed);
      // A recorded trajectory goes where it goes; a drawn path must stay where the arm can
      // hold the grasp pose, or the run tests the arm's reach and not the servo.
      fits = plan.trajectory || grasp_within_reach(sc, arm, plan.space.half_width);
    } catch (const std::invalid_argument&) {
      // Some sensor does not see every marker at this start.
    }
    if (fits) return d;
    // Draw the start pose again.
    const sim::ScenarioDraw again = sim::draw(plan.space, seed + 7919u * static_cast<unsigned>(k));
    d.start_distance_m = again.start_distance_m;
    d.start_x_m = again.start_x_m;
    d.start_y_m = again.start_y_m;
    d.start_roll_deg = again.start_roll_deg;
    d.start_tilt_deg = again.start_tilt_deg;
  }
  throw std::invalid_argument(
      "parallax_catch: no start pose of the scenario space lets every sensor see every marker "
      "with the whole path square within the arm's reach");
}

double moving_gain(const Plan& plan, const Case& c, double frame_rate_hz, double setting_gain) {
  if (plan.gain > 0) return plan.gain;
  const bool images = plan.from_pixels;
  const double gain = images && c.gain_from_pixels > 0 ? c.gain_from_pixels : c.gain;
  const double per_rate = images && c.gain_per_frame_rate_from_pixels > 0
                              ? c.gain_per_frame_rate_from_pixels
                              : c.gain_per_frame_rate;
  double lambda = gain > 0 ? gain : setting_gain;
  if (per_rate > 0) lambda = std::min(lambda, per_rate * frame_rate_hz);
  return lambda;
}

RunResult run_one(const Plan& plan, int scenario, const sim::ScenarioDraw& d, const Case& c,
                  std::vector<sim::TraceRow>* trace) {
  const thesis::PixelSetup px = pixel_setup_of(d);
  thesis::ThesisSetup setup = thesis::pixel_thesis_setup(plan.setting, px);
  thesis::PredictorTuning tuning = thesis::tuning_for(plan.setting);
  setup.moving_gain = moving_gain(plan, c, d.frame_rate_hz, setup.moving_gain);
  if (c.kf_accel_px > 0) tuning.kf_acceleration_px = c.kf_accel_px;
  if (plan.from_pixels && c.kf_accel_px_from_pixels > 0)
    tuning.kf_acceleration_px = c.kf_accel_px_from_pixels;
  if (c.max_missing_frames >= 0) tuning.max_missing_frames = c.max_missing_frames;
  if (plan.max_missing_frames >= 0) tuning.max_missing_frames = plan.max_missing_frames;
  if (plan.kf_accel_px > 0) tuning.kf_acceleration_px = plan.kf_accel_px;
  if (c.measurement_sigma_px > 0) tuning.measurement_sigma_px = c.measurement_sigma_px;
  if (plan.measurement_sigma_px > 0) tuning.measurement_sigma_px = plan.measurement_sigma_px;
  if (plan.ct_accel_px > 0) tuning.ct_linear_accel_px = plan.ct_accel_px;
  if (plan.ct_turn_rad > 0) tuning.ct_angular_accel = plan.ct_turn_rad;
  if (!plan.ego_motion) setup.ego_motion = false;
  if (c.damping > 0) setup.damping = c.damping;
  if (plan.damping > 0) setup.damping = plan.damping;
  setup.integrate_ego_motion =
      plan.integrate_ego_motion < 0 ? c.integrate_ego_motion : plan.integrate_ego_motion == 1;
  setup.prefer_measured_points =
      plan.prefer_measured_points < 0 ? c.prefer_measured_points : plan.prefer_measured_points == 1;
  // The features' age just before a frame arrives is the latency, its jitter and a frame
  // period (two, if one is dropped): the servo waits that long, with a frame of margin, before
  // it calls them stale (the servo's own 0.25 s stops a 15 Hz camera with 3 frames of
  // latency between every two frames).
  setup.stale_timeout = plan.stale_timeout > 0
                            ? plan.stale_timeout
                            : std::max(0.25, d.latency_s() + d.jitter_s + 3 / d.frame_rate_hz);
  const sim::ArmModel arm = arm_of(plan);
  sim::CameraModel cam = thesis::pixel_camera(px, d.seed);
  if (c.sensor != Camera::mono) cam.true_rig = thesis::true_rig(c.sensor, px);
  cam.latency_jitter = d.jitter_s;
  cam.drop_probability = d.drop_probability;
  cam.occluded_point = d.occluded_marker;
  cam.occlusion_from = d.occlusion_from_s;
  cam.occlusion_to = d.occlusion_to_s;
  if (!plan.from_pixels) cam.noise_px = d.noise_px;
  const sim::Scenario sc = scenario_of(plan, d, px, setup, cam, arm);
  std::unique_ptr<sim::PixelFrontEnd> front_end;
  if (plan.from_pixels) {
    vision::DetectorConfig detector;
    detector.method = px.method;
    front_end = std::make_unique<sim::PixelFrontEnd>(
        cam.camera, sim::square_markers(px.target_side, px.marker_radius), px.render, detector);
    cam.front_end = front_end.get();
  }
  const bool keep = trace != nullptr;
  Case own = c;  // the bank's own parameters for this feed
  if (plan.from_pixels && c.imm_quiet_px_from_pixels > 0)
    own.imm_quiet_px = c.imm_quiet_px_from_pixels;
  thesis::ThesisRun run = c.own_bank == Case::OwnBank::constant_acceleration
                              ? run_constant_acceleration(c, sc, setup, tuning, cam, arm, keep)
                          : c.own_bank == Case::OwnBank::imm
                              ? run_imm(own, sc, setup, tuning, cam, arm, keep)
                          : c.own_bank == Case::OwnBank::imm_turn
                              ? run_imm_turn(own, sc, setup, tuning, cam, arm, keep)
                              : thesis::run_moving_scenario(c.sensor, c.predictor, c.law, sc, setup,
                                                            tuning, cam, arm, keep, 10);
  if (trace) *trace = std::move(run.trace);
  RunResult r;
  r.scenario = scenario;
  r.draw = d;
  r.c = c;
  r.recorded = plan.trajectory.has_value();
  r.from_pixels = plan.from_pixels;
  r.setting = plan.setting;
  r.metrics = run.metrics;
  return r;
}

std::vector<RunResult> run_plan(const Plan& plan, const std::function<void(int, int)>& progress) {
  plan.space.validate();
  if (plan.shards < 1 || plan.shard < 1 || plan.shard > plan.shards)
    throw std::invalid_argument("parallax_catch: the shard must be K/N with 1 <= K <= N");
  if (plan.cases.empty()) throw std::invalid_argument("parallax_catch: no case to run");
  const std::vector<int> scenarios = shard_scenarios(plan);
  std::vector<sim::ScenarioDraw> draws;
  for (int i : scenarios) draws.push_back(scenario_draw(plan, i));
  const int n_cases = static_cast<int>(plan.cases.size());
  const int total = static_cast<int>(scenarios.size()) * n_cases;
  std::vector<RunResult> out(static_cast<std::size_t>(total));
  std::atomic<int> next{0};
  std::mutex lock;
  int done = 0;
  std::string failure;
  auto worker = [&] {
    for (;;) {
      const int job = next.fetch_add(1);
      if (job >= total) return;
      const int s = job / n_cases, k = job % n_cases;
      try {
        out[static_cast<std::size_t>(job)] =
            run_one(plan, scenarios[static_cast<std::size_t>(s)],
                    draws[static_cast<std::size_t>(s)], plan.cases[static_cast<std::size_t>(k)]);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> g(lock);
        if (failure.empty()) failure = e.what();
        next = total;  // stop the others
        return;
      }
      std::lock_guard<std::mutex> g(lock);
      ++done;
      if (progress) progress(done, total);
    }
  };
  int jobs = plan.jobs > 0 ? plan.jobs : static_cast<int>(std::thread::hardware_concurrency());
  jobs = std::max(1, std::min(jobs, std::max(1, total)));
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (!failure.empty()) throw std::runtime_error(failure);
  return out;
}

void for_each_column(const RunResult& r, ColumnSink& out) {
  const sim::ScenarioDraw& d = r.draw;
  const sim::Metrics& m = r.metrics;
  out.integer("scenario", r.scenario);
  out.integer("seed", d.seed);
  out.text("sensor", thesis::to_string(r.c.sensor));
  out.text("predictor", r.c.name);
  out.text("law", thesis::to_string(r.c.law));
  out.text("path", r.recorded ? "recorded" : sim::to_string(d.path));
  out.number("speed_mps", d.speed_mps);
  out.number("latency_s", d.latency_s());
  out.number("frame_rate_hz", d.frame_rate_hz);
  out.number("jitter_s", d.jitter_s);
  out.number("start_distance_m", d.start_distance_m);
  out.number("start_x_m", d.start_x_m);
  out.number("start_y_m", d.start_y_m);
  out.number("start_roll_deg", d.start_roll_deg);
  out.number("start_tilt_deg", d.start_tilt_deg);
  out.number("target_side_m", d.target_side_m);
  out.number("noise_px", d.noise_px);
  out.number("render_noise", d.render_noise);
  out.number("blur_px", d.blur_px);
  out.number("gradient", d.gradient);
  out.integer("occluded_marker", d.occluded_marker);
  out.number("occlusion_from_s", d.occlusion_from_s);
  out.number("occlusion_to_s", d.occlusion_to_s);
  out.number("drop_probability", d.drop_probability);
  out.text("feed", r.from_pixels ? "pixels" : "exact");
  out.text("setting", thesis::to_string(r.setting));
  out.integer("grasped", m.caught ? 1 : 0);
  out.number("grasp_error_m", m.catch_error_mm / 1000);
  out.number("grasp_error_deg", m.catch_error_deg);
  out.number("time_to_grasp_s", m.catch_time_s);
  out.number("track_p50_px", m.track_p50_px);
  out.number("track_p95_px", m.track_p95_px);
  out.number("track_max_px", m.track_max_px);
  out.number("feature_p50_px", m.feature_p50_px);
  out.number("feature_p95_px", m.feature_p95_px);
  out.number("feature_max_px", m.feature_max_px);
  out.integer("lost_point_frames", m.lost_point_frames);
  out.integer("dropped_frames", m.dropped_frames);
  out.integer("stopped_cycles", m.stopped_cycles);
  out.number("time_at_limit_s", m.limit_events * 1e-3);
  out.number("final_error_m", m.grasp_error_mm / 1000);
  out.number("pose_offset_m", m.pose_offset_mm / 1000);
  out.number("pose_offset_sd_m", m.pose_offset_sd_mm / 1000);
  out.number("unseen_s", m.unseen_s);
  out.number("unseen_motion_m", m.unseen_motion_mm / 1000);
  out.integer("newest_frame_outliers", m.newest_frame_outliers);
  out.text("final_status", to_string(m.final_status));
}

std::string runs_header() {
  struct Names final : ColumnSink {
    std::string line;
    void add(const char* name) { line += (line.empty() ? "" : ",") + std::string(name); }
    void number(const char* name, double) override { add(name); }
    void integer(const char* name, long) override { add(name); }
    void text(const char* name, const std::string&) override { add(name); }
  } names;
  for_each_column(RunResult(), names);
  return names.line;
}

std::string format_row(const RunResult& r) {
  struct Row final : ColumnSink {
    std::string line;
    bool first = true;
    void add(const std::string& v) {
      if (!first) line += ',';
      first = false;
      line += v;
    }
    void number(const char*, double v) override { add(num(v)); }
    void integer(const char*, long v) override { add(std::to_string(v)); }
    void text(const char*, const std::string& v) override { add(v); }
  } row;
  for_each_column(r, row);
  return row.line;
}

void wilson(long k, long n, double z, double& lo, double& hi) {
  if (n <= 0) {
    lo = 0;
    hi = 1;
    return;
  }
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  const double denom = 1 + z2 / nn;
  const double centre = (p + z2 / (2 * nn)) / denom;
  const double half = z / denom * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
  lo = std::max(0.0, centre - half);
  hi = std::min(1.0, centre + half);
}

std::string summary_csv(const std::string& header, const std::vector<std::string>& rows) {
  const std::vector<std::string> cols = split(header);
  auto col = [&](const char* name) {
    for (std::size_t i = 0; i < cols.size(); ++i)
      if (cols[i] == name) return i;
    throw std::invalid_argument(std::string("parallax_catch: runs.csv has no column ") + name);
  };
  const std::size_t c_sensor = col("sensor"), c_pred = col("predictor"), c_law = col("law"),
                    c_speed = col("speed_mps"), c_grasped = col("grasped"),
                    c_t50 = col("track_p50_px"), c_t95 = col("track_p95_px"),
                    c_f95 = col("feature_p95_px"), c_final = col("final_error_m"),
                    c_status = col("final_status");
  struct Row {
    double speed, t50, t95, f95, final_m;
    bool grasped, ok;
  };
  std::vector<std::string> keys;
  std::map<std::string, std::vector<Row>> groups;
  double vmax = 0;
  for (const std::string& line : rows) {
    const std::vector<std::string> f = split(line);
    if (f.size() != cols.size())
      throw std::invalid_argument("parallax_catch: a row of runs.csv has " +
                                  std::to_string(f.size()) + " fields, the header " +
                                  std::to_string(cols.size()));
    const std::string key = f[c_sensor] + "," + f[c_pred] + "," + f[c_law];
    if (!groups.count(key)) keys.push_back(key);
    Row r{std::strtod(f[c_speed].c_str(), nullptr),
          std::strtod(f[c_t50].c_str(), nullptr),
          std::strtod(f[c_t95].c_str(), nullptr),
          std::strtod(f[c_f95].c_str(), nullptr),
          std::strtod(f[c_final].c_str(), nullptr),
          f[c_grasped] == "1",
          f[c_status] == "ok"};
    vmax = std::max(vmax, r.speed);
    groups[key].push_back(r);
  }
  std::ostringstream o;
  o << "sensor,predictor,law,speed_band,runs,grasped,grasp_rate,ci_low,ci_high,track_p50_px,"
       "track_p95_px,feature_p95_px,misses,misses_reported_ok\n";
  const int bands = std::max(1, static_cast<int>(std::ceil(vmax / 0.05 - 1e-9)));
  for (const std::string& key : keys) {
    const std::vector<Row>& g = groups[key];
    for (int b = -1; b < bands; ++b) {
      std::vector<double> t50, t95, f95;
      long n = 0, k = 0, misses = 0, misses_ok = 0;
      for (const Row& r : g) {
        if (b >= 0) {
          const int rb = std::min(bands - 1, static_cast<int>(std::floor(r.speed / 0.05)));
          if (rb != b) continue;
        }
        ++n;
        k += r.grasped ? 1 : 0;
        t50.push_back(r.t50);
        t95.push_back(r.t95);
        f95.push_back(r.f95);
        if (r.final_m > 0.02) {
          ++misses;
          misses_ok += r.ok ? 1 : 0;
        }
      }
      if (n == 0) continue;
      double lo, hi;
      wilson(k, n, 1.96, lo, hi);
      const std::string band =
          b < 0 ? "all" : std::to_string(5 * b) + "-" + std::to_string(5 * b + 5) + "cm/s";
      o << key << ',' << band << ',' << n << ',' << k << ','
        << num(static_cast<double>(k) / static_cast<double>(n)) << ',' << num(lo) << ',' << num(hi)
        << ',' << num(sim::detail::quantile(t50, 0.5)) << ','
        << num(sim::detail::quantile(t95, 0.95)) << ',' << num(sim::detail::quantile(f95, 0.95))
        << ',' << misses << ',' << misses_ok << '\n';
    }
  }
  return o.str();
}

bool write_outputs(const std::string& dir, const std::string& header,
                   const std::vector<std::string>& rows) {
  std::string summary;
  try {
    summary = summary_csv(header, rows);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return false;
  }
  std::ofstream runs(dir + "/runs.csv", std::ios::binary);
  std::ofstream sum(dir + "/summary.csv", std::ios::binary);
  if (!runs || !sum) {
    std::fprintf(stderr, "parallax_catch: cannot write in %s\n", dir.c_str());
    return false;
  }
  runs << header << '\n';
  for (const std::string& r : rows) runs << r << '\n';
  sum << summary;
  runs.close();
  sum.close();
  if (!runs || !sum) {
    std::fprintf(stderr, "parallax_catch: writing in %s failed\n", dir.c_str());
    return false;
  }
  return true;
}

bool merge_shards(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                  std::string& error) {
  if (shard_dirs.empty()) {
    error = "parallax_catch merge: no shard directory given";
    return false;
  }
  std::string header;
  std::map<long, std::vector<std::string>> by_scenario;
  std::map<long, std::string> owner;
  for (const std::string& dir : shard_dirs) {
    const std::string file = dir + "/runs.csv";
    std::ifstream in(file, std::ios::binary);
    if (!in) {
      error = "parallax_catch merge: " + file + ": cannot be opened";
      return false;
    }
    std::string line;
    if (!std::getline(in, line)) {
      error = "parallax_catch merge: " + file + ": empty (no header)";
      return false;
    }
    if (header.empty()) header = line;
    if (line != header) {
      error = "parallax_catch merge: " + file + ":1: its header differs from " + shard_dirs[0] +
              "/runs.csv's";
      return false;
    }
    long n = 1;
    while (std::getline(in, line)) {
      ++n;
      if (line.empty()) continue;
      char* end = nullptr;
      const long s = std::strtol(line.c_str(), &end, 10);
      if (end == line.c_str() || *end != ',') {
        error = "parallax_catch merge: " + file + ":" + std::to_string(n) +
                ": the row does not start with a scenario number";
        return false;
      }
      const auto it = owner.find(s);
      if (it != owner.end() && it->second != dir) {
        error = "parallax_catch merge: " + file + ":" + std::to_string(n) + ": scenario " +
                std::to_string(s) + " is also in " + it->second;
        return false;
      }
      owner[s] = dir;
      by_scenario[s].push_back(line);
    }
  }
  std::vector<std::string> rows;
  for (auto& [s, r] : by_scenario) rows.insert(rows.end(), r.begin(), r.end());
  if (!write_outputs(out_dir, header, rows)) {
    error = "parallax_catch merge: cannot write " + out_dir;
    return false;
  }
  return true;
}

}  // namespace parallax::catching
