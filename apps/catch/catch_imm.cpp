// The catch Monte Carlo's IMM bank (one unit: it instantiates the servos of its own filter):
// predict::ImmFilter over a quiet and a manoeuvring constant-velocity model, added beside the
// thesis application without editing it (docs/extending.md).
#include "catch/catch_runs.hpp"
#include "parallax/predict/imm.hpp"
#include "thesis/experiments_impl.hpp"

namespace parallax::catching {

thesis::ThesisRun run_imm(const Case& c, const sim::Scenario& sc, const thesis::ThesisSetup& setup,
                          const thesis::PredictorTuning& tuning, const sim::CameraModel& cam,
                          const sim::ArmModel& arm, bool keep_trace) {
  using Filter = predict::ImmFilter<predict::ConstantVelocity<double>>;
  const double f = cam.camera.fx;  // the bank runs in normalized coordinates: σ in px / f
  predict::ModelPair<predict::ConstantVelocity<double>> pair =
      predict::manoeuvring_pair(c.imm_quiet_px / f, c.imm_manoeuvre_px / f);
  pair.first_sojourn = c.imm_sojourn_s[0];
  pair.second_sojourn = c.imm_sojourn_s[1];
  const thesis::detail::MovingArgs args{c.sensor, c.law, sc,         setup, tuning,
                                        cam,      arm,   keep_trace, 10};
  thesis::ThesisRun run = thesis::detail::moving_with(
      args, thesis::detail::make_bank<Filter>(pair, tuning, f, setup.ego_motion));
  run.law = thesis::to_string(c.law);
  return run;
}

}  // namespace parallax::catching
