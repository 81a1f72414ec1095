// The catch Monte Carlo behind parallax_catch (docs/catching.md): scenarios drawn from
// sim::ScenarioSpace on the §5.6 scene (two C270 cameras 12 cm apart, four markers on a
// square), each run with a sensor, a predictor and a law; one CSV row per run, a summary with
// Wilson intervals per case, shards and their merge. Not part of the library: a helper of the
// program and its tests.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "parallax/sim/scenario_space.hpp"
#include "thesis/pixels.hpp"

namespace parallax::catching {

using thesis::Camera;
using thesis::Kf;
using thesis::MovingLaw;
using thesis::Predictor;
using thesis::Setting;

/// One case: a sensor with a predictor and a law. `name` is what the CSV's predictor column
/// says ("default" for the default configuration).
struct Case {
  Camera sensor = Camera::verged;
  std::string name = "default";
  Predictor predictor = Kf::id;
  MovingLaw law = MovingLaw::predictor_feedforward;
  /// The KF's white-acceleration σ [px/s²] of this case (0: the setting's, or the plan's
  /// override).
  double kf_accel_px = 0;
  /// The same when the features come from rendered images (`--from-pixels`; 0: `kf_accel_px`).
  double kf_accel_px_from_pixels = 0;
  bool integrate_ego_motion = false;  ///< the servo's latency compensation by executed motion
  double gain = 0;                    ///< λ of the law [1/s] (0: the setting's)
  /// If > 0, λ is at most this × the camera's frame rate (features refreshed less often need a
  /// slower loop).
  double gain_per_frame_rate = 0;
  /// The same two when the features come from rendered images (0: `gain`,
  /// `gain_per_frame_rate`).
  double gain_from_pixels = 0, gain_per_frame_rate_from_pixels = 0;
  int max_missing_frames = -1;  ///< the bank's (−1: the setting's, 15)
  /// The servo's `prefer_measured_points`: a point missing from the last frame is left out
  /// while 3 others were measured, and predicted in only below that.
  bool prefer_measured_points = false;
  /// The filters' measurement σ [px] (R = σ² I; 0: the setting's, 5 px as the thesis's R = 25).
  double measurement_sigma_px = 0;
  /// μ of the servo's damped pseudo-inverse (0: the setting's, 0.01).
  double damping = 0;
  /// Instead of `predictor`, a bank the thesis application does not have (`OwnBank`).
  enum class OwnBank {
    none,
    /// the constant-acceleration KF (predict::ConstantAcceleration), white-jerk σ `jerk_px`
    constant_acceleration,
    /// the IMM of a quiet and a manoeuvring CV model (predict::ImmFilter), white-acceleration
    /// σ `imm_quiet_px` and `imm_manoeuvre_px` [px/s²], mean sojourns `imm_sojourn_s`
    imm,
    /// the IMM of a straight and a turning model of one state (predict::CartesianTurn):
    /// white-acceleration σ `imm_quiet_px` [px/s²] in both, the turn rate's σ
    /// `imm_turn_rad` [rad/s²], mean sojourns `imm_turn_sojourn_s`
    imm_turn,
  } own_bank = OwnBank::none;
  double jerk_px = 5000;       ///< [px/s³]
  double imm_quiet_px = 1000;  ///< [px/s²]
  /// The same when the features come from rendered images (0: `imm_quiet_px`).
  double imm_quiet_px_from_pixels = 0;
  double imm_manoeuvre_px = 5000;             ///< [px/s²]
  double imm_sojourn_s[2] = {2.0, 0.1};       ///< quiet, manoeuvring [s]
  double imm_turn_rad = 10;                   ///< [rad/s²]
  double imm_turn_sojourn_s[2] = {2.0, 2.0};  ///< straight, turning [s]
};

/// A run of case `c` (with `c.own_bank` constant_acceleration) on `sc` (catch_ca.cpp).
thesis::ThesisRun run_constant_acceleration(const Case& c, const sim::Scenario& sc,
                                            const thesis::ThesisSetup& setup,
                                            const thesis::PredictorTuning& tuning,
                                            const sim::CameraModel& cam, const sim::ArmModel& arm,
                                            bool keep_trace);
/// A run of case `c` (with `c.own_bank` imm) on `sc` (catch_imm.cpp).
thesis::ThesisRun run_imm(const Case& c, const sim::Scenario& sc, const thesis::ThesisSetup& setup,
                          const thesis::PredictorTuning& tuning, const sim::CameraModel& cam,
                          const sim::ArmModel& arm, bool keep_trace);
/// A run of case `c` (with `c.own_bank` imm_turn) on `sc` (catch_imm_turn.cpp).
thesis::ThesisRun run_imm_turn(const Case& c, const sim::Scenario& sc,
                               const thesis::ThesisSetup& setup,
                               const thesis::PredictorTuning& tuning, const sim::CameraModel& cam,
                               const sim::ArmModel& arm, bool keep_trace);

/// The default configuration of a sensor: what parallax_catch runs with no case flags. The
/// IMM bank of a straight and a turning model (predict::turning_pair; the ego-motion input,
/// integrated over the frame's age) at σ_a = 1000 px/s² and σ_α = 10 rad/s², and the
/// predictor feed-forward law at λ = 6 s⁻¹ (mono: 500 px/s², 3 s⁻¹), λ at most 0.2 × the
/// frame rate. The stereo σ_a follows the noise of the feed: 30 000 px/s² from rendered
/// images, whose detector is far more precise than the exact feed's 0–0.5 px noise.
/// docs/catching.md gives the sweeps they were chosen from and their checks on other seeds.
Case default_case(Camera sensor);

/// Whether the arm can hold the grasp pose of `sc` wherever a drawn path can take the target:
/// at the centre, the corners and the side midpoints of the square of `half_width` [m] around
/// its start in the base's x–y plane, each reached by small steps from the start configuration
/// (the corners walked out from the centre), every joint at least `margin_rad` from its
/// position limits. `scenario_draw` draws the start pose again until it holds.
bool grasp_within_reach(const sim::Scenario& sc, const sim::ArmModel& arm, double half_width,
                        double margin_rad = 0.05);
/// The default configuration before the turning IMM ("default_cv"): the same with one
/// constant-velocity KF per point in place of the IMM.
Case default_cv_case(Camera sensor);

/// parallax_catch's options for building cases (0 or −1: the case's own).
struct CaseOptions {
  double gain_per_rate = -1;  ///< λ at most this × the frame rate (−1: the case's own; 0: none)
  double jerk = 0;            ///< the constant-acceleration KF's white-jerk σ [px/s³]
  double imm_quiet = 0, imm_manoeuvre = 0;  ///< the IMM's white-acceleration σ [px/s²]
  double imm_sojourn[2] = {0, 0};           ///< the IMM's mean sojourns: quiet, manoeuvring [s]
  double imm_turn = 0;  ///< the turning IMM's turn-rate acceleration σ [rad/s²]
};

/// The cases of every sensor (mono, parallel, verged) × predictor × law, by name: predictor
/// "default" is `default_case` and "default_cv" `default_cv_case` (they have their own law),
/// "ca", "imm" and "imm_turn" the catch's own banks (the IMMs with the default configuration's
/// gain and latency compensation), any
/// other the thesis application's predictor of that name, each with every law of `laws` (pi,
/// ff). Throws std::invalid_argument naming the first unknown name and the list it is in.
std::vector<Case> make_cases(const std::vector<std::string>& sensors,
                             const std::vector<std::string>& predictors,
                             const std::vector<std::string>& laws,
                             const CaseOptions& options = CaseOptions());

/// What a Monte Carlo runs.
struct Plan {
  sim::ScenarioSpace space;
  Setting setting = Setting::parallax;
  bool from_pixels = false;
  int scenarios = 100;
  unsigned seed_base = 1;
  int shard = 1, shards = 1;  ///< this is shard `shard` of `shards` (1-based)
  std::vector<Case> cases;
  /// If set, every scenario's target follows this recorded motion (the robot base frame)
  /// instead of its drawn path; `path` is then "recorded".
  std::optional<sim::TargetMotion> trajectory;
  int jobs = 0;  ///< worker threads; 0: one per core
  /// Overrides of the setting's servo (≤ 0 or unset: the setting's own): λ of both laws,
  /// the KF's white-acceleration σ [px/s²], the predictors' ego-motion input.
  double gain = 0, kf_accel_px = 0;
  bool ego_motion = true;
  /// The servo's latency compensation by the executed motion (`integrate_ego_motion`):
  /// 1 on, 0 off, −1 the case's own (on for the default configuration).
  int integrate_ego_motion = -1;
  /// The servo's `prefer_measured_points`: 1 on, 0 off, −1 the case's own (on for the
  /// defaults).
  int prefer_measured_points = -1;
  int max_missing_frames = -1;      ///< overrides every case's (−1: none)
  double measurement_sigma_px = 0;  ///< overrides every case's filter σ [px] (0: none)
  double damping = 0;               ///< overrides every case's pseudo-inverse μ (0: none)
  /// Overrides of the coordinated-turn EKF's and UKF's (the thesis's heading model) process
  /// noise: σ_a along the heading [px/s²] and σ_α of the turn rate [rad/s²] (0: the setting's).
  double ct_accel_px = 0, ct_turn_rad = 0;
  /// The servo's `stale_timeout` [s] for every case (0: from the camera, max(0.25 s, latency
  /// + jitter + 3 frame periods); the servo's own default is 0.25 s).
  double stale_timeout = 0;
  /// The simulated arm's joint speed limit [rad/s] on every joint and acceleration limit
  /// [rad/s²] (0: the arm model's, 1 rad/s and 8 rad/s²): what-ifs for a faster arm.
  double joint_speed = 0, joint_accel = 0;
};

/// The simulated arm of a plan: sim::ArmModel with the plan's joint limits.
sim::ArmModel arm_of(const Plan& plan);

/// The scenario indices of the plan's shard: i in [0, scenarios) with i mod shards = shard − 1.
std::vector<int> shard_scenarios(const Plan& plan);

/// One run's result.
struct RunResult {
  int scenario = 0;
  sim::ScenarioDraw draw;
  Case c;
  bool recorded = false;
  bool from_pixels = false;
  Setting setting = Setting::parallax;
  sim::Metrics metrics;
};

/// The scenario drawn for index `i` (seed = seed_base + i), its start pose redrawn (seed +
/// 7919·k, k = 1, 2, …) until every sensor sees every marker at the start.
sim::ScenarioDraw scenario_draw(const Plan& plan, int i);

/// λ of case `c` in `plan` for a camera at `frame_rate_hz`: `--gain` if given, else the
/// case's own for the plan's feed (`setting_gain` if it has none), at most its bound × the
/// frame rate.
double moving_gain(const Plan& plan, const Case& c, double frame_rate_hz, double setting_gain);

/// Runs one scenario with one case (thread-safe: everything is local).
RunResult run_one(const Plan& plan, int scenario, const sim::ScenarioDraw& d, const Case& c,
                  std::vector<sim::TraceRow>* trace = nullptr);

/// Every (scenario, case) of the plan's shard on `plan.jobs` threads, in scenario-then-case
/// order; `progress(done, total)` is called after each run (from the worker that ran it, under
/// a lock).
std::vector<RunResult> run_plan(const Plan& plan,
                                const std::function<void(int, int)>& progress = nullptr);

/// Receives a run's columns, in runs.csv's order, by name and kind (a number is written with
/// six significant digits in runs.csv; `nan` and `inf` as such).
struct ColumnSink {
  virtual ~ColumnSink() = default;
  virtual void number(const char* name, double value) = 0;
  virtual void integer(const char* name, long value) = 0;
  virtual void text(const char* name, const std::string& value) = 0;
};
/// Hands every column of `r` to `out`: the one list of columns behind runs.csv (and the
/// Python module's rows).
void for_each_column(const RunResult& r, ColumnSink& out);

/// The header of runs.csv and one row of it.
std::string runs_header();
std::string format_row(const RunResult& r);

/// summary.csv from the rows of runs.csv (as text: a single run and a merge of shards give
/// the same bytes): per case and speed band (all, then 5 cm/s bands up to the fastest), runs,
/// grasps, the rate with its Wilson 95 % interval, and the error percentiles.
std::string summary_csv(const std::string& header, const std::vector<std::string>& rows);

/// Wilson score interval of k successes in n at z (1.96: 95 %); [0, 1] if n = 0.
void wilson(long k, long n, double z, double& lo, double& hi);

/// Writes DIR/runs.csv and DIR/summary.csv; false with a message on stderr if it cannot.
bool write_outputs(const std::string& dir, const std::string& header,
                   const std::vector<std::string>& rows);

/// Joins the runs.csv of the shard directories into `out_dir` (rows in scenario order, the
/// summary recomputed); false with a message naming the file and the reason if a shard is
/// missing, its header differs, or two shards hold the same scenario.
bool merge_shards(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                  std::string& error);

}  // namespace parallax::catching
