/// @file
/// Python bindings of the limits between the law and the robot: `TwistLimits`
/// (parallax/control/limits.hpp: saturation by norm and per axis keeping the direction,
/// acceleration limits) and `JointLimits6` / `JointLimits7` (parallax/robot/joint_limits.hpp:
/// speed, acceleration and braking toward the position limits). The constructors validate
/// (ValueError with the C++ message); the real-time calls return (value, Status) and never
/// raise on numbers.
#include "parallax/control/limits.hpp"

#include <limits>
#include <string>

#include "docstrings.hpp"
#include "module.hpp"
#include "parallax/robot/joint_limits.hpp"

namespace parallax::python {

namespace {

template <int N>
void bind_joint_limits(py::module_& m, const char* name) {
  using L = robot::JointLimits<double, N>;
  py::class_<L>(m, name,
                doc_with(PARALLAX_DOC(parallax__robot__JointLimits),
                         (std::to_string(N) + " joints [rad, rad/s, rad/s^2].").c_str())
                    .c_str())
      .def(py::init([](const py::handle& lower, const py::handle& upper,
                       const py::handle& max_velocity, const py::handle& max_acceleration) {
             L l;
             l.lower = vector_of<N>(lower, "lower");
             l.upper = vector_of<N>(upper, "upper");
             l.max_velocity = vector_of<N>(max_velocity, "max_velocity");
             l.max_acceleration = vector_of<N>(max_acceleration, "max_acceleration");
             l.validate();
             return l;
           }),
           py::arg("lower"), py::arg("upper"), py::arg("max_velocity"), py::arg("max_acceleration"))
      .def_readonly("lower", &L::lower, PARALLAX_DOC(parallax__robot__JointLimits__lower))
      .def_readonly("upper", &L::upper, PARALLAX_DOC(parallax__robot__JointLimits__upper))
      .def_readonly("max_velocity", &L::max_velocity,
                    PARALLAX_DOC(parallax__robot__JointLimits__max_velocity))
      .def_readonly("max_acceleration", &L::max_acceleration,
                    PARALLAX_DOC(parallax__robot__JointLimits__max_acceleration))
      .def(
          "within", [](const L& l, const py::handle& q) { return l.within(vector_of<N>(q, "q")); },
          py::arg("q"))
      .def(
          "limit",
          [](const L& l, const py::handle& q, const py::handle& qdot, const py::handle& previous,
             double dt) {
            typename L::Joints out;
            const Status st = l.limit(vector_of<N>(q, "q"), vector_of<N>(qdot, "qdot"),
                                      vector_of<N>(previous, "previous"), dt, out);
            return py::make_tuple(out, st);
          },
          py::arg("q"), py::arg("qdot"), py::arg("previous"), py::arg("dt"),
          doc_with(PARALLAX_DOC(parallax__robot__JointLimits__limit), "returns (qdot_out, Status).")
              .c_str());
}

}  // namespace

void bind_limits(py::module_& m) {
  using T = control::TwistLimits<double>;
  const double inf = std::numeric_limits<double>::infinity();
  py::class_<T>(m, "TwistLimits", PARALLAX_DOC(parallax__control__TwistLimits))
      .def(py::init([](double max_linear, double max_angular, py::object max_axis,
                       double max_linear_acceleration, double max_angular_acceleration) {
             T t;
             t.max_linear = max_linear;
             t.max_angular = max_angular;
             if (!max_axis.is_none()) t.max_axis = vector_of<6>(max_axis, "max_axis");
             t.max_linear_acceleration = max_linear_acceleration;
             t.max_angular_acceleration = max_angular_acceleration;
             t.validate();
             return t;
           }),
           py::arg("max_linear") = 0.25, py::arg("max_angular") = 1.0,
           py::arg("max_axis") = py::none(), py::arg("max_linear_acceleration") = inf,
           py::arg("max_angular_acceleration") = inf)
      .def_readonly("max_linear", &T::max_linear,
                    PARALLAX_DOC(parallax__control__TwistLimits__max_linear))
      .def_readonly("max_angular", &T::max_angular,
                    PARALLAX_DOC(parallax__control__TwistLimits__max_angular))
      .def_readonly("max_axis", &T::max_axis,
                    PARALLAX_DOC(parallax__control__TwistLimits__max_axis))
      .def_readonly("max_linear_acceleration", &T::max_linear_acceleration,
                    PARALLAX_DOC(parallax__control__TwistLimits__max_linear_acceleration))
      .def_readonly("max_angular_acceleration", &T::max_angular_acceleration,
                    PARALLAX_DOC(parallax__control__TwistLimits__max_angular_acceleration))
      .def(
          "saturate",
          [](const T& t, const py::handle& v) {
            Twist<double> w = vector_of<6>(v, "twist");
            const Status st = t.saturate(w);
            return py::make_tuple(w, st);
          },
          py::arg("twist"),
          doc_with(PARALLAX_DOC(parallax__control__TwistLimits__saturate),
                   "returns (twist_out, Status).")
              .c_str())
      .def(
          "limit",
          [](const T& t, const py::handle& v, const py::handle& previous, double dt) {
            Twist<double> w = vector_of<6>(v, "twist");
            const Status st = t.limit(w, vector_of<6>(previous, "previous"), dt);
            return py::make_tuple(w, st);
          },
          py::arg("twist"), py::arg("previous"), py::arg("dt"),
          doc_with(PARALLAX_DOC(parallax__control__TwistLimits__limit),
                   "returns (twist_out, Status).")
              .c_str());
  bind_joint_limits<6>(m, "JointLimits6");
  bind_joint_limits<7>(m, "JointLimits7");
}

}  // namespace parallax::python
