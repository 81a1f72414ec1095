/// @file
/// Python bindings of robots from URDF (parallax/robot/urdf.hpp, on urdfdom): `load_urdf`
/// and `UrdfChain`. Built only where the module is built with the `urdf` component; a load
/// that fails raises `parallax.UrdfError` (a RuntimeError) with the C++ message, which names
/// the file and the joint or link.
#include "parallax/robot/urdf.hpp"

#include <string>

#include "docstrings.hpp"
#include "module.hpp"

namespace parallax::python {

namespace {

using robot::UrdfChain;
using robot::UrdfJoint;

Eigen::VectorXd joints_of(const UrdfChain& c, const py::handle& h) {
  const py::array_t<double, py::array::forcecast> a =
      py::array_t<double, py::array::forcecast>::ensure(h);
  if (!a || a.ndim() != 1 || a.shape(0) != c.joints())
    throw py::value_error("parallax: q must be a 1-D array of " + std::to_string(c.joints()) +
                          " numbers (the chain's moving joints)");
  Eigen::VectorXd q(c.joints());
  for (int i = 0; i < c.joints(); ++i) q(i) = a.at(i);
  return q;
}

/// A Jacobian of `c` at q with `check`'s status: zero unless ok.
template <UrdfChain::Jacobian (UrdfChain::*Jacobian)(const Eigen::VectorXd&) const noexcept>
py::tuple jacobian_with_status(const UrdfChain& c, const py::handle& q) {
  const Eigen::VectorXd v = joints_of(c, q);
  const Status st = c.check(v);
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(6, c.joints());
  if (st == Status::ok) j = (c.*Jacobian)(v);
  return py::make_tuple(j, st);
}

const char* type_name(UrdfJoint::Type t) {
  switch (t) {
    case UrdfJoint::Type::revolute:
      return "revolute";
    case UrdfJoint::Type::continuous:
      return "continuous";
    case UrdfJoint::Type::prismatic:
      return "prismatic";
  }
  return "?";
}

}  // namespace

void bind_urdf(py::module_& m) {
  py::register_exception<robot::UrdfError>(m, "UrdfError", PyExc_RuntimeError);

  py::class_<UrdfJoint>(m, "UrdfJoint", "One moving joint of a URDF chain.")
      .def_readonly("name", &UrdfJoint::name)
      .def_property_readonly("type", [](const UrdfJoint& j) { return type_name(j.type); })
      .def_property_readonly(
          "origin", [](const UrdfJoint& j) { return Eigen::Matrix4d(j.origin.matrix()); },
          "from the previous moving joint's frame at q = 0, 4 x 4")
      .def_readonly("axis", &UrdfJoint::axis)
      .def_readonly("lower", &UrdfJoint::lower)
      .def_readonly("upper", &UrdfJoint::upper)
      .def_readonly("max_velocity", &UrdfJoint::max_velocity);

  py::class_<UrdfChain>(m, "UrdfChain", PARALLAX_DOC(parallax__robot__UrdfChain))
      .def_property_readonly("joints", &UrdfChain::joints, "the number of moving joints")
      .def_property_readonly("joint_list",
                             [](const UrdfChain& c) {
                               py::list l;
                               for (int i = 0; i < c.joints(); ++i) l.append(c.joint(i));
                               return l;
                             })
      .def_property_readonly(
          "tip_offset", [](const UrdfChain& c) { return Eigen::Matrix4d(c.tip_offset().matrix()); })
      .def(
          "forward",
          [](const UrdfChain& c, const py::handle& q) {
            Pose<double> p;
            const Status st = c.forward(joints_of(c, q), p);
            return py::make_tuple(Eigen::Matrix4d(p.matrix()), st);
          },
          py::arg("q"),
          doc_with(PARALLAX_DOC(parallax__robot__UrdfChain__forward),
                   "returns (pose 4 x 4, Status).")
              .c_str())
      .def("jacobian_base", jacobian_with_status<&UrdfChain::jacobian_base>, py::arg("q"),
           doc_with(PARALLAX_DOC(parallax__robot__UrdfChain__jacobian_base), "returns (J, Status).")
               .c_str())
      .def("jacobian_tip", jacobian_with_status<&UrdfChain::jacobian_tip>, py::arg("q"),
           doc_with(PARALLAX_DOC(parallax__robot__UrdfChain__jacobian_tip), "returns (J, Status).")
               .c_str());

  m.def("load_urdf", &robot::load_urdf, py::arg("path"), py::arg("base_link"), py::arg("tip_link"),
        PARALLAX_DOC(parallax__robot__load_urdf));
  m.attr("has_urdf") = true;
}

}  // namespace parallax::python
