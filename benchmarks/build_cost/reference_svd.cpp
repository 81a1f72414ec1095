// build_cost.sh's fixed reference unit: one JacobiSVD solve of a 16 × 6 system,
// the size of a 4-point stereo interaction matrix. Ratios to it hold across machines.
#include <Eigen/SVD>

Eigen::Matrix<double, 6, 1> reference_solve(const Eigen::Matrix<double, 16, 6>& a,
                                            const Eigen::Matrix<double, 16, 1>& b) {
  return Eigen::JacobiSVD<Eigen::Matrix<double, 16, 6>>(a,
                                                        Eigen::ComputeFullU | Eigen::ComputeFullV)
      .solve(b);
}
