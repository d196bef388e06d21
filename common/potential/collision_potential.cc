#include "common/potential/collision_potential.h"

#include <cassert>

namespace dnmpc {

void planarPositions(const Eigen::Ref<const StateSamples>& states,
                     Eigen::Ref<PlanarSamples> positions_m) {
  assert(positions_m.cols() == states.cols());
  positions_m.row(0) = states.row(kX);
  positions_m.row(1) = states.row(kY);
}

void sampleDistances(const Eigen::Ref<const PlanarSamples>& own_m,
                     const Eigen::Ref<const PlanarSamples>& neighbour_m,
                     Eigen::Ref<Eigen::VectorXd> distances_m) {
  assert(own_m.cols() == neighbour_m.cols() && distances_m.size() == own_m.cols());
  distances_m = (own_m - neighbour_m).colwise().norm().transpose();
}

void scheduleNeighbourTerm(const FilterParameters& filter, double safety_radius_m,
                           const Eigen::Ref<const PlanarSamples>& own_reference_m,
                           const Eigen::Ref<const PlanarSamples>& neighbour_m,
                           NeighbourPotentialTerm* term) {
  assert(own_reference_m.cols() == neighbour_m.cols());
  const Eigen::Index sample_count = own_reference_m.cols();
  term->positions_m = neighbour_m;
  term->reference_distances_m.resize(sample_count);
  term->weights.resize(sample_count);
  sampleDistances(own_reference_m, neighbour_m, term->reference_distances_m);
  computeFilterWeights(filter, term->reference_distances_m, term->weights);
  term->on_collision_course = onCollisionCourse(term->reference_distances_m, safety_radius_m);
  term->coefficient = term->on_collision_course ? term->weights.sum() * safety_radius_m : 0.0;
}

double weightedDistance(const Eigen::Ref<const PlanarSamples>& own_m,
                        const Eigen::Ref<const PlanarSamples>& neighbour_m,
                        const Eigen::Ref<const Eigen::VectorXd>& weights, double smoothing_m) {
  assert(own_m.cols() == neighbour_m.cols() && weights.size() == own_m.cols());
  double sum = 0.0;
  for (Eigen::Index k = 0; k < own_m.cols(); ++k) {
    sum += weights(k) * smoothDistance(own_m.col(k), neighbour_m.col(k), smoothing_m);
  }
  return sum;
}

void weightedDistanceGradient(const Eigen::Ref<const PlanarSamples>& own_m,
                              const Eigen::Ref<const PlanarSamples>& neighbour_m,
                              const Eigen::Ref<const Eigen::VectorXd>& weights, double smoothing_m,
                              Eigen::Ref<PlanarSamples> gradient) {
  assert(gradient.cols() == own_m.cols());
  for (Eigen::Index k = 0; k < own_m.cols(); ++k) {
    gradient.col(k) =
        weights(k) * smoothDistanceGradient(own_m.col(k), neighbour_m.col(k), smoothing_m);
  }
}

void weightedDistanceHessianBlocks(const Eigen::Ref<const PlanarSamples>& own_m,
                                   const Eigen::Ref<const PlanarSamples>& neighbour_m,
                                   const Eigen::Ref<const Eigen::VectorXd>& weights,
                                   double smoothing_m, Eigen::Ref<PlanarSamples> hessian_blocks) {
  assert(hessian_blocks.cols() == 2 * own_m.cols());
  for (Eigen::Index k = 0; k < own_m.cols(); ++k) {
    hessian_blocks.middleCols<2>(2 * k) =
        weights(k) * smoothDistanceHessian(own_m.col(k), neighbour_m.col(k), smoothing_m);
  }
}

double collisionPotential(const Eigen::Ref<const PlanarSamples>& own_m,
                          const std::vector<NeighbourPotentialTerm>& terms, double smoothing_m) {
  double potential = 0.0;
  for (const NeighbourPotentialTerm& term : terms) {
    if (term.coefficient == 0.0) continue;
    potential += liftedPotential(
        term.coefficient, weightedDistance(own_m, term.positions_m, term.weights, smoothing_m));
  }
  return potential;
}

void collisionPotentialGradient(const Eigen::Ref<const PlanarSamples>& own_m,
                                const std::vector<NeighbourPotentialTerm>& terms,
                                double smoothing_m, Eigen::Ref<PlanarSamples> gradient) {
  assert(gradient.cols() == own_m.cols());
  gradient.setZero();
  for (const NeighbourPotentialTerm& term : terms) {
    if (term.coefficient == 0.0) continue;
    const double scale = liftedPotentialDerivative(
        term.coefficient, weightedDistance(own_m, term.positions_m, term.weights, smoothing_m));
    for (Eigen::Index k = 0; k < own_m.cols(); ++k) {
      gradient.col(k) += (scale * term.weights(k)) *
                         smoothDistanceGradient(own_m.col(k), term.positions_m.col(k), smoothing_m);
    }
  }
}

void collisionPotentialHessian(const Eigen::Ref<const PlanarSamples>& own_m,
                               const std::vector<NeighbourPotentialTerm>& terms, double smoothing_m,
                               Eigen::Ref<Eigen::MatrixXd> hessian, PlanarSamples* workspace) {
  const Eigen::Index sample_count = own_m.cols();
  assert(hessian.rows() == 2 * sample_count && hessian.cols() == 2 * sample_count);
  workspace->resize(2, sample_count);
  hessian.setZero();
  for (const NeighbourPotentialTerm& term : terms) {
    if (term.coefficient == 0.0) continue;
    const double distance_sum =
        weightedDistance(own_m, term.positions_m, term.weights, smoothing_m);
    weightedDistanceGradient(own_m, term.positions_m, term.weights, smoothing_m, *workspace);
    const Eigen::Map<const Eigen::VectorXd> distance_gradient(workspace->data(), 2 * sample_count);
    // Rank-one part from the curvature of 1 / D, then the block diagonal part from D's own.
    hessian.noalias() += liftedPotentialSecondDerivative(term.coefficient, distance_sum) *
                         distance_gradient * distance_gradient.transpose();
    const double first = liftedPotentialDerivative(term.coefficient, distance_sum);
    for (Eigen::Index k = 0; k < sample_count; ++k) {
      hessian.block<2, 2>(2 * k, 2 * k) +=
          (first * term.weights(k)) *
          smoothDistanceHessian(own_m.col(k), term.positions_m.col(k), smoothing_m);
    }
  }
}

}  // namespace dnmpc
