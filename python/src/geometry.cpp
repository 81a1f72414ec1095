/// @file
/// Python bindings of the geometry: the pinhole camera with its lens models, the stereo rig,
/// the point interaction matrices (thesis eq 2.21; eqs 2.47–2.50 for stereo) and
/// triangulation. Every function is the C++ one called with the same doubles, so the numbers
/// are the C++ numbers to the last bit.
#include <cmath>
#include <limits>

#include "docstrings.hpp"
#include "module.hpp"
#include "parallax/camera/pinhole.hpp"
#include "parallax/camera/stereo_rig.hpp"
#include "parallax/depth/triangulation.hpp"
#include "parallax/interaction/point.hpp"
#include "parallax/interaction/stereo.hpp"

namespace parallax::python {

namespace {

using Camera = PinholeCamera<double>;
using Rig = StereoRig<double>;

Eigen::Matrix4d matrix_of(const Pose<double>& p) { return p.matrix(); }

}  // namespace

void bind_geometry(py::module_& m) {
  py::class_<BrownConrady<double>>(m, "BrownConrady", PARALLAX_DOC(parallax__BrownConrady))
      .def(py::init([](double k1, double k2, double p1, double p2, double k3, double k4, double k5,
                       double k6, double s1, double s2, double s3, double s4, double tau_x,
                       double tau_y) {
             BrownConrady<double> d;
             d.k1 = k1, d.k2 = k2, d.p1 = p1, d.p2 = p2, d.k3 = k3, d.k4 = k4, d.k5 = k5;
             d.k6 = k6, d.s1 = s1, d.s2 = s2, d.s3 = s3, d.s4 = s4, d.tau_x = tau_x;
             d.tau_y = tau_y;
             return d;
           }),
           py::arg("k1") = 0.0, py::arg("k2") = 0.0, py::arg("p1") = 0.0, py::arg("p2") = 0.0,
           py::arg("k3") = 0.0, py::arg("k4") = 0.0, py::arg("k5") = 0.0, py::arg("k6") = 0.0,
           py::arg("s1") = 0.0, py::arg("s2") = 0.0, py::arg("s3") = 0.0, py::arg("s4") = 0.0,
           py::arg("tau_x") = 0.0, py::arg("tau_y") = 0.0)
      .def_readwrite("k1", &BrownConrady<double>::k1)
      .def_readwrite("k2", &BrownConrady<double>::k2)
      .def_readwrite("p1", &BrownConrady<double>::p1)
      .def_readwrite("p2", &BrownConrady<double>::p2)
      .def_readwrite("k3", &BrownConrady<double>::k3)
      .def_readwrite("k4", &BrownConrady<double>::k4)
      .def_readwrite("k5", &BrownConrady<double>::k5)
      .def_readwrite("k6", &BrownConrady<double>::k6)
      .def_readwrite("s1", &BrownConrady<double>::s1)
      .def_readwrite("s2", &BrownConrady<double>::s2)
      .def_readwrite("s3", &BrownConrady<double>::s3)
      .def_readwrite("s4", &BrownConrady<double>::s4)
      .def_readwrite("tau_x", &BrownConrady<double>::tau_x)
      .def_readwrite("tau_y", &BrownConrady<double>::tau_y);

  py::class_<Equidistant<double>>(m, "Equidistant", PARALLAX_DOC(parallax__Equidistant))
      .def(py::init([](double k1, double k2, double k3, double k4) {
             Equidistant<double> d;
             d.k1 = k1, d.k2 = k2, d.k3 = k3, d.k4 = k4;
             return d;
           }),
           py::arg("k1") = 0.0, py::arg("k2") = 0.0, py::arg("k3") = 0.0, py::arg("k4") = 0.0)
      .def_readwrite("k1", &Equidistant<double>::k1)
      .def_readwrite("k2", &Equidistant<double>::k2)
      .def_readwrite("k3", &Equidistant<double>::k3)
      .def_readwrite("k4", &Equidistant<double>::k4);

  py::class_<Projection<double>>(m, "Projection", PARALLAX_DOC(parallax__Projection))
      .def_readonly("uv", &Projection<double>::uv, PARALLAX_DOC(parallax__Projection__uv))
      .def_readonly("xy", &Projection<double>::xy, PARALLAX_DOC(parallax__Projection__xy))
      .def_readonly("status", &Projection<double>::status);

  py::class_<Camera>(m, "PinholeCamera",
                     doc_with(PARALLAX_DOC(parallax__PinholeCamera),
                              "the constructor validates (ValueError naming the parameter).")
                         .c_str())
      .def(py::init([](double fx, double fy, double cx, double cy, int width, int height,
                       std::optional<BrownConrady<double>> distortion,
                       std::optional<Equidistant<double>> fisheye) {
             Camera c;
             c.fx = fx, c.fy = fy, c.cx = cx, c.cy = cy, c.width = width, c.height = height;
             c.distortion = distortion;
             c.fisheye = fisheye;
             c.validate();
             return c;
           }),
           py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"), py::arg("width") = 0,
           py::arg("height") = 0, py::arg("distortion") = py::none(),
           py::arg("fisheye") = py::none())
      .def_readonly("fx", &Camera::fx, PARALLAX_DOC(parallax__PinholeCamera__fx))
      .def_readonly("fy", &Camera::fy, PARALLAX_DOC(parallax__PinholeCamera__fy))
      .def_readonly("cx", &Camera::cx, PARALLAX_DOC(parallax__PinholeCamera__cx))
      .def_readonly("cy", &Camera::cy, PARALLAX_DOC(parallax__PinholeCamera__cy))
      .def_readonly("width", &Camera::width, PARALLAX_DOC(parallax__PinholeCamera__width))
      .def_readonly("height", &Camera::height, PARALLAX_DOC(parallax__PinholeCamera__height))
      .def_readonly("distortion", &Camera::distortion,
                    PARALLAX_DOC(parallax__PinholeCamera__distortion))
      .def_readonly("fisheye", &Camera::fisheye, PARALLAX_DOC(parallax__PinholeCamera__fisheye))
      .def("project", &Camera::project, py::arg("p_camera"), py::arg("min_depth") = 1e-6,
           PARALLAX_DOC(parallax__PinholeCamera__project))
      .def(
          "to_normalized",
          [](const Camera& c, const Vec2<double>& uv) {
            Vec2<double> xy;
            const Status st = c.to_normalized(uv, xy);
            return py::make_tuple(xy, st);
          },
          py::arg("uv"),
          doc_with(PARALLAX_DOC(parallax__PinholeCamera__to_normalized), "returns (xy, Status).")
              .c_str())
      .def(
          "to_pixel", [](const Camera& c, const Vec2<double>& xy) { return c.to_pixel(xy); },
          py::arg("xy"), PARALLAX_DOC(parallax__PinholeCamera__to_pixel))
      .def_static("logitech_c270", &Camera::logitech_c270,
                  PARALLAX_DOC(parallax__PinholeCamera__logitech_c270));

  py::class_<Rig>(m, "StereoRig", PARALLAX_DOC(parallax__StereoRig))
      .def(py::init([](const Eigen::Matrix4d& left, const Eigen::Matrix4d& right) {
             return Rig::from_extrinsics(pose_of(left, "left_T_sensor"),
                                         pose_of(right, "right_T_sensor"));
           }),
           py::arg("left_T_sensor"), py::arg("right_T_sensor"))
      .def_static("parallel", &Rig::parallel, py::arg("baseline"),
                  PARALLAX_DOC(parallax__StereoRig__parallel))
      .def_static("verged", py::overload_cast<double, double>(&Rig::verged), py::arg("baseline"),
                  py::arg("theta"), PARALLAX_DOC(parallax__StereoRig__verged))
      .def_property_readonly("left_T_sensor",
                             [](const Rig& r) { return matrix_of(r.left_T_sensor); })
      .def_property_readonly("right_T_sensor",
                             [](const Rig& r) { return matrix_of(r.right_T_sensor); })
      .def("baseline", &Rig::baseline, PARALLAX_DOC(parallax__StereoRig__baseline))
      .def(
          "project",
          [](const Rig& r, const Vec3<double>& p, double min_depth) {
            Vec4<double> s;
            const Status st = r.project(p, s, min_depth);
            return py::make_tuple(s, st);
          },
          py::arg("p_sensor"), py::arg("min_depth") = 1e-6,
          doc_with(PARALLAX_DOC(parallax__StereoRig__project), "returns (s, Status).").c_str());

  m.def(
      "point_interaction",
      [](double x, double y, double z) {
        Eigen::Matrix<double, 2, 6> l;
        const Status st = point_interaction(x, y, z, l);
        return py::make_tuple(l, st);
      },
      py::arg("x"), py::arg("y"), py::arg("Z"),
      doc_with(PARALLAX_DOC(parallax__point_interaction), "returns (L, Status).").c_str());
  m.def(
      "stereo_point_interaction",
      [](const Rig& rig, const Vec3<double>& p) {
        Eigen::Matrix<double, 4, 6> l;
        const Status st = stereo_point_interaction(rig, p, l);
        return py::make_tuple(l, st);
      },
      py::arg("rig"), py::arg("p_sensor"),
      doc_with(PARALLAX_DOC(parallax__stereo_point_interaction), "returns (L, Status).").c_str());

  py::class_<Triangulation<double>>(m, "Triangulation", PARALLAX_DOC(parallax__Triangulation))
      .def_readonly("point", &Triangulation<double>::point)
      .def_readonly("valid", &Triangulation<double>::valid)
      .def_readonly("status", &Triangulation<double>::status,
                    PARALLAX_DOC(parallax__Triangulation__status))
      .def_readonly("residual", &Triangulation<double>::residual,
                    PARALLAX_DOC(parallax__Triangulation__residual));
  m.def(
      "triangulate",
      [](const Rig& rig, const Vec2<double>& xy_left, const Vec2<double>& xy_right,
         double min_depth, double max_residual) {
        return triangulate(rig, xy_left, xy_right, min_depth, max_residual);
      },
      py::arg("rig"), py::arg("xy_left"), py::arg("xy_right"), py::arg("min_depth") = 1e-6,
      py::arg("max_residual") = std::numeric_limits<double>::infinity(),
      PARALLAX_DOC(parallax__triangulate));
}

}  // namespace parallax::python
