// The catch Monte Carlo's IMM bank (one unit: it instantiates the servos of its own filter):
// predict::ImmFilter over a quiet and a manoeuvring constant-velocity model, added beside the
// thesis application without editing it (docs/extending.md).
#include "catch/own_bank.hpp"
#include "parallax/predict/imm.hpp"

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
  return run_own_bank<Filter>(c, pair, sc, setup, tuning, cam, arm, keep_trace);
}

}  // namespace parallax::catching
