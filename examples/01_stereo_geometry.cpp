// 01 — stereo geometry: a 4-point target seen by a parallel rig (b = 8 cm) and a verged rig
// (b = 11 cm, θ = 30°), both with the thesis's simulation camera (1024 × 1024, f = 800 px).
// Prints the pixels, the triangulated against the true depths, the 16 × 6 stacked stereo
// interaction matrix with its condition number, and the mono 8 × 6 one for comparison.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <parallax/parallax.hpp>

namespace {

using S = double;
using parallax::Vec2;
using parallax::Vec3;

template <int R, int C>
void print_matrix(const char* title, const Eigen::Matrix<S, R, C>& m) {
  std::printf("%s\n", title);
  for (int r = 0; r < R; ++r) {
    std::printf("  ");
    for (int c = 0; c < C; ++c) std::printf("%9.4f ", m(r, c));
    std::printf("\n");
  }
}

template <int R, int C>
S condition(const Eigen::Matrix<S, R, C>& m) {
  Eigen::Matrix<S, C, R> p;
  return parallax::pinv::Svd().compute(m, p).condition;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1) {  // a teaching program: no options
    const bool help = std::strcmp(argv[1], "--help") == 0;
    std::fprintf(help ? stdout : stderr, "%s",
                 help ? "usage: parallax_geometry\nStereo geometry of the thesis's rigs: "
                        "projects a 10 cm square with a mono camera, a\nparallel and a verged "
                        "rig, triangulates it back, and prints each interaction\nmatrix with "
                        "its condition number.\n"
                      : "parallax_geometry takes no arguments (--help)\n");
    return help ? 0 : 2;
  }
  const auto cam = parallax::PinholeCamera<S>::thesis_simulation();
  // The target: a 10 cm square, 0.5 m ahead of the sensor, turned 20° about y and shifted.
  parallax::Points<S, 4> target;
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(20 * M_PI / 180, Vec3<S>::UnitY()).toRotationMatrix();
  const S h = 0.05;
  const Vec3<S> corners[4] = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
  for (int i = 0; i < 4; ++i) target.col(i) = turn * corners[i] + Vec3<S>(0.02, -0.01, 0.5);

  struct Named {
    const char* name;
    parallax::StereoRig<S> rig;
  };
  const Named rigs[] = {
      {"parallel, b = 8 cm", parallax::StereoRig<S>::parallel(0.08)},
      {"verged, b = 11 cm, theta = 30 deg", parallax::StereoRig<S>::verged(0.11, 30 * M_PI / 180)}};

  S stereo_condition[2] = {0, 0};
  int k = 0;
  for (const Named& n : rigs) {
    std::printf("=== %s ===\n", n.name);
    std::printf(
        "point   left pixel [px]        right pixel [px]       true Z [m]  triangulated Z [m]\n");
    for (int i = 0; i < 4; ++i) {
      const Vec3<S> p = target.col(i);
      const auto pl = cam.project(n.rig.left_T_sensor * p);
      const auto pr = cam.project(n.rig.right_T_sensor * p);
      const auto t =
          parallax::triangulate(n.rig, cam.to_normalized(pl.uv), cam.to_normalized(pr.uv));
      std::printf("%d      (%7.2f, %7.2f)     (%7.2f, %7.2f)     %.6f    %.6f%s\n", i + 1,
                  pl.uv.x(), pl.uv.y(), pr.uv.x(), pr.uv.y(), p.z(), t.point.z(),
                  t.valid ? "" : " (invalid)");
    }
    Eigen::Matrix<S, 16, 6> l;
    const parallax::Status st = parallax::stereo_point_interaction<S, 4>(n.rig, target, l);
    print_matrix("stacked stereo interaction matrix (16 x 6), columns vx vy vz wx wy wz of {S}:",
                 l);
    stereo_condition[k] = condition(l);
    std::printf("status %s, condition number %.2f\n\n", parallax::to_string(st),
                stereo_condition[k++]);
  }

  std::printf("=== mono camera at the sensor origin ===\n");
  parallax::MonoFeatures<S, 4> s;
  Eigen::Matrix<S, 4, 1> z_true, z_fixed = Eigen::Matrix<S, 4, 1>::Constant(1.0);
  for (int i = 0; i < 4; ++i) {
    s.segment<2>(2 * i) = target.col(i).head<2>() / target(2, i);
    z_true(i) = target(2, i);
  }
  Eigen::Matrix<S, 8, 6> lm;
  parallax::point_interaction<S, 4>(s, z_true, lm);
  print_matrix("mono interaction matrix (8 x 6) with the true depths:", lm);
  const S mono_true = condition(lm);
  std::printf("condition number %.2f\n", mono_true);
  parallax::point_interaction<S, 4>(s, z_fixed, lm);
  const S mono_fixed = condition(lm);
  std::printf("condition number with the thesis's fixed Z = 1 m: %.2f\n", mono_fixed);
  std::printf(
      "\nsummary: condition number parallel %.2f, verged %.2f, mono (true Z) %.2f, "
      "mono (Z = 1 m) %.2f\n",
      stereo_condition[0], stereo_condition[1], mono_true, mono_fixed);
  return 0;
}
