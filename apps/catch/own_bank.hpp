// How the catch Monte Carlo runs a bank of its own (catch_ca.cpp, catch_imm.cpp,
// catch_imm_turn.cpp): the thesis application's moving-target run with that bank in place of
// its predictors, under the case's law. Each unit instantiates one filter's servos.
#pragma once

#include "catch/catch_runs.hpp"
#include "thesis/experiments_impl.hpp"

namespace parallax::catching {

/// Case `c` on `sc` with a bank of `Filter` built from `model` (in normalized coordinates: the
/// bank runs there, so σ in pixels is divided by the focal length before it comes here).
template <class Filter, class Model>
thesis::ThesisRun run_own_bank(const Case& c, const Model& model, const sim::Scenario& sc,
                               const thesis::ThesisSetup& setup,
                               const thesis::PredictorTuning& tuning, const sim::CameraModel& cam,
                               const sim::ArmModel& arm, bool keep_trace) {
  const thesis::detail::MovingArgs args{c.sensor, c.law, sc,         setup, tuning,
                                        cam,      arm,   keep_trace, 10};
  thesis::ThesisRun run = thesis::detail::moving_with(
      args, thesis::detail::make_bank<Filter>(model, tuning, cam.camera.fx, setup.ego_motion));
  run.law = thesis::to_string(c.law);
  return run;
}

}  // namespace parallax::catching
