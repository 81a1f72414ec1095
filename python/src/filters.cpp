/// @file
/// Python bindings of the linear image-point filters (thesis §3.2–3.3): the Kalman filter
/// over constant velocity (`KalmanFilterCV`, eqs 3.10–3.15) and constant acceleration
/// (`KalmanFilterCA`), and recursive least squares over constant velocity
/// (`RecursiveLeastSquaresCV`, eqs 3.16–3.20). Keywords beyond the model's are
/// `FilterConfig`'s (filters_common.hpp).
#include "docstrings.hpp"
#include "filters_common.hpp"
#include "parallax/predict/kalman.hpp"
#include "parallax/predict/rls.hpp"

namespace parallax::python {

void bind_linear_filters(py::module_& m) {
  using predict::ConstantAcceleration;
  using predict::ConstantVelocity;
  using Cv = predict::KalmanFilter<ConstantVelocity<double>>;
  using Ca = predict::KalmanFilter<ConstantAcceleration<double>>;
  using Rls = predict::RecursiveLeastSquares<ConstantVelocity<double>>;

  py::class_<Cv> cv(m, "KalmanFilterCV",
                    doc_with(PARALLAX_DOC(parallax__predict__KalmanFilter),
                             "over constant velocity with white acceleration `acceleration` "
                             "[units/s^2] (thesis eqs 3.10-3.15; erratum 11: the full discrete "
                             "Q). Keywords: FilterConfig's.")
                        .c_str());
  cv.def(py::init([](double acceleration, const py::kwargs& kw) {
           return Cv(ConstantVelocity<double>(acceleration), filter_config(kw));
         }),
         py::arg("acceleration") = 0.1);
  bind_filter_methods<Cv>(cv);

  py::class_<Ca> ca(m, "KalmanFilterCA",
                    doc_with(PARALLAX_DOC(parallax__predict__KalmanFilter),
                             "over constant acceleration with white jerk `jerk` [units/s^3]. "
                             "Keywords: FilterConfig's.")
                        .c_str());
  ca.def(py::init([](double jerk, const py::kwargs& kw) {
           return Ca(ConstantAcceleration<double>(jerk), filter_config(kw));
         }),
         py::arg("jerk") = 1.0);
  bind_filter_methods<Ca>(ca);

  py::class_<Rls> rls(m, "RecursiveLeastSquaresCV",
                      doc_with(PARALLAX_DOC(parallax__predict__RecursiveLeastSquares),
                               "over constant velocity, forgetting factor `forgetting` in (0, 1] "
                               "(1: the thesis's). Keywords: FilterConfig's.")
                          .c_str());
  rls.def(py::init([](double forgetting, py::kwargs kw) {
            kw["forgetting"] = forgetting;
            return Rls(ConstantVelocity<double>(1.0), filter_config(kw));
          }),
          py::arg("forgetting") = 1.0);
  bind_filter_methods<Rls>(rls);
}

}  // namespace parallax::python
