/// @file
/// The feature banks of the multiple-model filter ImmFilterCV, for 1 … 8 points
/// (bank_common.hpp).
#include "bank_common.hpp"
#include "parallax/predict/imm.hpp"

namespace parallax::python {

std::unique_ptr<AnyBank> imm_filter_bank(const py::handle& prototype, int points,
                                         int max_missing_frames) {
  using Imm = predict::ImmFilter<predict::ConstantVelocity<double>>;
  if (py::isinstance<Imm>(prototype))
    return bank_of(prototype.cast<const Imm&>(), points, max_missing_frames);
  return nullptr;
}

}  // namespace parallax::python
