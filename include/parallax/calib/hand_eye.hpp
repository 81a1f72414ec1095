/// @file
/// Hand–eye calibration of an eye-in-hand rig: the pose flange_T_sensor X from poses of the
/// flange in the robot base and of a fixed target in the sensor frame, by solving A X = X B
/// (Park & Martin, "Robot Sensor Calibration: Solving AX = XB on the Euclidean Group", IEEE
/// Trans. Robotics and Automation 10(5), 1994). Eigen only: no optional dependency.
///
/// For two stations i, j the flange moves by A = (base_T_flange_j)⁻¹ · base_T_flange_i and the
/// sensor sees the target move by B = sensor_T_target_j · (sensor_T_target_i)⁻¹; because the
/// target is fixed in the base, A X = X B. Every pair i < j is used, as OpenCV's
/// `calibrateHandEye(..., CALIB_HAND_EYE_PARK)` does, so the two agree on the same data
/// (tested to 1e-9 on noisy poses).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "parallax/core/types.hpp"

namespace parallax::calib {

/// The solution and how well the stations agree with it.
struct HandEye {
  Pose<double> flange_T_sensor = Pose<double>::Identity();  ///< X
  int stations = 0;                                         ///< poses given
  int motions = 0;                                          ///< pairs i < j used
  double rotation_rms_rad = 0;   ///< rms angle of (A X)⁻¹ (X B) over the motions [rad]
  double translation_rms_m = 0;  ///< rms ‖t(A X) − t(X B)‖ over the motions [m]
  double target_spread_m = 0;    ///< max distance of base_T_flange·X·sensor_T_target's
                                 ///< origin from its mean over the stations [m]
};

namespace detail {

/// The rotation vector (axis × angle, angle in [0, π]) of a rotation matrix.
template <class S>
Vec3<S> rotation_log(const Mat3<S>& r) {
  const Eigen::AngleAxis<S> aa(r);
  return aa.axis() * aa.angle();
}

}  // namespace detail

/// X = flange_T_sensor from `base_T_flange[i]` (the robot's forward kinematics at station i)
/// and `sensor_T_target[i]` (the target measured by the rig at the same station). Rotation:
/// R_X = (MᵀM)^(−1/2) Mᵀ with M = Σ β αᵀ over the motions, α, β the rotation vectors of A and B
/// (Park & Martin eq. 12); translation: the least-squares solution of (R_A − I) t_X =
/// R_X t_B − t_A stacked over the motions (eq. 15). Throws std::invalid_argument when fewer than
/// three stations are given, the sizes differ, a pose is not finite or not rigid, or the
/// rotations do not span two axes (MᵀM singular: X's rotation is not observable).
/// A template on the scalar only so that a unit including this header pays for it only where it
/// calls it (double is the one instantiated; the poses' type deduces it).
template <class S>
HandEye solve_hand_eye(const std::vector<Pose<S>>& base_T_flange,
                       const std::vector<Pose<S>>& sensor_T_target) {
  static_assert(std::is_same_v<S, double>, "parallax::calib::solve_hand_eye: double poses");
  const std::size_t n = base_T_flange.size();
  if (sensor_T_target.size() != n)
    throw std::invalid_argument("parallax::calib::solve_hand_eye: " + std::to_string(n) +
                                " flange poses but " + std::to_string(sensor_T_target.size()) +
                                " target poses");
  if (n < 3)
    throw std::invalid_argument(
        "parallax::calib::solve_hand_eye: needs at least 3 stations (2 motions about different "
        "axes), got " +
        std::to_string(n));
  const auto check = [](const Pose<double>& p, const char* which, std::size_t i) {
    const Mat3<double> r = p.linear();
    const bool finite = p.matrix().allFinite();
    if (!finite ||
        !((r.transpose() * r - Mat3<double>::Identity()).cwiseAbs().maxCoeff() <= 1e-6) ||
        !(std::abs(r.determinant() - 1) <= 1e-6))
      throw std::invalid_argument("parallax::calib::solve_hand_eye: " + std::string(which) + "[" +
                                  std::to_string(i) + "] is " +
                                  (finite ? "not a rigid pose (R not a rotation)" : "not finite"));
  };
  for (std::size_t i = 0; i < n; ++i) {
    check(base_T_flange[i], "base_T_flange", i);
    check(sensor_T_target[i], "sensor_T_target", i);
  }
  struct Motion {
    Pose<double> a, b;
  };
  std::vector<Motion> motions;
  motions.reserve(n * (n - 1) / 2);
  Mat3<double> m = Mat3<double>::Zero();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      Motion mo;
      mo.a = base_T_flange[j].inverse(Eigen::Isometry) * base_T_flange[i];
      mo.b = sensor_T_target[j] * sensor_T_target[i].inverse(Eigen::Isometry);
      m += detail::rotation_log<double>(mo.b.linear()) *
           detail::rotation_log<double>(mo.a.linear()).transpose();
      motions.push_back(mo);
    }
  const Eigen::SelfAdjointEigenSolver<Mat3<double>> eig(m.transpose() * m);
  const Vec3<double> lambda = eig.eigenvalues();  // ascending
  if (!(lambda(0) > 1e-12 * lambda(2)) || !(lambda(2) > 0))
    throw std::invalid_argument(
        "parallax::calib::solve_hand_eye: the stations' rotations do not span two axes (all "
        "about one axis, or none): the hand-eye rotation is not observable; add stations "
        "rotated about another axis");
  const Mat3<double> inv_sqrt = eig.eigenvectors() *
                                lambda.cwiseSqrt().cwiseInverse().asDiagonal() *
                                eig.eigenvectors().transpose();
  const Mat3<double> r_x = inv_sqrt * m.transpose();

  // The stacked system C t = d (3 rows a motion) by its normal equations CᵀC t = Cᵀd, summed
  // motion by motion: the same least-squares solution as OpenCV's SVD solve where C has full
  // rank (checked above through the rotations), without a dynamic matrix.
  Mat3<double> ctc = Mat3<double>::Zero();
  Vec3<double> ctd = Vec3<double>::Zero();
  for (const Motion& mo : motions) {
    const Mat3<double> c = mo.a.linear() - Mat3<double>::Identity();
    const Vec3<double> d = r_x * mo.b.translation() - mo.a.translation();
    ctc += c.transpose() * c;
    ctd += c.transpose() * d;
  }
  const Vec3<double> t_x = ctc.ldlt().solve(ctd);

  HandEye out;
  out.flange_T_sensor.linear() = r_x;
  out.flange_T_sensor.translation() = t_x;
  out.stations = static_cast<int>(n);
  out.motions = static_cast<int>(motions.size());
  double rot2 = 0, trans2 = 0;
  for (const Motion& mo : motions) {
    const Pose<double> ax = mo.a * out.flange_T_sensor, xb = out.flange_T_sensor * mo.b;
    rot2 += std::pow(Eigen::AngleAxisd(ax.linear().transpose() * xb.linear()).angle(), 2);
    trans2 += (ax.translation() - xb.translation()).squaredNorm();
  }
  out.rotation_rms_rad = std::sqrt(rot2 / static_cast<double>(motions.size()));
  out.translation_rms_m = std::sqrt(trans2 / static_cast<double>(motions.size()));
  Vec3<double> mean = Vec3<double>::Zero();
  std::vector<Vec3<double>> origins(n);
  for (std::size_t i = 0; i < n; ++i) {
    origins[i] = (base_T_flange[i] * out.flange_T_sensor * sensor_T_target[i]).translation();
    mean += origins[i] / static_cast<double>(n);
  }
  for (const Vec3<double>& o : origins)
    out.target_spread_m = std::max(out.target_spread_m, (o - mean).norm());
  return out;
}

}  // namespace parallax::calib
