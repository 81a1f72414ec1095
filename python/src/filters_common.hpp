/// @file
/// What the filter units of the `parallax` Python module share: `FilterConfig` from keyword
/// arguments and the binding of one image-point filter class (parallax/predict/filter.hpp:
/// reset, predict, update, the estimates and the health counters). Every call is the C++
/// call on the same doubles.
#pragma once

#include <string>

#include "docstrings.hpp"
#include "module.hpp"
#include "parallax/predict/filter.hpp"

namespace parallax::python {

/// The FilterConfig keywords, each as the C++ field; TypeError naming an unknown one. The
/// caller validates (ValueError with the C++ message).
inline predict::FilterConfig<double> filter_config(const py::kwargs& kw) {
  predict::FilterConfig<double> c;
  for (const auto& item : kw) {
    const std::string k = py::cast<std::string>(item.first);
    const py::handle v = item.second;
    if (k == "measurement_sigma")
      c.measurement_sigma = v.cast<double>();
    else if (k == "initial_variance")
      c.initial_variance = v.cast<double>();
    else if (k == "gate")
      c.gate = v.cast<double>();
    else if (k == "max_consecutive_outliers")
      c.max_consecutive_outliers = v.cast<int>();
    else if (k == "divergence_low")
      c.divergence_low = v.cast<double>();
    else if (k == "divergence_high")
      c.divergence_high = v.cast<double>();
    else if (k == "divergence_steps")
      c.divergence_steps = v.cast<int>();
    else if (k == "forgetting")
      c.forgetting = v.cast<double>();
    else if (k == "max_dt")
      c.max_dt = v.cast<double>();
    else if (k == "min_dt")
      c.min_dt = v.cast<double>();
    else if (k == "max_variance")
      c.max_variance = v.cast<double>();
    else if (k == "ukf_alpha")
      c.ukf_alpha = v.cast<double>();
    else if (k == "ukf_beta")
      c.ukf_beta = v.cast<double>();
    else if (k == "ukf_kappa")
      c.ukf_kappa = v.cast<double>();
    else
      throw py::type_error("parallax: unknown filter keyword '" + k + "'");
  }
  c.validate();
  return c;
}

/// The docstrings of the shared methods: GaussianFilter's or ImmFilter's comments.
struct FilterDocs {
  const char *reset, *predict, *update, *position, *velocity, *position_ahead, *diverged,
      *initializing;
};
inline constexpr FilterDocs kGaussianFilterDocs{
    PARALLAX_DOC(parallax__predict__GaussianFilter__reset),
    PARALLAX_DOC(parallax__predict__GaussianFilter__predict),
    PARALLAX_DOC(parallax__predict__GaussianFilter__update),
    PARALLAX_DOC(parallax__predict__GaussianFilter__position),
    PARALLAX_DOC(parallax__predict__GaussianFilter__velocity),
    PARALLAX_DOC(parallax__predict__GaussianFilter__position_ahead),
    PARALLAX_DOC(parallax__predict__GaussianFilter__diverged),
    PARALLAX_DOC(parallax__predict__GaussianFilter__initializing)};
inline constexpr FilterDocs kImmFilterDocs{
    PARALLAX_DOC(parallax__predict__ImmFilter__reset),
    PARALLAX_DOC(parallax__predict__ImmFilter__predict),
    PARALLAX_DOC(parallax__predict__ImmFilter__update),
    PARALLAX_DOC(parallax__predict__ImmFilter__position),
    PARALLAX_DOC(parallax__predict__ImmFilter__velocity),
    PARALLAX_DOC(parallax__predict__ImmFilter__position_ahead),
    PARALLAX_DOC(parallax__predict__ImmFilter__diverged),
    PARALLAX_DOC(parallax__predict__ImmFilter__initializing)};

/// The methods every image-point filter `F` has (GaussianFilter and ImmFilter alike), with
/// the docstrings `docs`.
template <class F, class Class>
Class& bind_filter_methods(Class& c, const FilterDocs& docs = kGaussianFilterDocs) {
  using V2 = Vec2<double>;
  c.def(
       "reset", [](F& f, const py::handle& z) { return f.reset(vector_of<2>(z, "z")); },
       py::arg("z"), docs.reset)
      .def(
          "predict",
          [](F& f, double dt, const py::handle& ego) {
            return f.predict(dt, ego.is_none() ? V2(V2::Zero()) : V2(vector_of<2>(ego, "ego")));
          },
          py::arg("dt"), py::arg("ego") = py::none(), docs.predict)
      .def(
          "update", [](F& f, const py::handle& z) { return f.update(vector_of<2>(z, "z")); },
          py::arg("z"), docs.update)
      // Lambdas, not member pointers: the members are the filters' bases'.
      .def_property_readonly(
          "position", [](const F& f) { return V2(f.position()); }, docs.position)
      .def_property_readonly(
          "velocity", [](const F& f) { return V2(f.velocity()); }, docs.velocity)
      .def(
          "position_ahead",
          [](const F& f, double tau, const py::handle& ego) {
            return f.position_ahead(tau,
                                    ego.is_none() ? V2(V2::Zero()) : V2(vector_of<2>(ego, "ego")));
          },
          py::arg("tau"), py::arg("ego") = py::none(), docs.position_ahead)
      .def_property_readonly("state", [](const F& f) { return typename F::State(f.state()); })
      .def_property_readonly("covariance",
                             [](const F& f) { return typename F::Covariance(f.covariance()); })
      .def_property_readonly(
          "nis", [](const F& f) { return f.nis(); },
          "the last update's normalized innovation squared")
      .def_property_readonly("reinitializations", [](const F& f) { return f.reinitializations(); })
      .def_property_readonly(
          "diverged", [](const F& f) { return f.diverged(); }, docs.diverged)
      .def_property_readonly(
          "initializing", [](const F& f) { return f.initializing(); }, docs.initializing);
  return c;
}

}  // namespace parallax::python
