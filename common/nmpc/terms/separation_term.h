// Separation from nearby agents as half-planes (half-spaces in 3D), in any model's position
// space: for each neighbour j and k = 1..N, n_jk . p_k + s_jk >= lower_jk, with p_k the own
// planned position, n_jk a unit normal pointing away from the neighbour's predicted position
// q_jk, lower_jk = n_jk . q_jk + R_min + margin, and s_jk >= 0 a slack with the exact penalty
// rho_k s_jk (rho falling linearly from ratio x rho at k = 1 to rho at k = N), as the
// hovercraft's constraint mode (local_problem.h). The same rows keep the plan out of static
// obstacles and inside the operating area (common/world/obstacles.h): one "neighbour" per
// obstacle or face, a term of its own named "world".
#pragma once

#include <vector>

#include "common/nmpc/terms/nlp_term.h"

namespace dnmpc {

struct HalfSpaces {
  Eigen::MatrixXd normals;  // d x (N + 1), unit; column 0 unused
  Eigen::VectorXd lower_m;  // N + 1; entry 0 unused
};

class SeparationTerm final : public NlpTerm {
 public:
  // position_indices: the state components of the position (Vehicle's description).
  SeparationTerm(const StageLayout& layout, std::vector<int> position_indices, double penalty,
                 double penalty_ratio, const char* name = "separation");
  const char* name() const override { return name_; }

  // The neighbours of the next solve; a new count changes the program's shape (setTerms again).
  void setConstraints(const std::vector<HalfSpaces>& constraints);
  int neighbourCount() const { return static_cast<int>(constraints_.size()); }
  double penalty(int k) const;  // rho_k, k = 1..N
  int slackIndex(int j, int k) const { return firstVariable() + j * layout_.horizon + (k - 1); }

  int variableCount() const override { return neighbourCount() * layout_.horizon; }
  int rowCount() const override { return neighbourCount() * layout_.horizon; }
  void bounds(Eigen::Ref<Eigen::VectorXd> variable_lower, Eigen::Ref<Eigen::VectorXd>,
              Eigen::Ref<Eigen::VectorXd> row_lower, Eigen::Ref<Eigen::VectorXd>) const override;
  // The slack that makes each row hold at the start.
  void startingPoint(const NlpPoint& start, Eigen::Ref<Eigen::VectorXd> own) const override;
  double objective(const NlpPoint& at) const override;
  void addObjectiveGradient(const NlpPoint& at, Eigen::Ref<Eigen::VectorXd> gradient) const override;
  void constraints(const NlpPoint& at, Eigen::Ref<Eigen::VectorXd> rows) const override;
  void jacobianStructure(SparseEntries* entries) const override;
  void jacobianValues(const NlpPoint& at, double* values) const override;

 private:
  double rowValue(const NlpPoint& at, int j, int k) const;  // n_jk . p_k

  StageLayout layout_;
  std::vector<int> position_;
  double penalty_;
  double ratio_;
  const char* name_;
  std::vector<HalfSpaces> constraints_;
};

}  // namespace dnmpc
