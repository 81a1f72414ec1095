// A downstream user's program: triangulates a point with a verged rig and checks the result,
// through the umbrella header only. Exit code 0 only if the library gives the right answer.
#include <cstdio>
#include <cstring>
#include <parallax/parallax.hpp>

#define PARALLAX_CONSUMER_STR2(x) #x
#define PARALLAX_CONSUMER_STR(x) PARALLAX_CONSUMER_STR2(x)

int main() {
  // Version macros: the string, the three numbers and the build system must agree.
  const char* from_parts = PARALLAX_CONSUMER_STR(PARALLAX_VERSION_MAJOR) "." PARALLAX_CONSUMER_STR(
      PARALLAX_VERSION_MINOR) "." PARALLAX_CONSUMER_STR(PARALLAX_VERSION_PATCH);
  if (std::strcmp(PARALLAX_VERSION_STRING, from_parts) != 0 ||
      std::strcmp(PARALLAX_VERSION_STRING, EXPECTED_VERSION) != 0) {
    std::printf("version mismatch: macros %s / %s, build %s\n", PARALLAX_VERSION_STRING, from_parts,
                EXPECTED_VERSION);
    return 4;
  }
  static_assert(PARALLAX_VERSION == PARALLAX_VERSION_MAJOR * 10000 + PARALLAX_VERSION_MINOR * 100 +
                                        PARALLAX_VERSION_PATCH,
                "PARALLAX_VERSION");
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
  std::printf("consumer ok (parallax %s): triangulated (%.3f, %.3f, %.3f) m\n",
              PARALLAX_VERSION_STRING, t.point.x(), t.point.y(), t.point.z());
  return 0;
}
