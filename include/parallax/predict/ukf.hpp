/// @file
/// The unscented Kalman filter (beyond the thesis) over the same model types as the EKF.
#pragma once

#include "parallax/predict/ekf.hpp"

namespace parallax::predict {

/// Unscented Kalman filter: the motion is propagated through 2n + 1 sigma points (scaled
/// unscented transform, `FilterConfig::ukf_alpha/beta/kappa`; the defaults α = 1, β = 2, κ = 0
/// give non-negative weights, so the predicted covariance stays positive semi-definite), with
/// angles averaged through the model's wrapped `difference`. The measurement is the linear
/// image position, for which the unscented update equals the Kalman one, so the update is
/// the shared Joseph form.
template <class Model>
using UnscentedKalmanFilter = Filter<Model, Method::unscented>;

}  // namespace parallax::predict
