// The model's dynamics as N x nx equality rows, x_{k+1} - F(x_k, u_k) - offset = 0 (multiple
// shooting; offset: the offset-free MPC's disturbance estimate, zero by default).
#pragma once

#include "common/nmpc/terms/nlp_term.h"
#include "common/vehicle/vehicle.h"

namespace dnmpc {

class DynamicsTerm final : public NlpTerm {
 public:
  DynamicsTerm(const Vehicle& vehicle, const StageLayout& layout);
  const char* name() const override { return "dynamics"; }

  void setModelOffset(const Eigen::VectorXd& offset);

  int rowCount() const override { return layout_.horizon * layout_.states; }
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
  const Vehicle& vehicle_;
  StageLayout layout_;
  Eigen::VectorXd offset_;
  mutable Eigen::VectorXd next_;             // scratch, sized once
  mutable Eigen::MatrixXd a_, b_, hessian_;
};

}  // namespace dnmpc
