#include "common/terminal/log_det_program.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace dnmpc {
namespace {

// Variables of a symmetric 2 x 2 matrix X = [x0 x1; x1 x2].
AffineSymmetricMatrix symmetricTwoByTwo(double sign, const Eigen::Matrix2d& constant) {
  AffineSymmetricMatrix matrix(2, 3);
  matrix.constant = constant;
  matrix.coefficients[0](0, 0) = sign;
  matrix.coefficients[1](0, 1) = matrix.coefficients[1](1, 0) = sign;
  matrix.coefficients[2](1, 1) = sign;
  return matrix;
}

TEST(LogDetProgram, LargestMatrixBelowABoundIsTheBound) {
  // max log det X  s.t.  B - X > 0: the optimum is X = B.
  Eigen::Matrix2d bound;
  bound << 2.0, 0.5, 0.5, 1.0;
  LogDetProgram program;
  program.variable_count = 3;
  program.linear_cost = Eigen::VectorXd::Zero(3);
  program.objective = symmetricTwoByTwo(1.0, Eigen::Matrix2d::Zero());
  program.constraints = {symmetricTwoByTwo(-1.0, bound)};
  const LogDetResult result = solveLogDetProgram(program, Eigen::Vector3d(0.1, 0.0, 0.1));
  ASSERT_TRUE(result.converged);
  EXPECT_NEAR(result.x(0), 2.0, 1e-6);
  EXPECT_NEAR(result.x(1), 0.5, 1e-6);
  EXPECT_NEAR(result.x(2), 1.0, 1e-6);
  EXPECT_NEAR(result.objective, -std::log(bound.determinant()), 1e-6);
  EXPECT_LT(result.newton_steps, 200);
}

TEST(LogDetProgram, LargestEllipseInAStripIsTheInscribedCircleOfItsWidth) {
  // Ellipse {e' X^-1 e <= 1} inside |e_1| <= 1 and |e_1 + e_2| <= 2 and |e_2| <= 1: support
  // constraints c' X c <= b^2 are linear in X. The largest-area ellipse in the square
  // |e_1|, |e_2| <= 1 alone is the unit circle; the extra strip |e_1 + e_2| <= 2 is inactive
  // for it (support sqrt(2) < 2).
  LogDetProgram program;
  program.variable_count = 3;
  program.linear_cost = Eigen::VectorXd::Zero(3);
  program.objective = symmetricTwoByTwo(1.0, Eigen::Matrix2d::Zero());
  const auto support = [](const Eigen::Vector2d& c, double bound) {
    AffineSymmetricMatrix constraint(1, 3);
    constraint.constant(0, 0) = bound * bound;
    constraint.coefficients[0](0, 0) = -c(0) * c(0);
    constraint.coefficients[1](0, 0) = -2.0 * c(0) * c(1);
    constraint.coefficients[2](0, 0) = -c(1) * c(1);
    return constraint;
  };
  program.constraints = {support(Eigen::Vector2d(1, 0), 1.0), support(Eigen::Vector2d(0, 1), 1.0),
                         support(Eigen::Vector2d(1, 1), 2.0)};
  const LogDetResult result = solveLogDetProgram(program, Eigen::Vector3d(0.1, 0.0, 0.1));
  ASSERT_TRUE(result.converged);
  EXPECT_NEAR(result.x(0), 1.0, 1e-6);
  EXPECT_NEAR(result.x(1), 0.0, 1e-6);
  EXPECT_NEAR(result.x(2), 1.0, 1e-6);
}

TEST(LogDetProgram, RejectsAnInfeasibleStart) {
  LogDetProgram program;
  program.variable_count = 3;
  program.linear_cost = Eigen::VectorXd::Zero(3);
  program.objective = symmetricTwoByTwo(1.0, Eigen::Matrix2d::Zero());
  program.constraints = {symmetricTwoByTwo(-1.0, Eigen::Matrix2d::Identity())};
  EXPECT_THROW(solveLogDetProgram(program, Eigen::Vector3d(2.0, 0.0, 2.0)), std::invalid_argument);
}

}  // namespace
}  // namespace dnmpc
