#include "common/nmpc/terms/separation_term.h"

#include <stdexcept>
#include <string>

namespace dnmpc {

SeparationTerm::SeparationTerm(const StageLayout& layout, std::vector<int> position_indices,
                               double penalty, double penalty_ratio, const char* name)
    : layout_(layout), position_(std::move(position_indices)), penalty_(penalty),
      ratio_(penalty_ratio), name_(name) {
  if (!(penalty_ > 0.0) || !(ratio_ >= 1.0)) {
    throw std::invalid_argument("separation: the penalty must be > 0 and its ratio >= 1");
  }
}

void SeparationTerm::setConstraints(const std::vector<HalfSpaces>& constraints) {
  const int d = static_cast<int>(position_.size());
  for (const HalfSpaces& c : constraints) {
    if (c.normals.rows() != d || c.normals.cols() != layout_.horizon + 1 ||
        c.lower_m.size() != layout_.horizon + 1 || !c.normals.allFinite() ||
        !c.lower_m.allFinite()) {
      throw std::invalid_argument("separation: each neighbour needs finite normals of " +
                                  std::to_string(d) + " x (N + 1) and N + 1 lower bounds");
    }
  }
  constraints_ = constraints;
}

double SeparationTerm::penalty(int k) const {
  const int n = layout_.horizon;
  const double weight = n > 1 ? static_cast<double>(n - k) / (n - 1) : 1.0;
  return penalty_ * (1.0 + (ratio_ - 1.0) * weight);
}

double SeparationTerm::rowValue(const NlpPoint& at, int j, int k) const {
  const auto x = at.state(k);
  double value = 0.0;
  for (std::size_t i = 0; i < position_.size(); ++i) {
    value += constraints_[j].normals(static_cast<Eigen::Index>(i), k) * x(position_[i]);
  }
  return value;
}

void SeparationTerm::bounds(Eigen::Ref<Eigen::VectorXd> variable_lower, Eigen::Ref<Eigen::VectorXd>,
                            Eigen::Ref<Eigen::VectorXd> row_lower,
                            Eigen::Ref<Eigen::VectorXd>) const {
  for (int j = 0; j < neighbourCount(); ++j) {
    for (int k = 1; k <= layout_.horizon; ++k) {
      variable_lower(slackIndex(j, k)) = 0.0;
      row_lower(firstRow() + j * layout_.horizon + (k - 1)) = constraints_[j].lower_m(k);
    }
  }
}

void SeparationTerm::startingPoint(const NlpPoint& start, Eigen::Ref<Eigen::VectorXd> own) const {
  for (int j = 0; j < neighbourCount(); ++j) {
    for (int k = 1; k <= layout_.horizon; ++k) {
      const double need = constraints_[j].lower_m(k) - rowValue(start, j, k);
      own(j * layout_.horizon + (k - 1)) = std::max(0.0, need) + 1e-6;
    }
  }
}

double SeparationTerm::objective(const NlpPoint& at) const {
  double f = 0.0;
  for (int j = 0; j < neighbourCount(); ++j)
    for (int k = 1; k <= layout_.horizon; ++k) f += penalty(k) * at.z(slackIndex(j, k));
  return f;
}

void SeparationTerm::addObjectiveGradient(const NlpPoint&, Eigen::Ref<Eigen::VectorXd> gradient) const {
  for (int j = 0; j < neighbourCount(); ++j)
    for (int k = 1; k <= layout_.horizon; ++k) gradient(slackIndex(j, k)) += penalty(k);
}

void SeparationTerm::constraints(const NlpPoint& at, Eigen::Ref<Eigen::VectorXd> rows) const {
  for (int j = 0; j < neighbourCount(); ++j) {
    for (int k = 1; k <= layout_.horizon; ++k) {
      rows(j * layout_.horizon + (k - 1)) = rowValue(at, j, k) + at.z(slackIndex(j, k));
    }
  }
}

void SeparationTerm::jacobianStructure(SparseEntries* entries) const {
  for (int j = 0; j < neighbourCount(); ++j) {
    for (int k = 1; k <= layout_.horizon; ++k) {
      const int row = firstRow() + j * layout_.horizon + (k - 1);
      for (int index : position_) entries->emplace_back(row, layout_.stateOffset(k) + index);
      entries->emplace_back(row, slackIndex(j, k));
    }
  }
}

void SeparationTerm::jacobianValues(const NlpPoint&, double* values) const {
  for (int j = 0; j < neighbourCount(); ++j) {
    for (int k = 1; k <= layout_.horizon; ++k) {
      for (std::size_t i = 0; i < position_.size(); ++i) {
        *values++ = constraints_[j].normals(static_cast<Eigen::Index>(i), k);
      }
      *values++ = 1.0;
    }
  }
}

}  // namespace dnmpc
