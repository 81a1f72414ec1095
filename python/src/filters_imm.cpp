/// @file
/// Python binding of the interacting multiple model filter of one image point over a quiet and
/// a manoeuvring constant-velocity model (`ImmFilterCV`). Keywords beyond the model's are
/// `FilterConfig`'s (filters_common.hpp).
#include "docstrings.hpp"
#include "filters_common.hpp"
#include "parallax/predict/imm.hpp"

namespace parallax::python {

void bind_imm_filter(py::module_& m) {
  using Imm = predict::ImmFilter<predict::ConstantVelocity<double>>;
  py::class_<Imm> imm(m, "ImmFilterCV",
                      doc_with(PARALLAX_DOC(parallax__predict__ImmFilter),
                               "a quiet and a manoeuvring constant-velocity model "
                               "(white-acceleration sigmas [units/s^2]) and the mean time in each "
                               "regime [s]. Keywords: FilterConfig's.")
                          .c_str());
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
  bind_filter_methods<Imm>(imm, kImmFilterDocs);
  imm.def("probability", &Imm::probability, py::arg("model"),
          PARALLAX_DOC(parallax__predict__ImmFilter__probability))
      .def(
          "model_state", [](const Imm& f, int j) { return Imm::State(f.model_state(j)); },
          py::arg("model"));
}

}  // namespace parallax::python
