// Part of parallax_demo (demo.cpp): `--from-pixels`, thesis §5.6 run from rendered
// images, in a unit of its own so that the §4.2 demo does not compile the
// renderer and the detector.
#pragma once

#include <string>

namespace parallax::demo {

struct PixelOptions {
  std::string out;
  std::string setting = "both";  ///< thesis, parallax or both
  int seeds = 5;
  unsigned first_seed = 1;
  int jobs = 0;                      ///< 0: one per hardware thread
  double calibration_error_deg = 2;  ///< the calibration-error runs' error
  std::string method = "hsv";        ///< the detector's colour test
  double brightness = 1.0;           ///< the renderer's gain
};

/// Runs the §5.6 experiments, prints Table 5.2 beside the thesis's and writes the CSVs to
/// `o.out`. Returns the exit code.
int run_from_pixels(const PixelOptions& o);

}  // namespace parallax::demo
