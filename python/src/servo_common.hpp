/// @file
/// The servo bindings' template: one Python class per feature type and point count, with the
/// default policies (current L̂, no predictor, the proportional law, `pinv::Guarded`).
#pragma once

#include <array>
#include <initializer_list>
#include <string>
#include <vector>

#include "docstrings.hpp"
#include "module.hpp"
#include "parallax/servo/servo.hpp"

namespace parallax::python {

/// λ from a number (constant) or a 3-sequence (at zero error, at infinity, slope).
inline control::Gain gain_of(const py::handle& g) {
  if (py::isinstance<py::float_>(g) || py::isinstance<py::int_>(g))
    return control::Gain::constant(g.cast<double>());
  const auto v = g.cast<std::vector<double>>();
  if (v.size() != 3)
    throw py::value_error("parallax: gain must be a number or (at_zero, at_infinity, slope) [1/s]");
  return control::Gain::adaptive(v[0], v[1], v[2]);
}

/// Registers `ServoT` as `name`. `configure(config, kwargs)` sets the feature's own keys.
template <class ServoT, class Configure>
void bind_servo(py::module_& m, const char* name, const char* doc, Configure configure) {
  constexpr int kDim = ServoT::kDim;
  constexpr int kM = ServoT::kMeasurementDim;
  constexpr int kImagePoints = ServoT::kImagePoints;
  py::class_<ServoT>(m, name, doc)
      .def(py::init([configure](const py::object& desired, const py::object& gain,
                                double stale_timeout, py::object min_points, double max_feature,
                                double damping, double activation, const py::kwargs& rest) {
             typename ServoT::Config c;
             c.desired = vector_of<kDim>(desired, "desired");
             c.law.gain = gain_of(gain);
             c.stale_timeout = stale_timeout;
             if (!min_points.is_none()) c.min_points = min_points.cast<int>();
             c.max_feature = max_feature;
             c.pinv = pinv::Guarded(damping, activation);
             configure(c, rest);
             return ServoT(c);  // validates: std::invalid_argument → ValueError
           }),
           py::arg("desired"), py::arg("gain") = 0.5, py::arg("stale_timeout") = 0.25,
           py::arg("min_points") = py::none(), py::arg("max_feature") = 100.0,
           py::arg("damping") = 2.5e-3, py::arg("activation") = 5e-3)
      .def(
          "observe",
          [](ServoT& s, double t, const py::object& m, const py::object& valid) {
            const auto z = vector_of<kM>(m, "the measurement");
            std::array<bool, kImagePoints> mask;
            mask.fill(true);
            if (!valid.is_none()) {
              const auto v = valid.cast<std::vector<bool>>();
              if (static_cast<int>(v.size()) != kImagePoints)
                throw py::value_error("parallax: valid must have one flag per image point (" +
                                      std::to_string(kImagePoints) + ")");
              for (int i = 0; i < kImagePoints; ++i) mask[i] = v[i];
            }
            return s.observe(t, z, mask);
          },
          py::arg("t_capture"), py::arg("measurement"), py::arg("valid") = py::none(),
          doc_with(PARALLAX_DOC(parallax__servo__Servo__observe),
                   "measurement is the stacked normalized image points; valid has one flag "
                   "per image point (default: all).")
              .c_str())
      .def(
          "update",
          [](ServoT& s, double t) {
            Twist<double> v;
            const Status st = s.update(t, v);
            return py::make_tuple(st, v);
          },
          py::arg("t_now"),
          doc_with(PARALLAX_DOC(parallax__servo__Servo__update),
                   "returns (Status, twist (v, w) [m/s, rad/s]).")
              .c_str())
      .def(
          "set_desired",
          [](ServoT& s, const py::object& d) {
            return s.set_desired(vector_of<kDim>(d, "desired"));
          },
          py::arg("desired"), PARALLAX_DOC(parallax__servo__Servo__set_desired))
      .def_property_readonly(
          "state",
          [](const ServoT& s) {
            const auto& st = s.state();
            py::dict d;
            d["features"] = st.features;
            d["error"] = st.error;
            d["interaction"] = st.interaction;
            d["pseudo_inverse"] = st.pseudo_inverse;
            d["target_velocity"] = st.target_velocity;
            d["measurement"] = st.measurement;
            d["twist"] = st.twist;
            d["status"] = st.status;
            d["rank"] = st.pinv.rank;
            d["condition"] = st.pinv.condition;
            d["sigma_min"] = st.pinv.sigma_min;
            d["damping"] = st.pinv.damping;
            return d;
          },
          "What the last update computed (copies): s, e, L̂, L̂⁺, ṡ_target, measurement, twist, "
          "status, and the pseudo-inverse's rank, condition, σ_min bound and damping.")
      .def_property_readonly_static("points", [](const py::object&) { return ServoT::kPoints; })
      .def_property_readonly_static("dim", [](const py::object&) { return kDim; });
}

/// Rejects keyword arguments a servo did not use, naming them.
template <class Keys>
void refuse_unknown(const py::kwargs& rest, const Keys& known) {
  for (const auto& item : rest) {
    const std::string key = py::str(item.first);
    bool ok = false;
    for (const char* k : known) ok = ok || key == k;
    if (!ok) throw py::type_error("parallax: unknown servo argument '" + key + "'");
  }
}
inline void refuse_unknown(const py::kwargs& rest, std::initializer_list<const char*> known) {
  refuse_unknown<std::initializer_list<const char*>>(rest, known);
}

}  // namespace parallax::python
