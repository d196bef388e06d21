// The model's limits as terms: its boxes on every stage's inputs and states (variable bounds,
// no rows), and its path constraints lower <= c(x_k, u_k) <= upper as rows, k = 0..N-1 (at
// k = 0 only the rows that depend on u_0: x_0 is the measurement).
#pragma once

#include <utility>
#include <vector>

#include "common/nmpc/terms/nlp_term.h"
#include "common/vehicle/vehicle.h"

namespace dnmpc {

class BoxBoundsTerm final : public NlpTerm {
 public:
  BoxBoundsTerm(const Vehicle& vehicle, const StageLayout& layout);
  const char* name() const override { return "box bounds"; }
  void bounds(Eigen::Ref<Eigen::VectorXd> variable_lower, Eigen::Ref<Eigen::VectorXd> variable_upper,
              Eigen::Ref<Eigen::VectorXd>, Eigen::Ref<Eigen::VectorXd>) const override;

 private:
  const Vehicle& vehicle_;
  StageLayout layout_;
};

class PathConstraintTerm final : public NlpTerm {
 public:
  PathConstraintTerm(const Vehicle& vehicle, const StageLayout& layout);
  const char* name() const override { return "path constraints"; }

  int rowCount() const override { return static_cast<int>(rows_.size()); }
  void bounds(Eigen::Ref<Eigen::VectorXd>, Eigen::Ref<Eigen::VectorXd>,
              Eigen::Ref<Eigen::VectorXd> row_lower,
              Eigen::Ref<Eigen::VectorXd> row_upper) const override;
  void constraints(const NlpPoint& at, Eigen::Ref<Eigen::VectorXd> rows) const override;
  void jacobianStructure(SparseEntries* entries) const override;
  void jacobianValues(const NlpPoint& at, double* values) const override;
  void hessianStructure(SparseEntries* entries) const override;
  void hessianValues(const NlpPoint& at, double objective_factor,
                     const Eigen::Ref<const Eigen::VectorXd>& multipliers,
                     double* values) const override;

 private:
  // The columns of z that stage k's (x_k, u_k) entry `column` of dc/dz is, or -1 (x_0).
  int variableOf(int k, int column) const;

  const Vehicle& vehicle_;
  StageLayout layout_;
  std::vector<std::pair<int, int>> rows_;  // (stage, path constraint) per row
  mutable Eigen::VectorXd values_, weights_;  // scratch
  mutable Eigen::MatrixXd jacobian_, hessian_;
};

}  // namespace dnmpc
