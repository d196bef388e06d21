// One block of a model-generic NMPC program: a cost, a set of constraint rows, bounds, or any
// mix, that owns its rows, its own variables (slacks) and its derivatives. TermProgram
// (term_program.h) places the terms one after another and sums them; the derivative sweep
// (tests/common/nmpc/terms) checks every term alone and all together.
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "common/nmpc/terms/stage_layout.h"

namespace dnmpc {

// The point a term is evaluated at: the decision vector and the measured x_0.
struct NlpPoint {
  const StageLayout& layout;
  const Eigen::VectorXd& initial_state;
  Eigen::Ref<const Eigen::VectorXd> z;

  Eigen::Ref<const Eigen::VectorXd> state(int k) const {  // k = 0..N
    if (k == 0) return initial_state;
    return z.segment(layout.stateOffset(k), layout.states);
  }
  Eigen::Ref<const Eigen::VectorXd> input(int k) const {  // k = 0..N-1
    return z.segment(layout.inputOffset(k), layout.inputs);
  }
};

using SparseEntries = std::vector<std::pair<int, int>>;  // (row, column)

class NlpTerm {
 public:
  virtual ~NlpTerm() = default;
  virtual const char* name() const = 0;

  virtual int variableCount() const { return 0; }  // own variables, after the stages
  virtual int rowCount() const { return 0; }
  // Where TermProgram put this term's first own variable and first row.
  void place(int first_variable, int first_row) {
    first_variable_ = first_variable;
    first_row_ = first_row;
  }
  int firstVariable() const { return first_variable_; }
  int firstRow() const { return first_row_; }

  // May tighten the bounds of any variable (the stages' boxes) and sets its rows' bounds, all
  // over the whole program's vectors. Bounds start at -+infinity.
  virtual void bounds(Eigen::Ref<Eigen::VectorXd> variable_lower,
                      Eigen::Ref<Eigen::VectorXd> variable_upper,
                      Eigen::Ref<Eigen::VectorXd> row_lower,
                      Eigen::Ref<Eigen::VectorXd> row_upper) const {
    (void)variable_lower, (void)variable_upper, (void)row_lower, (void)row_upper;
  }
  // Starting values of its own variables, given the stages' starting values in `start`.
  virtual void startingPoint(const NlpPoint& start, Eigen::Ref<Eigen::VectorXd> own) const {
    (void)start;
    own.setZero();
  }

  virtual double objective(const NlpPoint&) const { return 0.0; }
  virtual void addObjectiveGradient(const NlpPoint&, Eigen::Ref<Eigen::VectorXd>) const {}
  // Its rows' values, rowCount() of them.
  virtual void constraints(const NlpPoint&, Eigen::Ref<Eigen::VectorXd> rows) const {
    (void)rows;
  }
  // Its rows' Jacobian entries (global row and column), fixed for the term's life, and their
  // values in the same order.
  virtual void jacobianStructure(SparseEntries* entries) const { (void)entries; }
  virtual void jacobianValues(const NlpPoint&, double* values) const { (void)values; }
  // Lower-triangle (row >= column) entries of its part of the Lagrangian's Hessian,
  // objective_factor * its objective + its rows' multipliers; entries may repeat other
  // terms' (TermProgram sums them).
  virtual void hessianStructure(SparseEntries* entries) const { (void)entries; }
  virtual void hessianValues(const NlpPoint&, double objective_factor,
                             const Eigen::Ref<const Eigen::VectorXd>& own_multipliers,
                             double* values) const {
    (void)objective_factor, (void)own_multipliers, (void)values;
  }

 private:
  int first_variable_ = 0;
  int first_row_ = 0;
};

// Appends the lower triangle of the dense block [offset, offset + size)^2, row by row.
inline void addLowerTriangle(int offset, int size, SparseEntries* entries) {
  for (int r = 0; r < size; ++r)
    for (int c = 0; c <= r; ++c) entries->emplace_back(offset + r, offset + c);
}
// Writes the lower triangle of a square block in the order addLowerTriangle lists it.
template <typename Block>
double* writeLowerTriangle(const Block& block, double* values) {
  for (Eigen::Index r = 0; r < block.rows(); ++r)
    for (Eigen::Index c = 0; c <= r; ++c) *values++ = block(r, c);
  return values;
}

}  // namespace dnmpc
