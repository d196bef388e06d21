// The paper's collision potential (eq. colav_cost, colav_pot) as a term, in any model's position
// space: the costs it wraps (J, e.g. tracking, input and terminal terms) are minimised as
//   (J + J_0)(1 + Phi),  Phi = sum_j c_j / D_j,  D_j = sum_k lambda_jk d(p_k, q_jk),
// with J lifted into s_J (row s_J - J(z) = 0) and each D_j into its own variable (row
// D_j - sum_k lambda_jk d(p_k, q_jk) = 0), as the hovercraft's problem does
// (local_problem.h), so the product couples only (s_J, D_1..D_m) in the Hessian. The weights
// lambda_jk and coefficients c_j are scheduled from the warm start (common/potential) and held
// during a solve; d is the smoothed distance sqrt(|p - q|^2 + eps^2).
// The wrapped terms must not also be in the program: this term owns their contribution.
#pragma once

#include <vector>

#include "common/nmpc/terms/nlp_term.h"

namespace dnmpc {

struct PotentialNeighbour {
  Eigen::MatrixXd positions_m;  // q_jk, d x (N + 1) at the own sample times
  Eigen::VectorXd weights;      // lambda_jk, N + 1
  double coefficient = 0.0;     // c_j > 0
};

class PotentialTerm final : public NlpTerm {
 public:
  PotentialTerm(const StageLayout& layout, std::vector<int> position_indices,
                std::vector<NlpTerm*> costs, double cost_floor, double smoothing_m);
  const char* name() const override { return "potential"; }

  // The neighbours on collision course of the next solve; a new count changes the shape.
  void setNeighbours(const std::vector<PotentialNeighbour>& neighbours);
  int neighbourCount() const { return static_cast<int>(neighbours_.size()); }
  int costIndex() const { return firstVariable(); }
  int distanceIndex(int j) const { return firstVariable() + 1 + j; }
  // J of the wrapped terms and Phi at a point (Phi from the positions, not the lifted D_j).
  double cost(const NlpPoint& at) const;
  double potential(const NlpPoint& at) const;

  int variableCount() const override { return 1 + neighbourCount(); }
  int rowCount() const override { return 1 + neighbourCount(); }
  void bounds(Eigen::Ref<Eigen::VectorXd> variable_lower, Eigen::Ref<Eigen::VectorXd>,
              Eigen::Ref<Eigen::VectorXd> row_lower,
              Eigen::Ref<Eigen::VectorXd> row_upper) const override;
  void startingPoint(const NlpPoint& start, Eigen::Ref<Eigen::VectorXd> own) const override;
  double objective(const NlpPoint& at) const override;
  void addObjectiveGradient(const NlpPoint& at, Eigen::Ref<Eigen::VectorXd> gradient) const override;
  void constraints(const NlpPoint& at, Eigen::Ref<Eigen::VectorXd> rows) const override;
  void jacobianStructure(SparseEntries* entries) const override;
  void jacobianValues(const NlpPoint& at, double* values) const override;
  void hessianStructure(SparseEntries* entries) const override;
  void hessianValues(const NlpPoint& at, double objective_factor,
                     const Eigen::Ref<const Eigen::VectorXd>& multipliers,
                     double* values) const override;

 private:
  double weightedDistance(const NlpPoint& at, int j) const;  // D_j(p)

  StageLayout layout_;
  std::vector<int> position_;
  std::vector<NlpTerm*> costs_;
  double cost_floor_;
  double smoothing_;
  std::vector<PotentialNeighbour> neighbours_;
  std::vector<int> cost_hessian_counts_;  // entries each wrapped term lists
  mutable Eigen::VectorXd gradient_;      // scratch: J's gradient over the whole z
  mutable Eigen::VectorXd offset_;        // scratch: p_k - q_jk
};

}  // namespace dnmpc
