/// @file
/// The scenario space of the catch Monte Carlo (`parallax_catch`, docs/catching.md): ranges
/// for every parameter of a moving-target grasp — target path family and speed, where the
/// target starts (distance, lateral offset, roll, tilt), its size, camera rate, latency and
/// its jitter, and the realism of the detection (pixel noise, blur, a lighting gradient, one
/// marker occluded for a while, dropped frames) — and `draw`, which turns a seed into one
/// point of it. The same seed always gives the same scenario. Not on the control path.
#pragma once

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallax/sim/target_motion.hpp"

namespace parallax::sim {

/// The ranges a scenario is drawn from (uniform unless said otherwise).
struct ScenarioSpace {
  /// Path families, drawn with equal probability.
  std::vector<PathFamily> families = {PathFamily::sinusoid,    PathFamily::circle,
                                      PathFamily::line,        PathFamily::singer,
                                      PathFamily::stop_and_go, PathFamily::abrupt_turns};
  double speed_min = 0.0, speed_max = 0.20;  ///< target path speed [m/s]
  double half_width = 0.10;                  ///< the path stays in a square of this half-width [m]
  double start_distance_min = 0.32, start_distance_max = 0.45;  ///< along the optical axis [m]
  double start_lateral_max = 0.03;  ///< |x|, |y| offset of the target at the start [m]
  double start_roll_max_deg = 45;   ///< about the optical axis, ±
  double start_tilt_max_deg = 10;   ///< about the sensor's x axis, ±
  double target_side_min = 0.035, target_side_max = 0.05;  ///< the marker square's side [m]
  /// Camera frame rates [Hz], drawn with equal probability.
  std::vector<double> frame_rates = {30};
  int latency_frames_min = 1, latency_frames_max = 1;  ///< capture → servo, whole frames
  double jitter_max_frames = 0.0;                      ///< extra latency, uniform [0, this]
  double noise_px_max = 0.5;  ///< exact feed: σ of pixel noise, uniform [0, this] [px]
  double render_noise_min = 1.0, render_noise_max = 4.0;  ///< images: σ [grey levels]
  double blur_max_px = 1.0;                               ///< images: blur σ [px]
  double gradient_max = 0.4;            ///< images: brightness ±this/2 across the image
  double occlusion_probability = 0.25;  ///< one marker hidden for 0.3–1.0 s
  double drop_probability_max = 0.05;   ///< each frame lost whole with p uniform [0, this]
  double duration = 15;                 ///< [s]

  /// Every range non-empty and inside what the simulator takes; throws std::invalid_argument
  /// naming the first that is not.
  void validate() const {
    auto need = [](bool ok, const char* what) {
      if (!ok) throw std::invalid_argument(std::string("parallax::sim::ScenarioSpace: ") + what);
    };
    need(!families.empty(), "families must not be empty");
    need(speed_min >= 0 && speed_max >= speed_min && speed_max <= 2,
         "speed must satisfy 0 <= speed_min <= speed_max <= 2 m/s");
    need(half_width > 0 && half_width <= 1, "half_width must be in (0, 1] m");
    need(start_distance_min > 0 && start_distance_max >= start_distance_min,
         "start distance range must be positive and ordered");
    need(start_lateral_max >= 0 && start_roll_max_deg >= 0 && start_roll_max_deg <= 180 &&
             start_tilt_max_deg >= 0 && start_tilt_max_deg < 90,
         "start offsets must be >= 0 (roll <= 180 deg, tilt < 90 deg)");
    need(target_side_min > 0 && target_side_max >= target_side_min,
         "target side range must be positive and ordered");
    need(!frame_rates.empty(), "frame_rates must not be empty");
    for (double r : frame_rates) need(r > 0 && r <= 1000, "frame rates must be in (0, 1000] Hz");
    need(latency_frames_min >= 0 && latency_frames_max >= latency_frames_min &&
             latency_frames_max <= 100,
         "latency frames must satisfy 0 <= min <= max <= 100");
    need(jitter_max_frames >= 0 && noise_px_max >= 0 && render_noise_min >= 0 &&
             render_noise_max >= render_noise_min && render_noise_max <= 100 && blur_max_px >= 0 &&
             blur_max_px <= 20 && gradient_max >= 0 && gradient_max <= 1,
         "detection ranges must be >= 0 (render noise <= 100, blur <= 20 px, gradient <= 1)");
    need(occlusion_probability >= 0 && occlusion_probability <= 1 && drop_probability_max >= 0 &&
             drop_probability_max < 1,
         "occlusion_probability in [0, 1], drop_probability_max in [0, 1)");
    need(duration > 0 && duration <= 600, "duration must be in (0, 600] s");
  }
};

/// One point of the space: everything a run needs beside the sensor, predictor and law.
struct ScenarioDraw {
  unsigned seed = 1;
  PathFamily path = PathFamily::sinusoid;
  double speed_mps = 0;
  double start_distance_m = 0.4, start_x_m = 0, start_y_m = 0;
  double start_roll_deg = 0, start_tilt_deg = 0;
  double target_side_m = 0.04;
  double frame_rate_hz = 30;
  int latency_frames = 1;
  double jitter_s = 0;  ///< the jitter's upper bound [s]
  double latency_s() const { return latency_frames / frame_rate_hz; }
  double noise_px = 0;      ///< exact feed
  double render_noise = 2;  ///< images
  double blur_px = 0;
  double gradient = 0;
  int occluded_marker = -1;  ///< −1: none
  double occlusion_from_s = 0, occlusion_to_s = 0;
  double drop_probability = 0;
  double duration_s = 15;
};

/// The scenario of `seed`: every parameter drawn from `space` by a generator seeded with it.
inline ScenarioDraw draw(const ScenarioSpace& space, unsigned seed) {
  space.validate();
  std::mt19937_64 gen(0x5DEECE66DULL ^ (static_cast<std::uint64_t>(seed) * 0x9E3779B97F4A7C15ULL));
  std::uniform_real_distribution<double> unit(0, 1);
  auto in = [&](double lo, double hi) { return lo + (hi - lo) * unit(gen); };
  auto pick = [&](std::size_t n) {
    return std::min(n - 1, static_cast<std::size_t>(unit(gen) * static_cast<double>(n)));
  };
  ScenarioDraw d;
  d.seed = seed;
  d.path = space.families[pick(space.families.size())];
  d.speed_mps = in(space.speed_min, space.speed_max);
  d.start_distance_m = in(space.start_distance_min, space.start_distance_max);
  d.start_x_m = in(-space.start_lateral_max, space.start_lateral_max);
  d.start_y_m = in(-space.start_lateral_max, space.start_lateral_max);
  d.start_roll_deg = in(-space.start_roll_max_deg, space.start_roll_max_deg);
  d.start_tilt_deg = in(-space.start_tilt_max_deg, space.start_tilt_max_deg);
  d.target_side_m = in(space.target_side_min, space.target_side_max);
  d.frame_rate_hz = space.frame_rates[pick(space.frame_rates.size())];
  d.latency_frames =
      space.latency_frames_min + static_cast<int>(pick(static_cast<std::size_t>(
                                     space.latency_frames_max - space.latency_frames_min + 1)));
  d.jitter_s = in(0, space.jitter_max_frames) / d.frame_rate_hz;
  d.noise_px = in(0, space.noise_px_max);
  d.render_noise = in(space.render_noise_min, space.render_noise_max);
  d.blur_px = in(0, space.blur_max_px);
  d.gradient = in(0, space.gradient_max);
  const bool occlude = unit(gen) < space.occlusion_probability;
  const int marker = static_cast<int>(pick(4));
  const double from = in(2, std::max(2.0, space.duration - 2)), span = in(0.3, 1.0);
  if (occlude) {
    d.occluded_marker = marker;
    d.occlusion_from_s = from;
    d.occlusion_to_s = from + span;
  }
  d.drop_probability = in(0, space.drop_probability_max);
  d.duration_s = space.duration;
  return d;
}

/// The motion of `d` in the plane spanned by u, v (unit vectors in the robot base) from the
/// origin: its family at its speed, seeded by its seed, inside `space.half_width`.
inline TargetMotion motion_of(const ScenarioDraw& d, const ScenarioSpace& space,
                              const Vec3<double>& u, const Vec3<double>& v) {
  FamilyParams p;
  p.speed = d.speed_mps;
  p.half_width = space.half_width;
  p.radius = std::min(0.05, space.half_width / 2);
  p.duration = d.duration_s + 1;
  p.u = u;
  p.v = v;
  p.seed = d.seed;
  return TargetMotion::family(d.path, Vec3<double>::Zero(), p);
}

}  // namespace parallax::sim
