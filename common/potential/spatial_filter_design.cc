#include "common/potential/spatial_filter_design.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dnmpc {
namespace {

double maxEigenvalue(const StateMatrix& matrix) {
  return Eigen::SelfAdjointEigenSolver<StateMatrix>(matrix, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff();
}

double minEigenvalue(const StateMatrix& matrix) {
  return Eigen::SelfAdjointEigenSolver<StateMatrix>(matrix, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .minCoeff();
}

}  // namespace

SpatialFilterBoundTerms spatialFilterBoundTerms(int prediction_steps, double safety_radius_m,
                                                double max_speed_mps, const StateMatrix& Q,
                                                const StateMatrix& S_sum,
                                                const StateMatrix& terminal_weight) {
  SpatialFilterBoundTerms terms;
  terms.prediction_steps = prediction_steps;
  terms.safety_radius_m = safety_radius_m;
  terms.max_speed_mps = max_speed_mps;
  terms.state_weight_min_eigenvalue = minEigenvalue(Q);
  terms.state_weight_max_eigenvalue = maxEigenvalue(Q);
  terms.neighbour_weight_max_eigenvalue = maxEigenvalue(S_sum);
  terms.terminal_weight_max_eigenvalue = maxEigenvalue(terminal_weight);
  return terms;
}

double spatialFilterBound(const SpatialFilterBoundTerms& terms, double error_norm,
                          double lipschitz_region_norm) {
  if (terms.prediction_steps < 1 || !(terms.safety_radius_m > 0.0) ||
      !(terms.max_speed_mps >= 0.0) || !(terms.state_weight_min_eigenvalue >= 0.0) ||
      !(terms.state_weight_max_eigenvalue >= 0.0) ||
      !(terms.neighbour_weight_max_eigenvalue >= 0.0) ||
      !(terms.terminal_weight_max_eigenvalue >= 0.0)) {
    throw std::invalid_argument(
        "spatial filter bound: expected prediction_steps >= 1, safety_radius_m > 0, "
        "max_speed_mps >= 0 and positive semidefinite weights");
  }
  if (!(error_norm >= 0.0) || !(lipschitz_region_norm >= 0.0)) {
    throw std::invalid_argument("spatial filter bound: expected error norms >= 0, got |z_t| = " +
                                std::to_string(error_norm) +
                                ", |z_o| = " + std::to_string(lipschitz_region_norm));
  }
  const double steps = static_cast<double>(terms.prediction_steps);
  const double lower_stage_bound = terms.state_weight_min_eigenvalue * error_norm * error_norm;
  const double largest_weighted_distance =
      steps * terms.safety_radius_m + steps * (steps - 1.0) * terms.max_speed_mps;
  const double lipschitz_sum =
      ((steps - 1.0) * (terms.state_weight_max_eigenvalue + terms.neighbour_weight_max_eigenvalue) +
       terms.terminal_weight_max_eigenvalue) *
      lipschitz_region_norm;
  if (!(lipschitz_sum > 0.0)) return std::numeric_limits<double>::infinity();
  return lower_stage_bound / largest_weighted_distance / lipschitz_sum;
}

SpatialFilterDesign designSpatialFilter(const SpatialFilterBoundTerms& terms, double error_norm,
                                        double lipschitz_region_norm, double design_margin,
                                        double min_weight_ratio) {
  if (!(design_margin > 1.0)) {
    throw std::invalid_argument("collision.design_margin: expected b > 1, got " +
                                std::to_string(design_margin));
  }
  if (!(min_weight_ratio > 1.0) || !std::isfinite(min_weight_ratio)) {
    throw std::invalid_argument("collision.min_weight_ratio: expected a finite value > 1, got " +
                                std::to_string(min_weight_ratio));
  }
  SpatialFilterDesign design;
  design.bound = spatialFilterBound(terms, error_norm, lipschitz_region_norm);
  const double margin_ratio = design.bound / design_margin;
  design.used_fallback = !(margin_ratio > 1.0);
  design.weight_ratio =
      design.used_fallback ? min_weight_ratio : std::min(margin_ratio, kMaxSpatialWeightRatio);
  design.bound_met = design.weight_ratio < design.bound;
  design.progression_ratio =
      std::pow(design.weight_ratio, -1.0 / static_cast<double>(terms.prediction_steps));
  return design;
}

FilterParameters filterParameters(const CollisionSettings& settings,
                                  const SpatialFilterDesign& design) {
  FilterParameters filter;
  filter.kind = settings.filter;
  filter.weight_ratio = design.weight_ratio;
  filter.forgetting_factor = settings.forgetting_factor;
  return filter;
}

}  // namespace dnmpc
