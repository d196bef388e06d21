// Filter weights lambda_k (k = 0..N_p) of the collision potential for one neighbour, computed
// from the reference (warm-start) distances d_k and then held fixed during a solve
// (gain scheduling), so that the potential stays smooth in the planned positions.
#pragma once

#include <Eigen/Core>

#include "common/settings/scenario_settings.h"  // FilterKind (collision.filter)

namespace dnmpc {

// What the weights need besides the distances.
struct FilterParameters {
  FilterKind kind = FilterKind::kSpatial;
  double weight_ratio = 10.0;       // lambda_max / lambda_min (> 1) for kSpatial, from the design
  double forgetting_factor = 0.95;  // f in (0, 1] for kForgetting
};

// Writes lambda_k for the reference distances d_k into weights (same size). Scale is free
// (Phi is invariant to it): lambda_max = 1.
//   kSpatial:    lambda_k = r^l_k with l_k the rank of d_k (0 for the smallest distance; ties go
//                to the earlier sample, so equal distances still get distinct, decreasing weights)
//                and r = weight_ratio^(-1/N_p), so that lambda_max / lambda_min = weight_ratio.
//   kAverage:    lambda_k = 1.
//   kForgetting: lambda_k = f^k.
// Allocates nothing (ranks by counting: O(N_p^2), 2601 comparisons for N_p = 50).
void computeFilterWeights(const FilterParameters& filter,
                          const Eigen::Ref<const Eigen::VectorXd>& reference_distances_m,
                          Eigen::Ref<Eigen::VectorXd> weights);

// The collision-course indicator: true if at any sample d_k < R_min. The paper's text reads
// "if at any instant t <= k <= t + N_p ... falls within R_min"; the "for all k" subscript of its
// formula is read as the range of k, not as a quantifier (all samples inside R_min would switch
// the potential on only once the agents are already in conflict for the whole horizon).
bool onCollisionCourse(const Eigen::Ref<const Eigen::VectorXd>& reference_distances_m,
                       double safety_radius_m);

}  // namespace dnmpc
