// The design of the spatial filter: Theorem T:Collav's bound a_bar_t (eq.
// colav_weight_condition) on lambda_max / lambda_min, and Corollary 1's geometric progression,
// made consistent.
//
// Bound (section V's choices): with N = N_p,
//   a_bar_t = r(|z_t|) {N R_min + N (N - 1) v_max}^-1 / ((N - 1)(L_hx + L_qx) + L_hf),
//   r(|z|) = lambda_Q,min |z|^2,  L_hx = lambda_Q,max |z_o|,  L_qx = lambda_max(S_sum) |z_o|,
//   L_hf = lambda_Qf,max |z_o|,
// z_t the agent's current error, z_o the radius of the region where the Lipschitz constants hold
// (the paper's initial error). Section V writes L_qx = (N-1) lambda_S,max |z_o|, N-1 counting the
// neighbour terms; lambda_max(S_sum) is that number for identical S^ij and the exact Lipschitz
// factor of sum_j |z|^2_{S^ij} otherwise.
//
// Corollary 1, made consistent. The weights follow a geometric progression over the ranks of the
// distances, lambda_l = lambda_max r^l, l = 0..N_p over the N_p + 1 samples k = 0..N_p of the
// potential, so lambda_max / lambda_min = r^-N_p. The theorem needs lambda_max / lambda_min <
// a_bar_t. As printed, r_t = (b a_bar_t)^(-1/(N_p-1)) with b > 1 gives a ratio of about
// b a_bar_t > a_bar_t and violates it (and its exponent counts N_p samples, not N_p + 1). Here
// the margin divides: ratio = a_bar_t / b, r_t = ratio^(-1/N_p), which meets the bound with
// margin b and gives weights strictly decreasing in distance iff ratio > 1, i.e. a_bar_t > b.
// When a_bar_t / b <= 1 no strictly decreasing filter keeps that margin (and for a_bar_t <= 1
// none meets the bound at all): the design falls back to CollisionSettings::min_weight_ratio and
// says so (used_fallback); bound_met reports honestly whether the ratio in use is < a_bar_t.
// With section V's numbers a_bar_t is tiny (N_p = 50, v_max = 40 m/s make the braces ~1e5), so
// the fallback is the normal case; the count of solves where the bound held goes into the log.
#pragma once

#include "common/core/types.h"
#include "common/potential/filter_weights.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc {

// Largest weight ratio ever used, so that lambda_min >= 1e-12 lambda_max stays a well scaled
// positive weight; a larger a_bar_t still meets the bound with this ratio.
inline constexpr double kMaxSpatialWeightRatio = 1e12;

// The constant parts of a_bar_t for one agent.
struct SpatialFilterBoundTerms {
  int prediction_steps = 50;                   // N_p
  double safety_radius_m = 5.0;                // R_min
  double max_speed_mps = 40.0;                 // v_max
  double state_weight_min_eigenvalue = 0.1;    // lambda_Q,min (for r(|z|))
  double state_weight_max_eigenvalue = 1.0;    // lambda_Q,max (for L_hx)
  double neighbour_weight_max_eigenvalue = 0;  // lambda_max(S_sum) (for L_qx)
  double terminal_weight_max_eigenvalue = 0;   // lambda_Qf,max (for L_hf)
};

// The terms from the weight matrices (symmetric; eigenvalues by a self-adjoint solver).
SpatialFilterBoundTerms spatialFilterBoundTerms(int prediction_steps, double safety_radius_m,
                                                double max_speed_mps, const StateMatrix& Q,
                                                const StateMatrix& S_sum,
                                                const StateMatrix& terminal_weight);

// a_bar_t for the current error norm |z_t| and the Lipschitz region radius |z_o|; +infinity
// when all Lipschitz constants vanish (|z_o| = 0). Throws std::invalid_argument on bad terms.
double spatialFilterBound(const SpatialFilterBoundTerms& terms, double error_norm,
                          double lipschitz_region_norm);

struct SpatialFilterDesign {
  double bound = 0.0;              // a_bar_t
  double weight_ratio = 0.0;       // lambda_max / lambda_min in use (> 1)
  double progression_ratio = 0.0;  // r_t in (0, 1): weight ratio of consecutive ranks
  bool bound_met = false;          // weight_ratio < a_bar_t: Theorem T:Collav's condition holds
  bool used_fallback = false;      // a_bar_t / b <= 1: min_weight_ratio in use
};

// ratio = min(a_bar_t / b, kMaxSpatialWeightRatio) if a_bar_t / b > 1, else min_weight_ratio;
// r_t = ratio^(-1/N_p). Throws std::invalid_argument for b <= 1 or min_weight_ratio <= 1.
SpatialFilterDesign designSpatialFilter(const SpatialFilterBoundTerms& terms, double error_norm,
                                        double lipschitz_region_norm, double design_margin,
                                        double min_weight_ratio);

// The filter of a scenario: kind and forgetting factor from the settings, the spatial ratio
// from the design.
FilterParameters filterParameters(const CollisionSettings& settings,
                                  const SpatialFilterDesign& design);

}  // namespace dnmpc
