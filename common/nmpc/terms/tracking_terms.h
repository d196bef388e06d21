// Quadratic costs: sum_k |x_k - r_k|^2_W over a range of stages (the tracking cost, k = 1..N-1;
// the terminal cost, k = N; a neighbour's term |x_k - w_jk + a_ijk|^2_S) and
// sum_k |u_k - u_ref,k|^2_R over k = 0..N-1.
#pragma once

#include "common/nmpc/terms/nlp_term.h"

namespace dnmpc {

class StateTrackingTerm final : public NlpTerm {
 public:
  // Stages first..last (1 <= first <= last <= N); W symmetric, nx x nx.
  StateTrackingTerm(const char* name, const StageLayout& layout, int first_stage, int last_stage,
                    const Eigen::MatrixXd& weight);
  const char* name() const override { return name_; }

  // Column k is r_k, k = 0..N (columns outside the range are unused).
  void setTargets(const Eigen::MatrixXd& targets);
  const Eigen::MatrixXd& targets() const { return targets_; }

  double objective(const NlpPoint& at) const override;
  void addObjectiveGradient(const NlpPoint& at, Eigen::Ref<Eigen::VectorXd> gradient) const override;
  void hessianStructure(SparseEntries* entries) const override;
  void hessianValues(const NlpPoint& at, double objective_factor,
                     const Eigen::Ref<const Eigen::VectorXd>& multipliers,
                     double* values) const override;

 private:
  const char* name_;
  StageLayout layout_;
  int first_;
  int last_;
  Eigen::MatrixXd weight_;
  Eigen::MatrixXd targets_;
  mutable Eigen::VectorXd error_, weighted_;  // scratch, sized once
  mutable Eigen::MatrixXd block_;
};

class InputTrackingTerm final : public NlpTerm {
 public:
  InputTrackingTerm(const StageLayout& layout, const Eigen::MatrixXd& weight);
  const char* name() const override { return "input tracking"; }

  // Column k is u_ref,k, k = 0..N-1.
  void setReference(const Eigen::MatrixXd& reference);

  double objective(const NlpPoint& at) const override;
  void addObjectiveGradient(const NlpPoint& at, Eigen::Ref<Eigen::VectorXd> gradient) const override;
  void hessianStructure(SparseEntries* entries) const override;
  void hessianValues(const NlpPoint& at, double objective_factor,
                     const Eigen::Ref<const Eigen::VectorXd>& multipliers,
                     double* values) const override;

 private:
  StageLayout layout_;
  Eigen::MatrixXd weight_;
  Eigen::MatrixXd reference_;
  mutable Eigen::VectorXd error_, weighted_;  // scratch, sized once
  mutable Eigen::MatrixXd block_;
};

}  // namespace dnmpc
