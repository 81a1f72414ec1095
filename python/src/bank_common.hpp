/// @file
/// `FeatureBank` in Python (predict::FeatureBank<F, N>): N = 1 … 8 filters of one type on a
/// shared clock, made from a filter object as the prototype (its model and its FilterConfig).
/// One Python class: `AnyBank` is the interface, `BankOf<F, N>` the C++ bank behind it. The
/// banks of each filter type are instantiated in a unit of their own (bank_*.cpp).
#pragma once

#include <array>
#include <memory>
#include <string>

#include "module.hpp"
#include "parallax/predict/feature_bank.hpp"

namespace parallax::python {

constexpr int kMaxBankPoints = 8;
using BankPoints = Eigen::Matrix<double, 2, Eigen::Dynamic>;
using BankMask = std::array<bool, kMaxBankPoints>;

/// What the Python class calls; every argument already checked for its size (points()).
class AnyBank {
 public:
  virtual ~AnyBank() = default;
  virtual int points() const = 0;
  virtual Status reset(double t, const BankPoints& z0, const BankMask& valid) = 0;
  virtual Status observe(double t, const BankPoints& z, const BankMask& valid,
                         const BankPoints& ego) = 0;
  virtual BankPoints positions_at(double t, const BankPoints& ego) const = 0;
  virtual BankPoints velocities() const = 0;
  virtual double time() const = 0;
  virtual int frames_missing(int i) const = 0;
  virtual bool missing(int i) const = 0;
  virtual bool lost(int i) const = 0;
  virtual int tracked_count() const = 0;
  virtual Status point_status(int i) const = 0;
  /// A copy of filter i, as its Python filter class.
  virtual py::object filter(int i) const = 0;
};

template <class F, int N>
class BankOf final : public AnyBank {
 public:
  using Bank = predict::FeatureBank<F, N>;
  BankOf(const F& prototype, int max_missing_frames)
      : bank_(prototype.model(), prototype.config(), max_missing_frames) {}
  int points() const override { return N; }
  Status reset(double t, const BankPoints& z0, const BankMask& valid) override {
    return bank_.reset(t, typename Bank::ImagePoints(z0), mask(valid));
  }
  Status observe(double t, const BankPoints& z, const BankMask& valid,
                 const BankPoints& ego) override {
    return bank_.observe(t, typename Bank::ImagePoints(z), mask(valid),
                         typename Bank::ImagePoints(ego));
  }
  BankPoints positions_at(double t, const BankPoints& ego) const override {
    return bank_.positions_at(t, typename Bank::ImagePoints(ego));
  }
  BankPoints velocities() const override { return bank_.velocities(); }
  double time() const override { return bank_.time(); }
  int frames_missing(int i) const override { return bank_.frames_missing(i); }
  bool missing(int i) const override { return bank_.missing(i); }
  bool lost(int i) const override { return bank_.lost(i); }
  int tracked_count() const override { return bank_.tracked_count(); }
  Status point_status(int i) const override { return bank_.point_status(i); }
  py::object filter(int i) const override { return py::cast(F(bank_.filter(i))); }

 private:
  static typename Bank::Mask mask(const BankMask& valid) {
    typename Bank::Mask m;
    for (int i = 0; i < N; ++i) m[i] = valid[i];
    return m;
  }
  Bank bank_;
};

/// The bank of `points` filters like `prototype`.
template <class F, int N = 1>
std::unique_ptr<AnyBank> bank_of(const F& prototype, int points, int max_missing_frames) {
  if constexpr (N <= kMaxBankPoints) {
    if (points == N) return std::make_unique<BankOf<F, N>>(prototype, max_missing_frames);
    return bank_of<F, N + 1>(prototype, points, max_missing_frames);
  } else {
    return nullptr;
  }
}

/// The bank of `points` filters like `prototype` if it is one of the filters of this unit's
/// group (bank_*.cpp), else null.
std::unique_ptr<AnyBank> linear_filter_bank(const py::handle& prototype, int points,
                                            int max_missing_frames);
std::unique_ptr<AnyBank> turn_filter_bank(const py::handle& prototype, int points,
                                          int max_missing_frames);
std::unique_ptr<AnyBank> imm_filter_bank(const py::handle& prototype, int points,
                                         int max_missing_frames);

}  // namespace parallax::python
