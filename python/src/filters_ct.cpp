/// @file
/// Python bindings of the turning and multiple-model image-point filters: the extended and
/// unscented Kalman filters over the coordinated turn (`ExtendedKalmanFilterCT`, thesis eqs
/// 3.21–3.29; `UnscentedKalmanFilterCT`), and the interacting multiple model filter over a
/// quiet and a manoeuvring constant-velocity model (`ImmFilterCV`). Keywords beyond the
/// model's are `FilterConfig`'s (filters_common.hpp).
#include "filters_common.hpp"
#include "parallax/predict/ekf.hpp"
#include "parallax/predict/imm.hpp"
#include "parallax/predict/ukf.hpp"

namespace parallax::python {

void bind_turn_filters(py::module_& m) {
  using predict::CoordinatedTurn;
  using Ekf = predict::ExtendedKalmanFilter<CoordinatedTurn<double>>;
  using Ukf = predict::UnscentedKalmanFilter<CoordinatedTurn<double>>;
  using Imm = predict::ImmFilter<predict::ConstantVelocity<double>>;
  const double ten_deg = 10 * 3.14159265358979323846 / 180;

  py::class_<Ekf> ekf(m, "ExtendedKalmanFilterCT",
                      "Extended Kalman filter of one image point over the coordinated turn "
                      "(thesis eqs 3.21-3.29): linear and angular acceleration sigmas [units/s^2, "
                      "rad/s^2]. Keywords: FilterConfig's.");
  ekf.def(py::init([](double linear, double angular, const py::kwargs& kw) {
            return Ekf(CoordinatedTurn<double>(linear, angular), filter_config(kw));
          }),
          py::arg("linear_acceleration") = 5.0, py::arg("angular_acceleration") = ten_deg);
  bind_filter_methods<Ekf>(ekf);

  py::class_<Ukf> ukf(m, "UnscentedKalmanFilterCT",
                      "Unscented Kalman filter of one image point over the coordinated turn "
                      "(sigma points: ukf_alpha, ukf_beta, ukf_kappa). Keywords: FilterConfig's.");
  ukf.def(py::init([](double linear, double angular, const py::kwargs& kw) {
            return Ukf(CoordinatedTurn<double>(linear, angular), filter_config(kw));
          }),
          py::arg("linear_acceleration") = 5.0, py::arg("angular_acceleration") = ten_deg);
  bind_filter_methods<Ukf>(ukf);

  py::class_<Imm> imm(m, "ImmFilterCV",
                      "Interacting multiple model filter of one image point: a quiet and a "
                      "manoeuvring constant-velocity model (white-acceleration sigmas "
                      "[units/s^2]) and the mean time in each regime [s]. Keywords: "
                      "FilterConfig's.");
  imm.def(py::init([](double quiet, double manoeuvre, double quiet_sojourn,
                      double manoeuvre_sojourn, double manoeuvre_prior, const py::kwargs& kw) {
            predict::ModelPair<predict::ConstantVelocity<double>> pair =
                predict::manoeuvring_pair(quiet, manoeuvre);
            pair.first_sojourn = quiet_sojourn;
            pair.second_sojourn = manoeuvre_sojourn;
            pair.second_prior = manoeuvre_prior;
            return Imm(pair, filter_config(kw));
          }),
          py::arg("quiet"), py::arg("manoeuvre"), py::arg("quiet_sojourn") = 2.0,
          py::arg("manoeuvre_sojourn") = 0.3, py::arg("manoeuvre_prior") = 0.1);
  bind_filter_methods<Imm>(imm);
  imm.def("probability", &Imm::probability, py::arg("model"),
          "The probability of model 0 (quiet) or 1 (manoeuvring); they sum to 1.")
      .def(
          "model_state", [](const Imm& f, int j) { return Imm::State(f.model_state(j)); },
          py::arg("model"));
}

}  // namespace parallax::python
