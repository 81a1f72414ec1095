/// @file
/// The feature as the servo's unit of extension: a static concept (CRTP base + traits, checked
/// at compile time) that every feature type models. A feature type owns
/// - its sizes: `kGroups` groups (a point: seen, lost and masked together), `kRowsPerGroup`
///   rows of s per group (or 0 and `row_offset(g)` when they differ), and `kCameras` image
///   points measured per group (1 mono, 2 stereo);
/// - its measurement model: what the cameras and the predictors see is always normalized
///   image points, `kGroups · kCameras` of them stacked group after group (H = [I₂ 0] per
///   point in each filter, predict/filter.hpp); the feature maps that measurement m to s
///   (`features`) and back (`measurement`, the ideal view of an s);
/// - its interaction matrix ṡ = L·(v, ω) given a depth source (`interaction`), with the rows
///   of unused groups zero (the row mask);
/// - the two velocity maps the host needs: the image motion the camera's own twist causes
///   (`measurement_rate`, the predictors' ego-motion input, design.md §4) and the feature
///   motion the target's image motion causes (`feature_rate`, for feed-forward laws).
/// `Feature<Derived>` supplies the sizes, the vector types and the maps of a feature whose s
/// is its measurement (identity maps, ṁ = L·v); a feature with another s overrides them by
/// declaring members of the same name. docs/extending.md walks through adding one.
#pragma once

#include <array>
#include <cstddef>
#include <type_traits>

#include "parallax/core/types.hpp"

namespace parallax::servo {

namespace detail {
template <class F, class = void>
struct has_row_offset : std::false_type {};
template <class F>
struct has_row_offset<F, std::void_t<decltype(std::integral_constant<int, F::row_offset(0)>{})>>
    : std::true_type {};
template <class F, class = void>
struct has_rig_member : std::false_type {};
template <class F>
struct has_rig_member<F, std::void_t<decltype(&F::rig)>>
    : std::bool_constant<std::is_member_object_pointer_v<decltype(&F::rig)>> {};
}  // namespace detail

/// The sizes and vector types of a feature type F, read from its constants. A feature whose
/// groups have different numbers of rows (a stack, servo/feature_stack.hpp) declares
/// `kRowsPerGroup = 0` and `static constexpr int row_offset(int g)`, the first row of group g
/// (`row_offset(kGroups)` = the rows of s).
template <class F>
struct FeatureTypes {
  using S = typename F::Scalar;
  static constexpr bool kUniformRows = F::kRowsPerGroup > 0;
  /// The first row of s that group `g` fills, for 0 ≤ g ≤ kGroups.
  static constexpr int row_offset(int g) {
    if constexpr (kUniformRows)
      return g * F::kRowsPerGroup;
    else
      return F::row_offset(g);
  }
  static constexpr int rows_of(int g) { return row_offset(g + 1) - row_offset(g); }
  static constexpr int kDim = row_offset(F::kGroups);         ///< rows of s
  static constexpr int kChannels = F::kGroups * F::kCameras;  ///< image points measured
  static constexpr int kMeasurementDim = 2 * kChannels;       ///< rows of m
  using Vector = Eigen::Matrix<S, kDim, 1>;
  using Measurement = Eigen::Matrix<S, kMeasurementDim, 1>;
  using Interaction = Eigen::Matrix<S, kDim, 6>;
  using GroupMask = std::array<bool, static_cast<std::size_t>(F::kGroups)>;
};

/// CRTP base of every feature type `Derived`, which declares `Scalar`, `kGroups`,
/// `kRowsPerGroup` and `kCameras`, and provides
///   `template <class Depth> static constexpr bool accepts_depth` — which depth policies it
///     takes (the host `static_assert`s on it);
///   `void validate() const` — throws `std::invalid_argument` on a bad parameter;
///   `template <class Depth> Status interaction(const Depth&, const Vector& s,
///     const GroupMask& used, Interaction& l) const noexcept` — L at s, rows of unused groups
///     zero; on anything but ok, `l` zero.
/// and, when its s is not its measurement, overrides `features`, `measurement`,
/// `measurement_rate` and `feature_rate` below.
template <class Derived>
struct Feature {
  /// m → s for the groups with `used[i]`; the others are left as they are (the host fills
  /// them). Identity here: s is the measurement.
  template <class Depth, class Measurement, class Vector, class Mask>
  Status features(const Depth&, const Measurement& m, const Mask&, Vector& s) const noexcept {
    static_assert(Measurement::RowsAtCompileTime == Vector::RowsAtCompileTime,
                  "parallax::servo::Feature: a feature whose s is not its measurement must "
                  "define features() and measurement()");
    s = m;
    return Status::ok;
  }

  /// s → the ideal measurement m of it (for simulators, plots and pixel errors).
  template <class Vector, class Measurement>
  Status measurement(const Vector& s, Measurement& m) const noexcept {
    static_assert(Measurement::RowsAtCompileTime == Vector::RowsAtCompileTime,
                  "parallax::servo::Feature: a feature whose s is not its measurement must "
                  "define features() and measurement()");
    m = s;
    return Status::ok;
  }

  /// ṁ that the camera twist `v` causes, given L at s (rows of unused groups zero): L·v.
  template <class Depth, class Vector, class Mask, class Interaction, class Measurement>
  void measurement_rate(const Depth&, const Vector&, const Mask&, const Interaction& l,
                        const Twist<typename Vector::Scalar>& v,
                        Measurement& m_dot) const noexcept {
    m_dot.noalias() = l * v;
  }

  /// ṡ that the measurement's own motion ṁ causes at s: ṁ itself.
  template <class Depth, class Vector, class Mask, class Measurement>
  void feature_rate(const Depth&, const Vector&, const Mask&, const Measurement& m_dot,
                    Vector& s_dot) const noexcept {
    s_dot = m_dot;
  }
};

/// True when `F` models the feature concept: derives from `Feature<F>` and declares
/// consistent sizes.
template <class F, class = void>
struct is_feature : std::false_type {};
template <class F>
struct is_feature<F, std::void_t<typename F::Scalar, decltype(F::kGroups),
                                 decltype(F::kRowsPerGroup), decltype(F::kCameras)>>
    : std::bool_constant<std::is_base_of_v<Feature<F>, F> && (F::kGroups >= 1) &&
                         (F::kRowsPerGroup >= 1 ||
                          (F::kRowsPerGroup == 0 && detail::has_row_offset<F>::value)) &&
                         (F::kCameras >= 1)> {};
template <class F>
inline constexpr bool is_feature_v = is_feature<F>::value;

/// The stereo rig a stereo feature type is measured with: its `rig` member, or what its
/// `rig()` returns (a stack of stereo features, servo/feature_stack.hpp).
template <class F>
const auto& rig_of(const F& f) noexcept {
  if constexpr (detail::has_rig_member<F>::value)
    return f.rig;
  else
    return f.rig();
}

#if defined(__cpp_concepts) && __cpp_concepts >= 201907L
/// The C++20 spelling of the same check.
template <class F>
concept FeatureType = is_feature_v<F>;
#endif

}  // namespace parallax::servo
