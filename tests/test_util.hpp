// Shared helpers of the test suite: seeded random geometry and finite differences of the
// projections, written independently of the code under test (they use only Eigen and the
// definitions x = X/Z and p_a = a_T_b p_b).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace ptest {

using Vec3d = Eigen::Vector3d;
using Iso3d = Eigen::Isometry3d;

/// Fixed seed: every randomized test is reproducible.
inline std::mt19937_64& rng() {
  static std::mt19937_64 gen(20261213);
  return gen;
}
inline double uniform(double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng());
}
inline double gaussian(double sigma) { return std::normal_distribution<double>(0.0, sigma)(rng()); }

/// exp of a twist (v, ω) held for time h, by the power series of the 4 × 4 matrix exponential
/// (30 terms: exact to rounding for h·|ξ| up to a few): independent of parallax::twist_exp.
inline Iso3d reference_twist_exp(const Eigen::Matrix<double, 6, 1>& xi, double h) {
  Eigen::Matrix4d x = Eigen::Matrix4d::Zero();
  const Vec3d w = xi.tail<3>() * h;
  x.topLeftCorner<3, 3>() << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  x.topRightCorner<3, 1>() = xi.head<3>() * h;
  Eigen::Matrix4d term = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d sum = Eigen::Matrix4d::Identity();
  for (int k = 1; k < 30; ++k) {
    term = term * x / static_cast<double>(k);
    sum += term;
  }
  Iso3d out = Iso3d::Identity();
  out.matrix() = sum;
  return out;
}

/// Normalized features of a point given in the sensor frame, seen by cameras c_T_s.
inline Eigen::Vector4d stereo_features(const Iso3d& l_T_s, const Iso3d& r_T_s, const Vec3d& p_s) {
  const Vec3d pl = l_T_s * p_s;
  const Vec3d pr = r_T_s * p_s;
  return Eigen::Vector4d(pl.x() / pl.z(), pl.y() / pl.z(), pr.x() / pr.z(), pr.y() / pr.z());
}

/// Central finite differences of the stereo features under a twist of the sensor frame:
/// the sensor moves by exp(h ξ) (ξ in its own frame), the point stays put in the world, so
/// in the moved sensor frame it is exp(h ξ)⁻¹ p.
inline Eigen::Matrix<double, 4, 6> stereo_fd(const Iso3d& l_T_s, const Iso3d& r_T_s,
                                             const Vec3d& p_s, double h = 1e-6) {
  Eigen::Matrix<double, 4, 6> j;
  for (int k = 0; k < 6; ++k) {
    Eigen::Matrix<double, 6, 1> xi = Eigen::Matrix<double, 6, 1>::Zero();
    xi(k) = 1.0;
    const Vec3d pp = reference_twist_exp(xi, h).inverse() * p_s;
    const Vec3d pm = reference_twist_exp(xi, -h).inverse() * p_s;
    j.col(k) = (stereo_features(l_T_s, r_T_s, pp) - stereo_features(l_T_s, r_T_s, pm)) / (2 * h);
  }
  return j;
}

/// The parallel and verged rigs written out by hand from design.md §1 (independent of
/// parallax::StereoRig): sensor_T_left = [Ry(θ), (−b/2, 0, 0)], sensor_T_right = [Ry(−θ), (b/2, 0,
/// 0)].
struct HandRig {
  Iso3d l_T_s, r_T_s;
};
inline HandRig hand_rig(double b, double theta) {
  auto ry = [](double a) {
    Eigen::Matrix3d r;
    r << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
    return r;
  };
  Iso3d s_T_l = Iso3d::Identity();
  s_T_l.linear() = ry(theta);
  s_T_l.translation() = Vec3d(-b / 2, 0, 0);
  Iso3d s_T_r = Iso3d::Identity();
  s_T_r.linear() = ry(-theta);
  s_T_r.translation() = Vec3d(b / 2, 0, 0);
  return {s_T_l.inverse(), s_T_r.inverse()};
}

/// A random point in front of both cameras of the rig, within a ±45° field of view of each,
/// at sensor-frame depth Z in [z_lo, z_hi] [m].
inline Vec3d random_visible_point(const HandRig& rig, double z_lo, double z_hi) {
  for (;;) {
    const double z = uniform(z_lo, z_hi);
    const Vec3d p(uniform(-0.6, 0.6) * z, uniform(-0.6, 0.6) * z, z);
    const Vec3d pl = rig.l_T_s * p, pr = rig.r_T_s * p;
    if (pl.z() < 0.05 || pr.z() < 0.05) continue;
    if (std::abs(pl.x()) > pl.z() || std::abs(pl.y()) > pl.z()) continue;
    if (std::abs(pr.x()) > pr.z() || std::abs(pr.y()) > pr.z()) continue;
    return p;
  }
}

/// Expects `make()` to throw std::invalid_argument whose message contains `needle`.
template <class F>
void expect_invalid_argument(F make, const char* needle) {
  try {
    make();
    ADD_FAILURE() << "no throw for " << needle;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

/// ‖a − b‖_F / ‖b‖_F.
template <class A, class B>
double rel_err(const A& a, const B& b) {
  return (a - b).norm() / b.norm();
}

/// The catch's orbit probe: a 3.76 cm square (`square`, sensor frame [m]) at 0.26 m, and the
/// sensor orbiting the square's centre by 5° about its own y axis (it moves by `t`, 22.7 mm,
/// and turns 5°) against the same shift without the turn. `view(points)` gives the features
/// [px] of the square's points in the sensor frame; `orbit` and `shift` are the largest
/// feature changes [px] the two motions make.
struct OrbitProbe {
  static constexpr double half = 0.0376 / 2, z = 0.26;
  Eigen::Matrix<double, 3, 4> square;
  Eigen::Vector3d t;
  double orbit = 0, shift = 0;

  template <class View>
  explicit OrbitProbe(const View& view) {
    square << -half, half, -half, half, -half, -half, half, half, z, z, z, z;
    const Eigen::Matrix3d r = Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d::UnitY()).matrix();
    const Eigen::Vector3d centre(0, 0, z);
    t = centre - r * centre;
    const auto moved = [&](const Eigen::Matrix3d& rot) {
      return Eigen::Matrix<double, 3, 4>(rot.transpose() * (square.colwise() - t));
    };
    const auto s0 = view(square);
    orbit = (view(moved(r)) - s0).cwiseAbs().maxCoeff();
    shift = (view(moved(Eigen::Matrix3d::Identity())) - s0).cwiseAbs().maxCoeff();
  }
};

}  // namespace ptest
