// A model-generic NMPC program as a list of terms (nlp_term.h) over one stage layout: the
// NonlinearProgram the Ipopt adapter solves. Each term owns its slice; this class only places
// them, concatenates their rows and Jacobians and sums their objectives, gradients and Hessian
// entries (entries that several terms share are merged once, when the terms are set).
#pragma once

#include <vector>

#include "common/nmpc/nonlinear_program.h"
#include "common/nmpc/terms/nlp_term.h"

namespace dnmpc {

class TermProgram final : public NonlinearProgram {
 public:
  explicit TermProgram(const StageLayout& layout);

  // The terms of the next solves, in order (not owned; they must outlive the solves). Places
  // them and builds the merged structure: allocation happens here only.
  void setTerms(const std::vector<NlpTerm*>& terms);
  // x_0 and the stages' starting values (stageVariables() long); the terms' own variables
  // start where each term says.
  void setStart(const Eigen::VectorXd& initial_state, const Eigen::VectorXd& stage_start);

  const StageLayout& layout() const { return layout_; }
  const std::vector<NlpTerm*>& terms() const { return terms_; }
  NlpPoint point(const Eigen::Ref<const Eigen::VectorXd>& z) const {
    return NlpPoint{layout_, initial_state_, z};
  }

  NlpDimensions dimensions() const override { return dimensions_; }
  void bounds(Eigen::Ref<Eigen::VectorXd> variable_lower, Eigen::Ref<Eigen::VectorXd> variable_upper,
              Eigen::Ref<Eigen::VectorXd> constraint_lower,
              Eigen::Ref<Eigen::VectorXd> constraint_upper) const override;
  void startingPoint(Eigen::Ref<Eigen::VectorXd> z) const override { z = start_; }
  double objective(const Eigen::Ref<const Eigen::VectorXd>& z) override;
  void objectiveGradient(const Eigen::Ref<const Eigen::VectorXd>& z,
                         Eigen::Ref<Eigen::VectorXd> gradient) override;
  void constraints(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::VectorXd> g) override;
  void jacobianStructure(Eigen::Ref<Eigen::VectorXi> rows,
                         Eigen::Ref<Eigen::VectorXi> columns) const override;
  void jacobianValues(const Eigen::Ref<const Eigen::VectorXd>& z,
                      Eigen::Ref<Eigen::VectorXd> values) override;
  void hessianStructure(Eigen::Ref<Eigen::VectorXi> rows,
                        Eigen::Ref<Eigen::VectorXi> columns) const override;
  void hessianValues(const Eigen::Ref<const Eigen::VectorXd>& z, double objective_factor,
                     const Eigen::Ref<const Eigen::VectorXd>& multipliers,
                     Eigen::Ref<Eigen::VectorXd> values) override;

 private:
  StageLayout layout_;
  std::vector<NlpTerm*> terms_;
  NlpDimensions dimensions_;
  Eigen::VectorXd initial_state_;
  Eigen::VectorXd start_;
  SparseEntries jacobian_;                 // every term's entries, in term order
  std::vector<int> jacobian_count_;        // per term
  SparseEntries hessian_;                  // merged entries
  std::vector<std::vector<int>> hessian_slot_;  // per term: its entries' places in hessian_
  std::vector<double> scratch_;            // one term's Hessian values
};

}  // namespace dnmpc
