// The repelling potential of eq. colav_pot, entering the NMPC cost as J (1 + Phi):
//   Phi = sum_j c_j / D_j,   D_j = sum_k lambda_jk d(p_k, q_jk),   c_j = 1_j lambda_bar_j R_min,
// k = 0..N_p, p_k the own planned position, q_jk neighbour j's position at the same time,
// lambda_bar_j = sum_k lambda_jk and 1_j the collision-course indicator. So Phi_j = R_min over
// the lambda-weighted average distance. Indicator and weights are gain-scheduled from the
// reference (warm-start) trajectory and held during a solve, so Phi is smooth in the p_k.
//
// Two ways to use it:
//  - lifted (keeps the NLP Hessian sparse): an auxiliary variable s_j = D_j(p) per neighbour,
//    the cost sees c_j / s_j (liftedPotential*), the equality s_j - D_j(p) = 0 uses
//    weightedDistance* (gradient 2 x (N_p + 1), Hessian block diagonal, one 2 x 2 per sample);
//  - whole: collisionPotential* gives Phi with its gradient and dense Hessian.
// Derivative variables are the positions stacked sample by sample: index 2 k + axis (x = 0,
// y = 1), i.e. the column-major order of a PlanarSamples.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/core/types.h"
#include "common/potential/filter_weights.h"
#include "common/potential/smooth_distance.h"

namespace dnmpc {

// Planar positions over a horizon: column k is (x_m, y_m) at sample k.
using PlanarSamples = Eigen::Matrix<double, 2, Eigen::Dynamic>;

// Copies the (x, y) rows of a state trajectory into positions (sizes must match).
void planarPositions(const Eigen::Ref<const StateSamples>& states,
                     Eigen::Ref<PlanarSamples> positions_m);

// Exact (unsmoothed) distances |p_k - q_k|, for scheduling and for metrics.
void sampleDistances(const Eigen::Ref<const PlanarSamples>& own_m,
                     const Eigen::Ref<const PlanarSamples>& neighbour_m,
                     Eigen::Ref<Eigen::VectorXd> distances_m);

// One neighbour's scheduled term, valid for one solve.
struct NeighbourPotentialTerm {
  PlanarSamples positions_m;              // q_jk at the own sample times, 2 x (N_p + 1)
  Eigen::VectorXd reference_distances_m;  // d_jk of the reference the schedule came from
  Eigen::VectorXd weights;                // lambda_jk, held during the solve
  bool on_collision_course = false;       // 1_j
  double coefficient = 0.0;               // c_j = 1_j * lambda_bar_j * R_min (0: inactive)
};

// Schedules term from the own reference (warm-start) positions and the neighbour's positions
// at the same times: distances, indicator, weights and c_j. Allocates only when the horizon
// length changes.
void scheduleNeighbourTerm(const FilterParameters& filter, double safety_radius_m,
                           const Eigen::Ref<const PlanarSamples>& own_reference_m,
                           const Eigen::Ref<const PlanarSamples>& neighbour_m,
                           NeighbourPotentialTerm* term);

// D_j = sum_k lambda_k d(p_k, q_k) with the smoothed distance.
double weightedDistance(const Eigen::Ref<const PlanarSamples>& own_m,
                        const Eigen::Ref<const PlanarSamples>& neighbour_m,
                        const Eigen::Ref<const Eigen::VectorXd>& weights, double smoothing_m);

// dD_j / dp_k = lambda_k (p_k - q_k) / d_k, column k of gradient.
void weightedDistanceGradient(const Eigen::Ref<const PlanarSamples>& own_m,
                              const Eigen::Ref<const PlanarSamples>& neighbour_m,
                              const Eigen::Ref<const Eigen::VectorXd>& weights, double smoothing_m,
                              Eigen::Ref<PlanarSamples> gradient);

// The Hessian of D_j is block diagonal; block k (columns 2k, 2k+1 of hessian_blocks, which is
// 2 x 2(N_p + 1)) is lambda_k times the 2 x 2 Hessian of d_k.
void weightedDistanceHessianBlocks(const Eigen::Ref<const PlanarSamples>& own_m,
                                   const Eigen::Ref<const PlanarSamples>& neighbour_m,
                                   const Eigen::Ref<const Eigen::VectorXd>& weights,
                                   double smoothing_m, Eigen::Ref<PlanarSamples> hessian_blocks);

// The lifted potential term c / s and its first and second derivatives in s (s > 0).
inline double liftedPotential(double coefficient, double weighted_distance) {
  return coefficient / weighted_distance;
}
inline double liftedPotentialDerivative(double coefficient, double weighted_distance) {
  return -coefficient / (weighted_distance * weighted_distance);
}
inline double liftedPotentialSecondDerivative(double coefficient, double weighted_distance) {
  return 2.0 * coefficient / (weighted_distance * weighted_distance * weighted_distance);
}

// Phi = sum_j c_j / D_j over the scheduled terms (terms with c_j = 0 are skipped).
double collisionPotential(const Eigen::Ref<const PlanarSamples>& own_m,
                          const std::vector<NeighbourPotentialTerm>& terms,
                          double smoothing_m = kDefaultDistanceSmoothingM);

// dPhi / dp, 2 x (N_p + 1).
void collisionPotentialGradient(const Eigen::Ref<const PlanarSamples>& own_m,
                                const std::vector<NeighbourPotentialTerm>& terms,
                                double smoothing_m, Eigen::Ref<PlanarSamples> gradient);

// Dense Hessian of Phi, 2(N_p + 1) square (index 2 k + axis):
//   sum_j 2 c_j / D_j^3 gD_j gD_j^T - c_j / D_j^2 blockdiag(lambda_jk Hd_jk).
// workspace holds one D_j gradient; pass the same one every call to allocate nothing.
void collisionPotentialHessian(const Eigen::Ref<const PlanarSamples>& own_m,
                               const std::vector<NeighbourPotentialTerm>& terms, double smoothing_m,
                               Eigen::Ref<Eigen::MatrixXd> hessian, PlanarSamples* workspace);

}  // namespace dnmpc
