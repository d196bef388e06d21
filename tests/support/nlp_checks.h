// The derivative checks every NonlinearProgram's sweep makes (STYLE.md 6): its sparse Jacobian
// and Hessian as dense matrices, each entry listed once, the Hessian's in the lower triangle.
#pragma once

#include <gtest/gtest.h>

#include <set>
#include <utility>

#include "common/nmpc/nonlinear_program.h"

namespace dnmpc::testing {

inline Eigen::MatrixXd denseJacobian(NonlinearProgram& program, const Eigen::VectorXd& z) {
  const NlpDimensions dims = program.dimensions();
  Eigen::VectorXi rows(dims.jacobian_nonzeros), cols(dims.jacobian_nonzeros);
  Eigen::VectorXd values(dims.jacobian_nonzeros);
  program.jacobianStructure(rows, cols);
  program.jacobianValues(z, values);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(dims.constraints, dims.variables);
  for (int i = 0; i < dims.jacobian_nonzeros; ++i) dense(rows(i), cols(i)) += values(i);
  return dense;
}

// Fails the current test when an entry of the Jacobian's structure repeats.
inline void expectJacobianEntriesOnce(NonlinearProgram& program) {
  const NlpDimensions dims = program.dimensions();
  Eigen::VectorXi rows(dims.jacobian_nonzeros), cols(dims.jacobian_nonzeros);
  program.jacobianStructure(rows, cols);
  std::set<std::pair<int, int>> seen;
  for (int i = 0; i < dims.jacobian_nonzeros; ++i) {
    EXPECT_TRUE(seen.insert({rows(i), cols(i)}).second) << rows(i) << "," << cols(i);
  }
}

// The Lagrangian's Hessian from hessianValues as a symmetric dense matrix; fails the current
// test on an entry above the diagonal or listed twice.
inline Eigen::MatrixXd denseLagrangianHessian(NonlinearProgram& program, const Eigen::VectorXd& z,
                                              double objective_factor,
                                              const Eigen::VectorXd& multipliers) {
  const NlpDimensions dims = program.dimensions();
  Eigen::VectorXi rows(dims.hessian_nonzeros), cols(dims.hessian_nonzeros);
  Eigen::VectorXd values(dims.hessian_nonzeros);
  program.hessianStructure(rows, cols);
  program.hessianValues(z, objective_factor, multipliers, values);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(dims.variables, dims.variables);
  std::set<std::pair<int, int>> seen;
  for (int i = 0; i < dims.hessian_nonzeros; ++i) {
    EXPECT_GE(rows(i), cols(i)) << "lower triangle only";
    EXPECT_TRUE(seen.insert({rows(i), cols(i)}).second);
    dense(rows(i), cols(i)) += values(i);
    if (rows(i) != cols(i)) dense(cols(i), rows(i)) += values(i);
  }
  return dense;
}

}  // namespace dnmpc::testing
