// The thesis's §4.2.2 moving-target runs with the constant-velocity RLS bank (libparallax_thesis;
// one predictor per unit).
#include "thesis/experiments_impl.hpp"

namespace parallax::thesis {

ThesisRun detail::moving_rls(const MovingArgs& a) {
  using namespace parallax::predict;
  const double f = a.cam.camera.fx;
  return moving_with(a, make_bank<RecursiveLeastSquares<ConstantVelocity<double>>>(
                            ConstantVelocity<double>(1.0), a.tuning, f, a.setup.ego_motion,
                            a.tuning.rls_forgetting));
}

}  // namespace parallax::thesis
