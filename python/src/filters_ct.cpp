/// @file
/// Python bindings of the turning image-point filters: the extended and unscented Kalman
/// filters over the coordinated turn (`ExtendedKalmanFilterCT`, thesis eqs 3.21–3.29;
/// `UnscentedKalmanFilterCT`). Keywords beyond the model's are `FilterConfig`'s
/// (filters_common.hpp). The IMM is in filters_imm.cpp (build cost: one unit each).
#include "docstrings.hpp"
#include "filters_common.hpp"
#include "parallax/predict/ekf.hpp"
#include "parallax/predict/ukf.hpp"

namespace parallax::python {

void bind_turn_filters(py::module_& m) {
  using predict::CoordinatedTurn;
  using Ekf = predict::ExtendedKalmanFilter<CoordinatedTurn<double>>;
  using Ukf = predict::UnscentedKalmanFilter<CoordinatedTurn<double>>;
  const double ten_deg = 10 * 3.14159265358979323846 / 180;

  py::class_<Ekf> ekf(m, "ExtendedKalmanFilterCT",
                      doc_with(PARALLAX_DOC(parallax__predict__ExtendedKalmanFilter),
                               "over the coordinated turn (thesis eqs 3.21-3.29): linear and "
                               "angular acceleration sigmas [units/s^2, rad/s^2]. Keywords: "
                               "FilterConfig's.")
                          .c_str());
  ekf.def(py::init([](double linear, double angular, const py::kwargs& kw) {
            return Ekf(CoordinatedTurn<double>(linear, angular), filter_config(kw));
          }),
          py::arg("linear_acceleration") = 5.0, py::arg("angular_acceleration") = ten_deg);
  bind_filter_methods<Ekf>(ekf);

  py::class_<Ukf> ukf(m, "UnscentedKalmanFilterCT",
                      doc_with(PARALLAX_DOC(parallax__predict__UnscentedKalmanFilter),
                               "over the coordinated turn (sigma points: ukf_alpha, ukf_beta, "
                               "ukf_kappa). Keywords: FilterConfig's.")
                          .c_str());
  ukf.def(py::init([](double linear, double angular, const py::kwargs& kw) {
            return Ukf(CoordinatedTurn<double>(linear, angular), filter_config(kw));
          }),
          py::arg("linear_acceleration") = 5.0, py::arg("angular_acceleration") = ten_deg);
  bind_filter_methods<Ukf>(ukf);
}

}  // namespace parallax::python
