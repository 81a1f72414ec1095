/// @file
/// A stack of feature types as one feature type: s = [s₁; s₂; …], L = [L₁; L₂; …], the
/// measurement [m₁; m₂; …] and the groups of each part after those of the part before — ViSP's
/// `vpServo::addFeature` of features of different kinds, at compile time. Two stereo image
/// points and two triangulated points, or mono points in pixels beside normalized ones, run
/// in the unchanged host: `Servo<FeatureStack<StereoPoints<S, 2>, StereoPoints3D<S, 2>>,
/// depth::Triangulated>`. Every part is measured by the same cameras (one `kCameras`), takes
/// the host's one depth policy, and keeps its own parameters (`part<K>()`).
#pragma once

#include <array>
#include <cstddef>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>

#include "parallax/servo/feature.hpp"

namespace parallax::servo {

template <class... Parts>
struct FeatureStack : Feature<FeatureStack<Parts...>> {
  static_assert(sizeof...(Parts) >= 1, "parallax::servo::FeatureStack: stack at least one part");
  static_assert((is_feature_v<Parts> && ...),
                "parallax::servo::FeatureStack: every part must model the feature concept");
  using First = std::tuple_element_t<0, std::tuple<Parts...>>;
  using Scalar = typename First::Scalar;
  static_assert((std::is_same_v<typename Parts::Scalar, Scalar> && ...),
                "parallax::servo::FeatureStack: every part must have the same Scalar");
  static constexpr int kCameras = First::kCameras;
  static_assert(((Parts::kCameras == kCameras) && ...),
                "parallax::servo::FeatureStack: every part must be measured by the same cameras "
                "(one kCameras)");
  static constexpr int kGroups = (Parts::kGroups + ...);
  /// The parts' rows per group when they all agree, else 0 (see `row_offset`).
  static constexpr int kRowsPerGroup =
      ((FeatureTypes<Parts>::kUniformRows && Parts::kRowsPerGroup == First::kRowsPerGroup) && ...)
          ? First::kRowsPerGroup
          : 0;
  static constexpr std::size_t kParts = sizeof...(Parts);

  template <class Depth>
  static constexpr bool accepts_depth = (Parts::template accepts_depth<Depth> && ...);

  /// The first row of s that group `g` fills (0 ≤ g ≤ kGroups).
  static constexpr int row_offset(int g) {
    int row = 0, first_group = 0;
    bool found = false;
    // Walk the parts: the one holding g adds its own offset; each before it, all its rows.
    (void)((found ||
            (g < first_group + Parts::kGroups
                 ? (row += FeatureTypes<Parts>::row_offset(g - first_group), found = true)
                 : (row += FeatureTypes<Parts>::kDim, first_group += Parts::kGroups, false))) ||
           ...);
    return row;
  }

  template <std::size_t K>
  using Part = std::tuple_element_t<K, std::tuple<Parts...>>;
  /// Part K's parameters (a rig, a depth, a scale): set them before building the servo.
  template <std::size_t K>
  Part<K>& part() noexcept {
    return std::get<K>(parts_);
  }
  template <std::size_t K>
  const Part<K>& part() const noexcept {
    return std::get<K>(parts_);
  }

  /// Validates every part (throws std::invalid_argument); for stereo parts, that they name
  /// the same rig, since they are measured by the same cameras.
  void validate() const {
    std::apply([](const auto&... p) { (p.validate(), ...); }, parts_);
    if constexpr (kCameras == 2) {
      const auto& r = rig();
      bool same = true;
      for_each_part([&](auto k) {
        using P = Part<decltype(k)::value>;
        if constexpr (detail::has_rig_member<P>::value) {
          const auto& q = std::get<decltype(k)::value>(parts_).rig;
          same = same && q.left_T_sensor.matrix() == r.left_T_sensor.matrix() &&
                 q.right_T_sensor.matrix() == r.right_T_sensor.matrix();
        }
      });
      if (!same)
        throw std::invalid_argument(
            "parallax::servo::FeatureStack: the stereo parts have different rigs (they are "
            "measured by the same cameras)");
    }
  }

  /// The rig of the first part that has one (a stack of stereo features).
  decltype(auto) rig() const noexcept { return rig_of_first<0>(); }

  template <class Depth, class Measurement, class Vector, class Mask>
  Status features(const Depth& d, const Measurement& m, const Mask& used,
                  Vector& s) const noexcept {
    Status st = Status::ok;
    for_each_part([&](auto k) {
      constexpr std::size_t K = decltype(k)::value;
      if (st != Status::ok) return;
      auto sk = s_of<K>(s);
      st = std::get<K>(parts_).features(d, m_of<K>(m), mask_of<K>(used), sk);
      put_s<K>(sk, s);
    });
    return st;
  }

  template <class Vector, class Measurement>
  Status measurement(const Vector& s, Measurement& m) const noexcept {
    Status st = Status::ok;
    for_each_part([&](auto k) {
      constexpr std::size_t K = decltype(k)::value;
      if (st != Status::ok) return;
      Eigen::Matrix<Scalar, kMeasOf<K>, 1> mk;  // written whole by the part
      st = std::get<K>(parts_).measurement(s_of<K>(s), mk);
      put_m<K>(mk, m);
    });
    if (st != Status::ok) m.setZero();
    return st;
  }

  template <class Depth, class Vector, class Mask, class Interaction>
  Status interaction(const Depth& d, const Vector& s, const Mask& used,
                     Interaction& l) const noexcept {
    Status st = Status::ok;
    for_each_part([&](auto k) {
      constexpr std::size_t K = decltype(k)::value;
      if (st != Status::ok) return;
      Eigen::Matrix<Scalar, kDimOf<K>, 6> lk;
      st = std::get<K>(parts_).interaction(d, s_of<K>(s), mask_of<K>(used), lk);
      l.template middleRows<kDimOf<K>>(kRowOf<K>) = lk;
    });
    if (st != Status::ok) l.setZero();
    return st;
  }

  template <class Depth, class Vector, class Mask, class Interaction, class Measurement>
  void measurement_rate(const Depth& d, const Vector& s, const Mask& used, const Interaction& l,
                        const Twist<Scalar>& v, Measurement& m_dot) const noexcept {
    for_each_part([&](auto k) {
      constexpr std::size_t K = decltype(k)::value;
      const Eigen::Matrix<Scalar, kDimOf<K>, 6> lk = l.template middleRows<kDimOf<K>>(kRowOf<K>);
      Eigen::Matrix<Scalar, kMeasOf<K>, 1> mk;  // written whole by the part
      std::get<K>(parts_).measurement_rate(d, s_of<K>(s), mask_of<K>(used), lk, v, mk);
      put_m<K>(mk, m_dot);
    });
  }

  template <class Depth, class Vector, class Mask, class Measurement>
  void feature_rate(const Depth& d, const Vector& s, const Mask& used, const Measurement& m_dot,
                    Vector& s_dot) const noexcept {
    for_each_part([&](auto k) {
      constexpr std::size_t K = decltype(k)::value;
      auto sk = s_of<K>(s_dot);
      std::get<K>(parts_).feature_rate(d, s_of<K>(s), mask_of<K>(used), m_of<K>(m_dot), sk);
      put_s<K>(sk, s_dot);
    });
  }

 private:
  template <std::size_t K>
  static constexpr int kDimOf = FeatureTypes<Part<K>>::kDim;
  template <std::size_t K>
  static constexpr int kMeasOf = FeatureTypes<Part<K>>::kMeasurementDim;
  /// Part K's first group, first row of s and first row of the measurement.
  template <std::size_t K>
  static constexpr int kGroupOf = [] {
    constexpr std::array<int, kParts> g{Parts::kGroups...};
    int sum = 0;
    for (std::size_t i = 0; i < K; ++i) sum += g[i];
    return sum;
  }();
  template <std::size_t K>
  static constexpr int kRowOf = row_offset(kGroupOf<K>);
  template <std::size_t K>
  static constexpr int kMeasRowOf = 2 * kCameras* kGroupOf<K>;

  template <class F>
  static void for_each_part(F&& f) {
    for_each_index(f, std::make_index_sequence<kParts>{});
  }
  template <class F, std::size_t... K>
  static void for_each_index(F& f, std::index_sequence<K...>) {
    (f(std::integral_constant<std::size_t, K>{}), ...);
  }

  // Each part takes and gives its own fixed-size vectors: copies of its rows, copied back (s
  // and ṡ copied in too, since a part leaves the rows of its unused groups as they are).
  template <std::size_t K, class Vector>
  static Eigen::Matrix<Scalar, kDimOf<K>, 1> s_of(const Vector& s) noexcept {
    return s.template segment<kDimOf<K>>(kRowOf<K>);
  }
  template <std::size_t K, class Vector>
  static void put_s(const Eigen::Matrix<Scalar, kDimOf<K>, 1>& sk, Vector& s) noexcept {
    s.template segment<kDimOf<K>>(kRowOf<K>) = sk;
  }
  template <std::size_t K, class Measurement>
  static Eigen::Matrix<Scalar, kMeasOf<K>, 1> m_of(const Measurement& m) noexcept {
    return m.template segment<kMeasOf<K>>(kMeasRowOf<K>);
  }
  template <std::size_t K, class Measurement>
  static void put_m(const Eigen::Matrix<Scalar, kMeasOf<K>, 1>& mk, Measurement& m) noexcept {
    m.template segment<kMeasOf<K>>(kMeasRowOf<K>) = mk;
  }
  template <std::size_t K, class Mask>
  static typename FeatureTypes<Part<K>>::GroupMask mask_of(const Mask& used) noexcept {
    typename FeatureTypes<Part<K>>::GroupMask mk;
    for (int i = 0; i < Part<K>::kGroups; ++i)
      mk[static_cast<std::size_t>(i)] = used[static_cast<std::size_t>(kGroupOf<K> + i)];
    return mk;
  }

  template <std::size_t K>
  decltype(auto) rig_of_first() const noexcept {
    if constexpr (K + 1 == kParts || detail::has_rig_member<Part<K>>::value)
      return (rig_of(std::get<K>(parts_)));
    else
      return rig_of_first<K + 1>();
  }

  std::tuple<Parts...> parts_{};
};

}  // namespace parallax::servo
