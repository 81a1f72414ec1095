/// @file
/// The feature banks of the turning filters: ExtendedKalmanFilterCT and
/// UnscentedKalmanFilterCT, for 1 … 8 points (bank_common.hpp).
#include "bank_common.hpp"
#include "parallax/predict/ekf.hpp"
#include "parallax/predict/ukf.hpp"

namespace parallax::python {

std::unique_ptr<AnyBank> turn_filter_bank(const py::handle& prototype, int points,
                                          int max_missing_frames) {
  using predict::CoordinatedTurn;
  using Ekf = predict::ExtendedKalmanFilter<CoordinatedTurn<double>>;
  using Ukf = predict::UnscentedKalmanFilter<CoordinatedTurn<double>>;
  if (py::isinstance<Ekf>(prototype))
    return bank_of(prototype.cast<const Ekf&>(), points, max_missing_frames);
  if (py::isinstance<Ukf>(prototype))
    return bank_of(prototype.cast<const Ukf&>(), points, max_missing_frames);
  return nullptr;
}

}  // namespace parallax::python
