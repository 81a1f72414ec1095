/// @file
/// The built-in image-point filters in one include, and the 0.1 spelling
/// `predict::Filter<Model, Method>` kept for this minor version (CHANGELOG.md): each algorithm
/// is now a class of its own (`KalmanFilter`, `RecursiveLeastSquares`, `ExtendedKalmanFilter`,
/// `UnscentedKalmanFilter`) over the shared `GaussianFilter`.
#pragma once

#include "parallax/predict/ekf.hpp"
#include "parallax/predict/kalman.hpp"
#include "parallax/predict/rls.hpp"
#include "parallax/predict/ukf.hpp"

namespace parallax::predict {

/// 0.1's algorithm selector of `Filter`.
enum class [[deprecated(
    "name the filter class: KalmanFilter, RecursiveLeastSquares, "
    "ExtendedKalmanFilter or UnscentedKalmanFilter")]] Method{kalman, least_squares, extended,
                                                              unscented};

namespace detail {
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
#endif
template <class M, Method m>
struct filter_of;
template <class M>
struct filter_of<M, Method::kalman> {
  using type = KalmanFilter<M>;
};
template <class M>
struct filter_of<M, Method::least_squares> {
  using type = RecursiveLeastSquares<M>;
};
template <class M>
struct filter_of<M, Method::extended> {
  using type = ExtendedKalmanFilter<M>;
};
template <class M>
struct filter_of<M, Method::unscented> {
  using type = UnscentedKalmanFilter<M>;
};
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
}  // namespace detail

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
#endif
/// 0.1's `Filter<Model, Method::kalman>` etc.: the algorithm's class.
template <class M, Method m>
using Filter
    [[deprecated("name the filter class: KalmanFilter, RecursiveLeastSquares, "
                 "ExtendedKalmanFilter or UnscentedKalmanFilter")]] =
        typename detail::filter_of<M, m>::type;
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

}  // namespace parallax::predict
