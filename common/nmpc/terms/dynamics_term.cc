#include "common/nmpc/terms/dynamics_term.h"

#include <stdexcept>
#include <string>

namespace dnmpc {

DynamicsTerm::DynamicsTerm(const Vehicle& vehicle, const StageLayout& layout)
    : vehicle_(vehicle),
      layout_(layout),
      offset_(Eigen::VectorXd::Zero(layout.states)),
      next_(layout.states) {}

void DynamicsTerm::setModelOffset(const Eigen::VectorXd& offset) {
  if (offset.size() != layout_.states || !offset.allFinite()) {
    throw std::invalid_argument("dynamics: the model offset must be " +
                                std::to_string(layout_.states) + " finite values");
  }
  offset_ = offset;
}

void DynamicsTerm::bounds(Eigen::Ref<Eigen::VectorXd>, Eigen::Ref<Eigen::VectorXd>,
                          Eigen::Ref<Eigen::VectorXd> row_lower,
                          Eigen::Ref<Eigen::VectorXd> row_upper) const {
  row_lower.segment(firstRow(), rowCount()).setZero();
  row_upper.segment(firstRow(), rowCount()).setZero();
}

void DynamicsTerm::constraints(const NlpPoint& at, Eigen::Ref<Eigen::VectorXd> rows) const {
  const int nx = layout_.states;
  for (int k = 0; k < layout_.horizon; ++k) {
    vehicle_.integrateInto(at.state(k), at.input(k), vehicle_.sampleTime(), next_);
    rows.segment(k * nx, nx) = at.state(k + 1) - next_ - offset_;
  }
}

void DynamicsTerm::jacobianStructure(SparseEntries* entries) const {
  const int nx = layout_.states;
  const int nu = layout_.inputs;
  for (int k = 0; k < layout_.horizon; ++k) {
    const int row = firstRow() + k * nx;
    for (int i = 0; i < nx; ++i) entries->emplace_back(row + i, layout_.stateOffset(k + 1) + i);
    if (k >= 1) {
      for (int i = 0; i < nx; ++i)
        for (int c = 0; c < nx; ++c) entries->emplace_back(row + i, layout_.stateOffset(k) + c);
    }
    for (int i = 0; i < nx; ++i)
      for (int c = 0; c < nu; ++c) entries->emplace_back(row + i, layout_.inputOffset(k) + c);
  }
}

void DynamicsTerm::jacobianValues(const NlpPoint& at, double* values) const {
  const int nx = layout_.states;
  const int nu = layout_.inputs;
  for (int k = 0; k < layout_.horizon; ++k) {
    vehicle_.stepInto(at.state(k), at.input(k), next_, &a_, &b_);
    for (int i = 0; i < nx; ++i) *values++ = 1.0;
    if (k >= 1) {
      for (int i = 0; i < nx; ++i)
        for (int c = 0; c < nx; ++c) *values++ = -a_(i, c);
    }
    for (int i = 0; i < nx; ++i)
      for (int c = 0; c < nu; ++c) *values++ = -b_(i, c);
  }
}

void DynamicsTerm::hessianStructure(SparseEntries* entries) const {
  addLowerTriangle(layout_.inputOffset(0), layout_.inputs, entries);  // x_0 is fixed
  for (int k = 1; k < layout_.horizon; ++k) {
    addLowerTriangle(layout_.stateOffset(k), layout_.stride(), entries);  // (x_k, u_k)
  }
}

void DynamicsTerm::hessianValues(const NlpPoint& at, double,
                                 const Eigen::Ref<const Eigen::VectorXd>& multipliers,
                                 double* values) const {
  const int nx = layout_.states;
  const int nu = layout_.inputs;
  for (int k = 0; k < layout_.horizon; ++k) {
    // Row block k is x_{k+1} - F(x_k, u_k): its Hessian is -sum_i lambda_i F_i''.
    vehicle_.contractedStepHessian(at.state(k), at.input(k), multipliers.segment(k * nx, nx),
                                   &hessian_);
    hessian_ *= -1.0;
    values = k == 0 ? writeLowerTriangle(hessian_.bottomRightCorner(nu, nu), values)
                    : writeLowerTriangle(hessian_, values);
  }
}

}  // namespace dnmpc
