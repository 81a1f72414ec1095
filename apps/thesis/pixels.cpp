// Thesis §5.6 in simulation, from rendered images (libparallax_thesis). The runs
// themselves are the §4.2 ones (run_fixed_scenario, run_moving_scenario); this unit builds
// the §5.6 scene, cameras, true rig and front end around them.
#include "thesis/pixels.hpp"

#include <memory>

namespace parallax::thesis {

ThesisSetup pixel_thesis_setup(Setting s, const PixelSetup& px) {
  ThesisSetup setup = setup_for(s);
  setup.fixed_baseline = setup.moving_baseline = px.baseline;
  setup.verged_angle = px.verged_angle;
  setup.target_side = px.target_side;
  setup.fixed_duration = px.fixed_duration;
  setup.moving_duration = px.moving_duration;
  setup.target_speed = px.target_speed;
  return setup;
}

CameraModel pixel_camera(const PixelSetup& px, unsigned seed) {
  if (!(px.frame_rate > 0 && px.frame_rate <= 1000) ||
      !(px.latency_frames >= 0 && px.latency_frames <= 100))
    throw std::invalid_argument(
        "parallax::sim::pixel_camera: frame_rate must be in (0, 1000] Hz, latency_frames in [0, "
        "100]");
  CameraModel cam;
  cam.camera = PinholeCamera<double>::logitech_c270();
  cam.frame_rate = px.frame_rate;
  cam.latency = px.latency_frames / px.frame_rate;
  cam.noise_px = 0;
  cam.quantize = false;
  cam.seed = seed;
  return cam;
}

StereoRig<double> true_rig(Camera c, const PixelSetup& px) {
  if (!(std::abs(px.calibration_error_deg) <= 45))
    throw std::invalid_argument(
        "parallax::sim::true_rig: calibration_error_deg must be in [-45, 45]");
  StereoRig<double> rig = rig_for(c, pixel_thesis_setup(Setting::parallax, px), Task::moving);
  Pose<double> turn = Pose<double>::Identity();
  turn.linear() = Eigen::AngleAxisd(px.calibration_error_deg * M_PI / 180, Vec3<double>::UnitZ())
                      .toRotationMatrix();
  rig.right_T_sensor = turn * rig.right_T_sensor;  // the right camera turned about its own z
  rig.validate();
  return rig;
}

namespace {

/// Smallest margin [px] by which every marker's disc (centre ± its radius in pixels) lies
/// inside every image of sensor `c` at `s_T_t`; −inf if a marker is behind a camera.
double disc_margin(Camera c, const PixelSetup& px, const ThesisSetup& setup, const CameraModel& cam,
                   const Pose<double>& s_T_t) {
  const StereoRig<double> rig = rig_for(c, setup, Task::moving);
  const std::vector<Marker> markers = square_markers(px.target_side, px.marker_radius);
  double margin = INFINITY;
  for (const Marker& m : markers) {
    const Vec3<double> p = s_T_t * m.position;
    const int n = c == Camera::mono ? 1 : 2;
    for (int k = 0; k < n; ++k) {
      const Vec3<double> pc =
          c == Camera::mono ? p : (k == 0 ? rig.left_T_sensor : rig.right_T_sensor) * p;
      const Projection<double> pr = cam.camera.project(pc);
      if (pr.status != Status::ok && pr.status != Status::outside_image) return -INFINITY;
      const double r = cam.camera.fx * m.radius / pc.z();
      margin = std::min({margin, pr.uv.x() - r, pr.uv.y() - r, cam.camera.width - 1 - pr.uv.x() - r,
                         cam.camera.height - 1 - pr.uv.y() - r});
    }
  }
  return margin;
}

double worst_margin(const PixelSetup& px, const ThesisSetup& setup, const CameraModel& cam,
                    const Pose<double>& s_T_t) {
  double m = INFINITY;
  for (Camera c : {Camera::mono, Camera::parallel, Camera::verged})
    m = std::min(m, disc_margin(c, px, setup, cam, s_T_t));
  return m;
}

}  // namespace

double pixel_grasp_distance(Task task, const PixelSetup& px, const ThesisSetup& setup,
                            const CameraModel& cam) {
  const double want = task == Task::fixed ? px.fixed_margin_px : px.moving_margin_px;
  for (int k = 0; k <= 170; ++k) {
    Pose<double> s_T_t = Pose<double>::Identity();
    s_T_t.translation() = Vec3<double>(0, 0, 0.15 + 0.005 * k);
    if (worst_margin(px, setup, cam, s_T_t) >= want) return s_T_t.translation().z();
  }
  throw std::invalid_argument(
      "parallax::sim::pixel_grasp_distance: no grasp distance up to 1 m leaves every marker " +
      std::to_string(want) + " px inside every image");
}

Scenario pixel_scenario(Task task, const PixelSetup& px, const ThesisSetup& setup,
                        const CameraModel& cam, const ArmModel& arm, unsigned seed) {
  Scenario sc;
  sc.target_points = square_target(px.target_side);
  Pose<double> start = Pose<double>::Identity();
  start.linear() = (Eigen::AngleAxisd(px.start_tilt_deg * M_PI / 180, Vec3<double>::UnitX()) *
                    Eigen::AngleAxisd(px.start_roll_deg * M_PI / 180, Vec3<double>::UnitZ()))
                       .toRotationMatrix();
  start.translation() = Vec3<double>(px.start_x, px.start_y, px.start_distance);
  if (!(worst_margin(px, setup, cam, start) >= 0))
    throw std::invalid_argument(
        "parallax::sim::pixel_scenario: some sensor does not see every marker at the start");
  sc.sensor_T_target0 = start;
  Pose<double> grasp = Pose<double>::Identity();
  grasp.translation() = Vec3<double>(0, 0, pixel_grasp_distance(task, px, setup, cam));
  sc.target_T_grasp = grasp.inverse(Eigen::Isometry);
  sc.control_rate = setup.control_rate;
  sc.tracking_start_s = setup.tracking_start_s;
  if (task == Task::fixed) {
    sc.duration = setup.fixed_duration;
    sc.converged_px = setup.fixed_converged_px;
  } else {
    // §5.6.2: "the object is manually and randomly moved within the cameras field of view
    // with a relatively small speed": a random smooth path, planar in the world's x–y plane,
    // which faces the sensor at q0 (its optical axis is within 2.4° of the world's z).
    (void)arm;
    sc.motion = TargetMotion::random_smooth(Vec3<double>::Zero(), setup.target_speed, seed,
                                            setup.moving_duration + 1, true);
    sc.duration = setup.moving_duration;
    sc.converged_px = setup.moving_converged_px;
  }
  return sc;
}

PixelRun run_pixel_experiment(Setting s, Task task, Camera c, Predictor p, Feed feed, unsigned seed,
                              const PixelSetup& px, bool keep_trace, int trace_every) {
  const ThesisSetup setup = pixel_thesis_setup(s, px);
  const PredictorTuning tuning = tuning_for(s);
  const ArmModel arm;
  CameraModel cam = pixel_camera(px, seed);
  if (c != Camera::mono) cam.true_rig = true_rig(c, px);
  cam.taught_desired = px.taught_desired;
  const Scenario sc = pixel_scenario(task, px, setup, cam, arm, seed);
  std::unique_ptr<PixelFrontEnd> front_end;
  if (feed == Feed::pixels) {
    RenderConfig render = px.render;
    render.seed = seed;
    vision::DetectorConfig detector;
    detector.method = px.method;
    front_end = std::make_unique<PixelFrontEnd>(
        cam.camera, square_markers(px.target_side, px.marker_radius), render, detector);
    cam.front_end = front_end.get();
  }
  PixelRun r;
  r.task = task;
  r.feed = feed;
  r.calibration_error_deg = c == Camera::mono ? 0.0 : px.calibration_error_deg;
  r.taught_desired = px.taught_desired;
  if (task == Task::fixed) {
    r.run = run_fixed_scenario(c, sc, setup, cam, arm, keep_trace, trace_every);
  } else {
    if (!Table52Predictors::find(p.name()))
      throw std::invalid_argument("parallax::sim::run_pixel_experiment: the moving task: " +
                                  Table52Predictors::unknown(p));
    r.run = run_moving_scenario(c, p, MovingLaw::integral, sc, setup, tuning, cam, arm, keep_trace,
                                trace_every);
  }
  r.run.setting = s;
  r.run.seed = seed;
  if (front_end) r.front_end = front_end->stats();
  return r;
}

const Table52Row* table_5_2(Camera c, Predictor p) {
  static const Table52Row rows[] = {
      {Camera::mono, Kf::id, 8.8, 101, 42, 91},    {Camera::mono, Ekf::id, 6.5, 94, 32, 26},
      {Camera::mono, Rls::id, 11.8, 109, 45, 110}, {Camera::verged, Kf::id, 7.2, 39, 19, 77},
      {Camera::verged, Ekf::id, 5.5, 31, 15, 11},  {Camera::verged, Rls::id, 10, 41, 21, 108},
  };
  for (const Table52Row& r : rows)
    if (r.camera == c && r.predictor == p) return &r;
  return nullptr;
}

}  // namespace parallax::thesis
