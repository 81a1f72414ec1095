/// @file
/// `FeatureBank`: N image-point filters of one type on a shared clock (bank_common.hpp), from
/// Python. Image points are (2, N) arrays, one point per column, as predict::FeatureBank's.
#include <string>

#include "bank_common.hpp"
#include "docstrings.hpp"

namespace parallax::python {
namespace {

BankPoints points_of(const AnyBank& b, const py::handle& h, const char* what) {
  BankPoints z;
  try {
    z = h.cast<Eigen::MatrixXd>();
  } catch (const py::cast_error&) {
    throw py::type_error(std::string("parallax: ") + what + " must be a (2, N) array of numbers");
  }
  if (z.rows() != 2 || z.cols() != b.points())
    throw py::value_error(std::string("parallax: ") + what + " must be (2, " +
                          std::to_string(b.points()) + "), not (" + std::to_string(z.rows()) +
                          ", " + std::to_string(z.cols()) + ")");
  return z;
}

BankPoints ego_of(const AnyBank& b, const py::handle& h) {
  return h.is_none() ? BankPoints(BankPoints::Zero(2, b.points())) : points_of(b, h, "ego");
}

BankMask mask_of(const AnyBank& b, const py::handle& h) {
  BankMask m;
  m.fill(true);
  if (h.is_none()) return m;
  const auto v = h.cast<std::vector<bool>>();
  if (static_cast<int>(v.size()) != b.points())
    throw py::value_error("parallax: valid must have one flag per point (" +
                          std::to_string(b.points()) + ")");
  for (int i = 0; i < b.points(); ++i) m[i] = v[i];
  return m;
}

int index_of(const AnyBank& b, int i) {
  if (i < 0 || i >= b.points())
    throw py::index_error("parallax: point " + std::to_string(i) + " of a bank of " +
                          std::to_string(b.points()));
  return i;
}

}  // namespace

void bind_feature_bank(py::module_& m) {
  py::class_<AnyBank>(
      m, "FeatureBank",
      doc_with(PARALLAX_DOC(parallax__predict__FeatureBank),
               "N = 1 ... 8 points of any of the six filter classes, made from a filter object "
               "as the prototype (its model and FilterConfig, not its state). Image points are "
               "(2, N) arrays, one point per column.")
          .c_str())
      .def(py::init([](const py::handle& filter, int points, int max_missing_frames) {
             if (points < 1 || points > kMaxBankPoints)
               throw py::value_error("parallax: a FeatureBank has 1 to 8 points, not " +
                                     std::to_string(points));
             std::unique_ptr<AnyBank> b = linear_filter_bank(filter, points, max_missing_frames);
             if (!b) b = turn_filter_bank(filter, points, max_missing_frames);
             if (!b) b = imm_filter_bank(filter, points, max_missing_frames);
             if (!b)
               throw py::type_error(
                   "parallax: a FeatureBank's filter must be an image-point filter "
                   "(KalmanFilterCV, KalmanFilterCA, RecursiveLeastSquaresCV, "
                   "ExtendedKalmanFilterCT, UnscentedKalmanFilterCT or ImmFilterCV), not " +
                   py::str(py::type::of(filter).attr("__name__")).cast<std::string>());
             return b;
           }),
           py::arg("filter"), py::arg("points"), py::arg("max_missing_frames") = 15)
      .def_property_readonly("points", &AnyBank::points)
      .def(
          "reset",
          [](AnyBank& b, double t, const py::handle& z0, const py::handle& valid) {
            return b.reset(t, points_of(b, z0, "z0"), mask_of(b, valid));
          },
          py::arg("t"), py::arg("z0"), py::arg("valid") = py::none(),
          PARALLAX_DOC(parallax__predict__FeatureBank__reset))
      .def(
          "observe",
          [](AnyBank& b, double t, const py::handle& z, const py::handle& valid,
             const py::handle& ego) {
            return b.observe(t, points_of(b, z, "z"), mask_of(b, valid), ego_of(b, ego));
          },
          py::arg("t"), py::arg("z"), py::arg("valid") = py::none(), py::arg("ego") = py::none(),
          PARALLAX_DOC(parallax__predict__FeatureBank__observe))
      .def(
          "positions_at",
          [](const AnyBank& b, double t, const py::handle& ego) {
            return b.positions_at(t, ego_of(b, ego));
          },
          py::arg("t"), py::arg("ego") = py::none(),
          PARALLAX_DOC(parallax__predict__FeatureBank__positions_at))
      .def_property_readonly("velocities", &AnyBank::velocities,
                             PARALLAX_DOC(parallax__predict__FeatureBank__velocities))
      .def_property_readonly("time", &AnyBank::time,
                             PARALLAX_DOC(parallax__predict__FeatureBank__time))
      .def_property_readonly("tracked_count", &AnyBank::tracked_count,
                             PARALLAX_DOC(parallax__predict__FeatureBank__tracked_count))
      .def(
          "frames_missing",
          [](const AnyBank& b, int i) { return b.frames_missing(index_of(b, i)); }, py::arg("i"),
          PARALLAX_DOC(parallax__predict__FeatureBank__frames_missing))
      .def(
          "missing", [](const AnyBank& b, int i) { return b.missing(index_of(b, i)); },
          py::arg("i"), PARALLAX_DOC(parallax__predict__FeatureBank__missing))
      .def(
          "lost", [](const AnyBank& b, int i) { return b.lost(index_of(b, i)); }, py::arg("i"),
          PARALLAX_DOC(parallax__predict__FeatureBank__lost))
      .def(
          "point_status", [](const AnyBank& b, int i) { return b.point_status(index_of(b, i)); },
          py::arg("i"), PARALLAX_DOC(parallax__predict__FeatureBank__point_status))
      .def(
          "filter", [](const AnyBank& b, int i) { return b.filter(index_of(b, i)); }, py::arg("i"),
          "a copy of point i's filter");
}

}  // namespace parallax::python
