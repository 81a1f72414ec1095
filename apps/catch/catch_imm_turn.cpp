// The catch Monte Carlo's turning IMM bank, the default configuration's (one unit: it
// instantiates the servos of its own filter): predict::ImmFilter over a straight and a
// turning predict::CartesianTurn model, added beside the thesis application without editing
// it (docs/extending.md).
#include "catch/own_bank.hpp"
#include "parallax/predict/turn.hpp"

namespace parallax::catching {

thesis::ThesisRun run_imm_turn(const Case& c, const sim::Scenario& sc,
                               const thesis::ThesisSetup& setup,
                               const thesis::PredictorTuning& tuning, const sim::CameraModel& cam,
                               const sim::ArmModel& arm, bool keep_trace) {
  using Filter = predict::ImmFilter<predict::CartesianTurn<double>>;
  const double f = cam.camera.fx;  // the bank runs in normalized coordinates: σ_a in px / f
  predict::ModelPair<predict::CartesianTurn<double>> pair =
      predict::turning_pair(c.imm_quiet_px / f, c.imm_turn_rad);  // a turn rate is unit-free
  pair.first_sojourn = c.imm_turn_sojourn_s[0];
  pair.second_sojourn = c.imm_turn_sojourn_s[1];
  return run_own_bank<Filter>(c, pair, sc, setup, tuning, cam, arm, keep_trace);
}

}  // namespace parallax::catching
