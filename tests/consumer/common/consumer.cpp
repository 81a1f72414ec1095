// A downstream user's program: triangulates a point with a verged rig and checks the result,
// through the umbrella header only. Exit code 0 only if the library gives the right answer.
#include <parallax/parallax.hpp>

#include <cstdio>

int main() {
  using parallax::Vec2;
  using parallax::Vec3;
  const auto rig = parallax::StereoRig<double>::verged(0.11, 0.5);
  const Vec3<double> p(0.02, -0.03, 0.6);
  parallax::Vec4<double> s;
  if (rig.project(p, s) != parallax::Status::ok) return 1;
  const auto t = parallax::triangulate(rig, Vec2<double>(s.head<2>()), Vec2<double>(s.tail<2>()));
  if (!t.valid || (t.point - p).norm() > 1e-12) return 2;
  const Eigen::Matrix<double, 4, 6> l = parallax::stereo_point_interaction(rig, p);
  if (!l.allFinite() || l.isZero()) return 3;
  std::printf("consumer ok: triangulated (%.3f, %.3f, %.3f) m\n", t.point.x(), t.point.y(),
              t.point.z());
  return 0;
}
