#include "common/potential/filter_weights.h"

#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dnmpc {

void computeFilterWeights(const FilterParameters& filter,
                          const Eigen::Ref<const Eigen::VectorXd>& reference_distances_m,
                          Eigen::Ref<Eigen::VectorXd> weights) {
  assert(weights.size() == reference_distances_m.size());
  const Eigen::Index sample_count = reference_distances_m.size();
  switch (filter.kind) {
    case FilterKind::kAverage:
      weights.setOnes();
      return;
    case FilterKind::kForgetting: {
      if (!(filter.forgetting_factor > 0.0 && filter.forgetting_factor <= 1.0)) {
        throw std::invalid_argument(
            "collision.forgetting_factor: expected a value in (0, 1], got " +
            std::to_string(filter.forgetting_factor));
      }
      double weight = 1.0;
      for (Eigen::Index k = 0; k < sample_count; ++k) {
        weights(k) = weight;
        weight *= filter.forgetting_factor;
      }
      return;
    }
    case FilterKind::kSpatial: {
      if (!(filter.weight_ratio > 1.0) || !std::isfinite(filter.weight_ratio)) {
        throw std::invalid_argument(
            "spatial filter: expected a finite weight ratio lambda_max / lambda_min > 1, got " +
            std::to_string(filter.weight_ratio));
      }
      if (sample_count == 1) {
        weights(0) = 1.0;
        return;
      }
      const double log_progression =
          -std::log(filter.weight_ratio) / static_cast<double>(sample_count - 1);
      for (Eigen::Index k = 0; k < sample_count; ++k) {
        const double distance_m = reference_distances_m(k);
        Eigen::Index rank = 0;
        for (Eigen::Index m = 0; m < sample_count; ++m) {
          const double other_m = reference_distances_m(m);
          if (other_m < distance_m || (other_m == distance_m && m < k)) ++rank;
        }
        weights(k) = std::exp(log_progression * static_cast<double>(rank));
      }
      return;
    }
  }
}

bool onCollisionCourse(const Eigen::Ref<const Eigen::VectorXd>& reference_distances_m,
                       double safety_radius_m) {
  return (reference_distances_m.array() < safety_radius_m).any();
}

}  // namespace dnmpc
