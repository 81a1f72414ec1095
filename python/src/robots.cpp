/// @file
/// Python bindings of the robots: `SerialChain6` / `SerialChain7` (standard DH,
/// parallax/robot/serial_chain.hpp), the DENSO VP-6242 and PUMA 260 presets, and the thesis's
/// hand–eye pose. Every kinematic call returns (array, Status) as the C++ overloads with a
/// status do: a NaN joint gives non_finite_input, a joint outside its limits
/// invalid_argument, and the identity pose or a zero Jacobian with them.
#include <array>
#include <string>

#include "docstrings.hpp"
#include "module.hpp"
#include "parallax/robot/denso_vp6242.hpp"
#include "parallax/robot/joint_space.hpp"
#include "parallax/robot/puma_260.hpp"
#include "parallax/robot/serial_chain.hpp"

namespace parallax::python {

namespace {

template <int N>
using Chain = robot::SerialChain<double, N>;

/// An N × 4 array of DH rows (offset, d, a, alpha) [rad, m, m, rad].
template <int N>
std::array<robot::DhRow<double>, N> dh_of(const py::handle& h) {
  const py::array_t<double, py::array::forcecast> a =
      py::array_t<double, py::array::forcecast>::ensure(h);
  if (!a || a.ndim() != 2 || a.shape(0) != N || a.shape(1) != 4)
    throw py::value_error("parallax: dh must be a " + std::to_string(N) +
                          " x 4 array of rows (offset, d, a, alpha)");
  std::array<robot::DhRow<double>, N> dh;
  for (int i = 0; i < N; ++i) dh[i] = {a.at(i, 0), a.at(i, 1), a.at(i, 2), a.at(i, 3)};
  return dh;
}

/// The status overload of a Jacobian of `c` at q, as (J, Status).
template <int N, Status (Chain<N>::*Jacobian)(const typename Chain<N>::Joints&,
                                              typename Chain<N>::Jacobian&) const noexcept>
py::tuple jacobian_with_status(const Chain<N>& c, const py::handle& q) {
  typename Chain<N>::Jacobian j;
  const Status st = (c.*Jacobian)(vector_of<N>(q, "q"), j);
  return py::make_tuple(j, st);
}

template <int N>
void bind_chain(py::module_& m, const char* name) {
  using C = Chain<N>;
  py::class_<C>(m, name,
                doc_with(PARALLAX_DOC(parallax__robot__SerialChain),
                         (std::to_string(N) + " joints; the constructor validates (ValueError "
                                              "naming the joint).")
                             .c_str())
                    .c_str())
      .def(py::init([](const py::handle& dh, const py::handle& lower, const py::handle& upper,
                       const py::handle& max_velocity) {
             return C(dh_of<N>(dh), vector_of<N>(lower, "lower"), vector_of<N>(upper, "upper"),
                      vector_of<N>(max_velocity, "max_velocity"));
           }),
           py::arg("dh"), py::arg("lower"), py::arg("upper"), py::arg("max_velocity"))
      .def_property_readonly_static("joints", [](const py::object&) { return N; })
      .def(
          "forward",
          [](const C& c, const py::handle& q) {
            Pose<double> p;
            const Status st = c.forward(vector_of<N>(q, "q"), p);
            return py::make_tuple(Eigen::Matrix4d(p.matrix()), st);
          },
          py::arg("q"),
          doc_with(PARALLAX_DOC(parallax__robot__SerialChain__forward),
                   "returns (pose 4 x 4, Status).")
              .c_str())
      .def("jacobian_base", jacobian_with_status<N, &C::jacobian_base>, py::arg("q"),
           doc_with(PARALLAX_DOC(parallax__robot__SerialChain__jacobian_base),
                    "returns (J 6 x N, Status).")
               .c_str())
      .def("jacobian_flange", jacobian_with_status<N, &C::jacobian_flange>, py::arg("q"),
           doc_with(PARALLAX_DOC(parallax__robot__SerialChain__jacobian_flange),
                    "returns (J 6 x N, Status).")
               .c_str())
      .def(
          "within_limits",
          [](const C& c, const py::handle& q) { return c.within_limits(vector_of<N>(q, "q")); },
          py::arg("q"), PARALLAX_DOC(parallax__robot__SerialChain__within_limits))
      .def_property_readonly("lower", &C::lower, "joint position limits [rad]")
      .def_property_readonly("upper", &C::upper, "joint position limits [rad]")
      .def_property_readonly("max_velocity", &C::max_velocity, "joint speed limits [rad/s]")
      .def_property_readonly(
          "dh",
          [](const C& c) {
            Eigen::Matrix<double, N, 4, Eigen::RowMajor> d;
            for (int i = 0; i < N; ++i)
              d.row(i) << c.dh()[i].offset, c.dh()[i].d, c.dh()[i].a, c.dh()[i].alpha;
            return d;
          },
          "N x 4 rows (offset, d, a, alpha)")
      .def("set_max_velocity", &C::set_max_velocity, py::arg("joint"), py::arg("velocity"),
           "Joint `joint`'s (0-based) speed limit [rad/s]; ValueError unless finite and > 0.");
  m.def(
      "twist_to_joints",
      [](const C& chain, const py::handle& q, const Eigen::Matrix4d& flange_T_sensor,
         const py::handle& twist, double damping, double activation) {
        const Pose<double> f = pose_of(flange_T_sensor, "flange_T_sensor");
        const pinv::DampedLeastSquares dls(damping, activation);
        typename C::Joints qdot;
        const Status st = robot::twist_to_joints(
            chain, vector_of<N>(q, "q"), f, Twist<double>(vector_of<6>(twist, "twist")), dls, qdot);
        return py::make_tuple(qdot, st);
      },
      py::arg("chain"), py::arg("q"), py::arg("flange_T_sensor"), py::arg("twist"),
      py::arg("damping") = 1e-2, py::arg("activation") = 2e-2,
      doc_with(PARALLAX_DOC(parallax__robot__twist_to_joints),
               "returns (qdot, Status); damping and activation are the damped least-squares "
               "inverse's (the defaults are the simulator's).")
          .c_str());
}

}  // namespace

void bind_robots(py::module_& m) {
  bind_chain<6>(m, "SerialChain6");
  bind_chain<7>(m, "SerialChain7");
  m.def("denso_vp6242", &robot::denso_vp6242<double>, PARALLAX_DOC(parallax__robot__denso_vp6242));
  m.def("puma_260", &robot::puma_260<double>, PARALLAX_DOC(parallax__robot__puma_260));
  m.def(
      "thesis_flange_T_sensor",
      []() { return Eigen::Matrix4d(robot::thesis_flange_T_sensor<double>().matrix()); },
      doc_with(PARALLAX_DOC(parallax__robot__thesis_flange_T_sensor), "a 4 x 4 array.").c_str());
}

}  // namespace parallax::python
