#include "common/nmpc/terms/potential_term.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dnmpc {

PotentialTerm::PotentialTerm(const StageLayout& layout, std::vector<int> position_indices,
                             std::vector<NlpTerm*> costs, double cost_floor, double smoothing_m)
    : layout_(layout),
      position_(std::move(position_indices)),
      costs_(std::move(costs)),
      cost_floor_(cost_floor),
      smoothing_(smoothing_m),
      offset_(static_cast<Eigen::Index>(position_.size())) {
  if (position_.size() != 2 && position_.size() != 3) {
    throw std::invalid_argument("potential: positions must have 2 or 3 components");
  }
  if (!(cost_floor_ >= 0.0) || !(smoothing_ > 0.0)) {
    throw std::invalid_argument("potential: the cost floor must be >= 0 and the smoothing > 0");
  }
  for (const NlpTerm* cost : costs_) {
    if (cost->rowCount() != 0 || cost->variableCount() != 0) {
      throw std::invalid_argument(std::string("potential: ") + cost->name() +
                                  " has rows or variables of its own; only costs can be wrapped");
    }
    SparseEntries entries;
    cost->hessianStructure(&entries);
    cost_hessian_counts_.push_back(static_cast<int>(entries.size()));
  }
}

void PotentialTerm::setNeighbours(const std::vector<PotentialNeighbour>& neighbours) {
  const int d = static_cast<int>(position_.size());
  for (const PotentialNeighbour& n : neighbours) {
    if (n.positions_m.rows() != d || n.positions_m.cols() != layout_.horizon + 1 ||
        n.weights.size() != layout_.horizon + 1 || !n.positions_m.allFinite() ||
        !n.weights.allFinite() || !(n.coefficient > 0.0)) {
      throw std::invalid_argument("potential: each neighbour needs finite positions " +
                                  std::to_string(d) + " x (N + 1), N + 1 weights and c_j > 0");
    }
  }
  neighbours_ = neighbours;
}

double PotentialTerm::weightedDistance(const NlpPoint& at, int j) const {
  const PotentialNeighbour& n = neighbours_[static_cast<std::size_t>(j)];
  double sum = 0.0;
  for (int k = 0; k <= layout_.horizon; ++k) {
    const auto x = at.state(k);
    for (std::size_t i = 0; i < position_.size(); ++i) {
      offset_(static_cast<Eigen::Index>(i)) = x(position_[i]) - n.positions_m(static_cast<Eigen::Index>(i), k);
    }
    sum += n.weights(k) * std::sqrt(offset_.squaredNorm() + smoothing_ * smoothing_);
  }
  return sum;
}

double PotentialTerm::cost(const NlpPoint& at) const {
  double j = 0.0;
  for (const NlpTerm* c : costs_) j += c->objective(at);
  return j;
}

double PotentialTerm::potential(const NlpPoint& at) const {
  double phi = 0.0;
  for (int j = 0; j < neighbourCount(); ++j) {
    phi += neighbours_[static_cast<std::size_t>(j)].coefficient / weightedDistance(at, j);
  }
  return phi;
}

void PotentialTerm::bounds(Eigen::Ref<Eigen::VectorXd> variable_lower, Eigen::Ref<Eigen::VectorXd>,
                           Eigen::Ref<Eigen::VectorXd> row_lower,
                           Eigen::Ref<Eigen::VectorXd> row_upper) const {
  variable_lower(costIndex()) = 0.0;
  for (int j = 0; j < neighbourCount(); ++j) variable_lower(distanceIndex(j)) = 1e-9;
  row_lower.segment(firstRow(), rowCount()).setZero();
  row_upper.segment(firstRow(), rowCount()).setZero();
}

void PotentialTerm::startingPoint(const NlpPoint& start, Eigen::Ref<Eigen::VectorXd> own) const {
  own(0) = cost(start);
  for (int j = 0; j < neighbourCount(); ++j) own(1 + j) = weightedDistance(start, j);
}

double PotentialTerm::objective(const NlpPoint& at) const {
  double factor = 1.0;
  for (int j = 0; j < neighbourCount(); ++j) {
    factor += neighbours_[static_cast<std::size_t>(j)].coefficient / at.z(distanceIndex(j));
  }
  return (at.z(costIndex()) + cost_floor_) * factor;
}

void PotentialTerm::addObjectiveGradient(const NlpPoint& at,
                                         Eigen::Ref<Eigen::VectorXd> gradient) const {
  const double s = at.z(costIndex()) + cost_floor_;
  double factor = 1.0;
  for (int j = 0; j < neighbourCount(); ++j) {
    const double c = neighbours_[static_cast<std::size_t>(j)].coefficient;
    const double d = at.z(distanceIndex(j));
    factor += c / d;
    gradient(distanceIndex(j)) += -s * c / (d * d);
  }
  gradient(costIndex()) += factor;
}

void PotentialTerm::constraints(const NlpPoint& at, Eigen::Ref<Eigen::VectorXd> rows) const {
  rows(0) = at.z(costIndex()) - cost(at);
  for (int j = 0; j < neighbourCount(); ++j) {
    rows(1 + j) = at.z(distanceIndex(j)) - weightedDistance(at, j);
  }
}

void PotentialTerm::jacobianStructure(SparseEntries* entries) const {
  // The cost row: s_J, then every stage variable (J's gradient is dense over the stages).
  entries->emplace_back(firstRow(), costIndex());
  for (int v = 0; v < layout_.stageVariables(); ++v) entries->emplace_back(firstRow(), v);
  for (int j = 0; j < neighbourCount(); ++j) {
    const int row = firstRow() + 1 + j;
    entries->emplace_back(row, distanceIndex(j));
    for (int k = 1; k <= layout_.horizon; ++k) {
      for (int index : position_) entries->emplace_back(row, layout_.stateOffset(k) + index);
    }
  }
}

void PotentialTerm::jacobianValues(const NlpPoint& at, double* values) const {
  gradient_.setZero(at.z.size());  // sized once per shape
  for (const NlpTerm* c : costs_) c->addObjectiveGradient(at, gradient_);
  *values++ = 1.0;
  for (int v = 0; v < layout_.stageVariables(); ++v) *values++ = -gradient_(v);
  for (int j = 0; j < neighbourCount(); ++j) {
    const PotentialNeighbour& n = neighbours_[static_cast<std::size_t>(j)];
    *values++ = 1.0;
    for (int k = 1; k <= layout_.horizon; ++k) {
      const auto x = at.state(k);
      for (std::size_t i = 0; i < position_.size(); ++i) {
        offset_(static_cast<Eigen::Index>(i)) = x(position_[i]) - n.positions_m(static_cast<Eigen::Index>(i), k);
      }
      const double d = std::sqrt(offset_.squaredNorm() + smoothing_ * smoothing_);
      for (std::size_t i = 0; i < position_.size(); ++i) {
        *values++ = -n.weights(k) * offset_(static_cast<Eigen::Index>(i)) / d;
      }
    }
  }
}

void PotentialTerm::hessianStructure(SparseEntries* entries) const {
  for (const NlpTerm* c : costs_) c->hessianStructure(entries);  // -mu_0 Hess J
  // The distance rows on each stage's position block: lower triangle of the d x d block.
  for (int k = 1; k <= layout_.horizon; ++k) {
    for (std::size_t r = 0; r < position_.size(); ++r) {
      for (std::size_t c = 0; c < position_.size(); ++c) {
        const int row = layout_.stateOffset(k) + position_[r];
        const int column = layout_.stateOffset(k) + position_[c];
        if (row >= column) entries->emplace_back(row, column);
      }
    }
  }
  addLowerTriangle(costIndex(), 1 + neighbourCount(), entries);  // (s_J, D)
}

void PotentialTerm::hessianValues(const NlpPoint& at, double objective_factor,
                                  const Eigen::Ref<const Eigen::VectorXd>& multipliers,
                                  double* values) const {
  // Row s_J - J(z): its Hessian is -Hess J, weighted by the row's multiplier.
  const Eigen::VectorXd none(0);
  for (std::size_t t = 0; t < costs_.size(); ++t) {
    costs_[t]->hessianValues(at, -multipliers(0), none, values);
    values += cost_hessian_counts_[t];
  }
  // Rows D_j - sum_k lambda_k d_k: -mu_j lambda_k (I - u u') / d on each position block.
  const int dim = static_cast<int>(position_.size());
  for (int k = 1; k <= layout_.horizon; ++k) {
    Eigen::Matrix3d block = Eigen::Matrix3d::Zero();
    for (int j = 0; j < neighbourCount(); ++j) {
      const PotentialNeighbour& n = neighbours_[static_cast<std::size_t>(j)];
      const auto x = at.state(k);
      for (int i = 0; i < dim; ++i) offset_(i) = x(position_[i]) - n.positions_m(i, k);
      const double d = std::sqrt(offset_.squaredNorm() + smoothing_ * smoothing_);
      const double scale = -multipliers(1 + j) * n.weights(k);
      for (int r = 0; r < dim; ++r)
        for (int c = 0; c < dim; ++c)
          block(r, c) += scale * ((r == c ? 1.0 : 0.0) / d - offset_(r) * offset_(c) / (d * d * d));
    }
    for (int r = 0; r < dim; ++r)
      for (int c = 0; c < dim; ++c) {
        const int row = layout_.stateOffset(k) + position_[r];
        const int column = layout_.stateOffset(k) + position_[c];
        if (row >= column) *values++ = block(r, c);
      }
  }
  // (s_J, D_1..D_m) block of objective_factor (s_J + J_0)(1 + sum_j c_j / D_j), lower triangle.
  const double s = at.z(costIndex()) + cost_floor_;
  *values++ = 0.0;  // (s_J, s_J)
  for (int j = 0; j < neighbourCount(); ++j) {
    const double c = neighbours_[static_cast<std::size_t>(j)].coefficient;
    const double d = at.z(distanceIndex(j));
    *values++ = -objective_factor * c / (d * d);  // (D_j, s_J)
    for (int i = 0; i < j; ++i) *values++ = 0.0;  // (D_j, D_i)
    *values++ = objective_factor * 2.0 * s * c / (d * d * d);  // (D_j, D_j)
  }
}

}  // namespace dnmpc
