#include "common/nmpc/terms/bounds_terms.h"

namespace dnmpc {

BoxBoundsTerm::BoxBoundsTerm(const Vehicle& vehicle, const StageLayout& layout)
    : vehicle_(vehicle), layout_(layout) {}

void BoxBoundsTerm::bounds(Eigen::Ref<Eigen::VectorXd> variable_lower,
                           Eigen::Ref<Eigen::VectorXd> variable_upper, Eigen::Ref<Eigen::VectorXd>,
                           Eigen::Ref<Eigen::VectorXd>) const {
  const BoxBounds& inputs = vehicle_.inputBounds();
  const BoxBounds& states = vehicle_.stateBounds();
  for (int k = 0; k < layout_.horizon; ++k) {
    auto lower = variable_lower.segment(layout_.inputOffset(k), layout_.inputs);
    auto upper = variable_upper.segment(layout_.inputOffset(k), layout_.inputs);
    lower = lower.cwiseMax(inputs.lower);
    upper = upper.cwiseMin(inputs.upper);
  }
  for (int k = 1; k <= layout_.horizon; ++k) {
    auto lower = variable_lower.segment(layout_.stateOffset(k), layout_.states);
    auto upper = variable_upper.segment(layout_.stateOffset(k), layout_.states);
    lower = lower.cwiseMax(states.lower);
    upper = upper.cwiseMin(states.upper);
  }
}

PathConstraintTerm::PathConstraintTerm(const Vehicle& vehicle, const StageLayout& layout)
    : vehicle_(vehicle), layout_(layout), values_(vehicle.pathConstraintCount()) {
  const auto& sparsity = vehicle_.pathConstraintSparsity();
  for (int k = 0; k < layout_.horizon; ++k) {
    for (int i = 0; i < vehicle_.pathConstraintCount(); ++i) {
      if (k == 0 && !sparsity.row(i).tail(layout_.inputs).any()) continue;  // x_0 only
      rows_.emplace_back(k, i);
    }
  }
}

int PathConstraintTerm::variableOf(int k, int column) const {
  if (column >= layout_.states) return layout_.inputOffset(k) + column - layout_.states;
  return k == 0 ? -1 : layout_.stateOffset(k) + column;
}

void PathConstraintTerm::bounds(Eigen::Ref<Eigen::VectorXd>, Eigen::Ref<Eigen::VectorXd>,
                                Eigen::Ref<Eigen::VectorXd> row_lower,
                                Eigen::Ref<Eigen::VectorXd> row_upper) const {
  const BoxBounds& box = vehicle_.pathConstraintBounds();
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    row_lower(firstRow() + static_cast<int>(r)) = box.lower(rows_[r].second);
    row_upper(firstRow() + static_cast<int>(r)) = box.upper(rows_[r].second);
  }
}

void PathConstraintTerm::constraints(const NlpPoint& at, Eigen::Ref<Eigen::VectorXd> rows) const {
  int stage = -1;
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    if (rows_[r].first != stage) {
      stage = rows_[r].first;
      vehicle_.pathConstraintsInto(at.state(stage), at.input(stage), values_, nullptr);
    }
    rows(static_cast<Eigen::Index>(r)) = values_(rows_[r].second);
  }
}

void PathConstraintTerm::jacobianStructure(SparseEntries* entries) const {
  const auto& sparsity = vehicle_.pathConstraintSparsity();
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const auto [k, i] = rows_[r];
    for (int column = 0; column < layout_.stride(); ++column) {
      const int variable = variableOf(k, column);
      if (variable >= 0 && sparsity(i, column)) {
        entries->emplace_back(firstRow() + static_cast<int>(r), variable);
      }
    }
  }
}

void PathConstraintTerm::jacobianValues(const NlpPoint& at, double* values) const {
  const auto& sparsity = vehicle_.pathConstraintSparsity();
  int stage = -1;
  for (const auto& [k, i] : rows_) {
    if (k != stage) {
      stage = k;
      vehicle_.pathConstraintsInto(at.state(k), at.input(k), values_, &jacobian_);
    }
    for (int column = 0; column < layout_.stride(); ++column) {
      if (variableOf(k, column) >= 0 && sparsity(i, column)) *values++ = jacobian_(i, column);
    }
  }
}

void PathConstraintTerm::hessianStructure(SparseEntries* entries) const {
  if (rows_.empty()) return;
  for (int k = 0; k < layout_.horizon; ++k) {
    if (k == 0) {
      addLowerTriangle(layout_.inputOffset(0), layout_.inputs, entries);
    } else {
      addLowerTriangle(layout_.stateOffset(k), layout_.stride(), entries);
    }
  }
}

void PathConstraintTerm::hessianValues(const NlpPoint& at, double,
                                       const Eigen::Ref<const Eigen::VectorXd>& multipliers,
                                       double* values) const {
  if (rows_.empty()) return;
  const int count = vehicle_.pathConstraintCount();
  std::size_t r = 0;
  for (int k = 0; k < layout_.horizon; ++k) {
    weights_.setZero(count);  // sized once: no allocation after the first call
    for (; r < rows_.size() && rows_[r].first == k; ++r) {
      weights_(rows_[r].second) = multipliers(static_cast<Eigen::Index>(r));
    }
    vehicle_.contractedPathHessian(at.state(k), at.input(k), weights_, &hessian_);
    values = k == 0 ? writeLowerTriangle(hessian_.bottomRightCorner(layout_.inputs, layout_.inputs),
                                         values)
                    : writeLowerTriangle(hessian_, values);
  }
}

}  // namespace dnmpc
