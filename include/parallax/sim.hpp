/// @file
/// Umbrella header of sim/: target motions (and recorded ones from files), the scenario space
/// of the catch Monte Carlo, the closed-loop simulator, the marker renderer and
/// the simulated RC8 (which, as a b-CAP server, needs POSIX sockets).
/// Separate from `parallax/parallax.hpp` because it is for offline runs (it allocates), not the
/// control path.
#pragma once

#include "parallax/parallax.hpp"
#include "parallax/sim/arm_model.hpp"
#include "parallax/sim/camera_model.hpp"
#include "parallax/sim/closed_loop.hpp"
#include "parallax/sim/metrics.hpp"
#include "parallax/sim/pixel_front_end.hpp"
#include "parallax/sim/rc8_sim.hpp"
#include "parallax/sim/render.hpp"
#include "parallax/sim/scenario.hpp"
#include "parallax/sim/scenario_space.hpp"
#include "parallax/sim/target_motion.hpp"
#include "parallax/sim/trajectory_file.hpp"
