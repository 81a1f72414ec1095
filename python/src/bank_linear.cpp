/// @file
/// The feature banks of the linear filters: KalmanFilterCV, KalmanFilterCA and
/// RecursiveLeastSquaresCV, for 1 … 8 points (bank_common.hpp).
#include "bank_common.hpp"
#include "parallax/predict/kalman.hpp"
#include "parallax/predict/rls.hpp"

namespace parallax::python {

std::unique_ptr<AnyBank> linear_filter_bank(const py::handle& prototype, int points,
                                            int max_missing_frames) {
  using predict::ConstantAcceleration;
  using predict::ConstantVelocity;
  using Cv = predict::KalmanFilter<ConstantVelocity<double>>;
  using Ca = predict::KalmanFilter<ConstantAcceleration<double>>;
  using Rls = predict::RecursiveLeastSquares<ConstantVelocity<double>>;
  if (py::isinstance<Cv>(prototype))
    return bank_of(prototype.cast<const Cv&>(), points, max_missing_frames);
  if (py::isinstance<Ca>(prototype))
    return bank_of(prototype.cast<const Ca&>(), points, max_missing_frames);
  if (py::isinstance<Rls>(prototype))
    return bank_of(prototype.cast<const Rls&>(), points, max_missing_frames);
  return nullptr;
}

}  // namespace parallax::python
