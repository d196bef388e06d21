// Smoothed Euclidean distance d(p, q) = sqrt(|p - q|^2 + eps^2) between two planar positions.
// The eps keeps d, its gradient and its Hessian finite when the two positions coincide, so the
// NLP solver never sees a kink; eps << R_min changes the potential by a negligible amount.
#pragma once

#include <cmath>

#include "common/core/types.h"

namespace dnmpc {

// Default eps [m]: 1 mm against a 5 m safety radius (relative change of Phi below 1e-7).
inline constexpr double kDefaultDistanceSmoothingM = 1e-3;

inline double smoothDistance(const Eigen::Ref<const Vector2>& own_m,
                             const Eigen::Ref<const Vector2>& other_m, double smoothing_m) {
  return std::sqrt((own_m - other_m).squaredNorm() + smoothing_m * smoothing_m);
}

// Gradient with respect to own_m: (p - q) / d, of norm < 1.
inline Vector2 smoothDistanceGradient(const Eigen::Ref<const Vector2>& own_m,
                                      const Eigen::Ref<const Vector2>& other_m,
                                      double smoothing_m) {
  return (own_m - other_m) / smoothDistance(own_m, other_m, smoothing_m);
}

// Hessian with respect to own_m: (I - r r^T / d^2) / d with r = p - q; positive definite.
inline Eigen::Matrix2d smoothDistanceHessian(const Eigen::Ref<const Vector2>& own_m,
                                             const Eigen::Ref<const Vector2>& other_m,
                                             double smoothing_m) {
  const Vector2 offset_m = own_m - other_m;
  const double distance_m = smoothDistance(own_m, other_m, smoothing_m);
  Eigen::Matrix2d hessian = Eigen::Matrix2d::Identity() / distance_m;
  hessian.noalias() -= offset_m * offset_m.transpose() / (distance_m * distance_m * distance_m);
  return hessian;
}

}  // namespace dnmpc
