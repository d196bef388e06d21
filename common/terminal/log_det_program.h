// A small determinant-maximisation solver (Vandenberghe, Boyd and Wu 1998):
//   minimise c' x - log det G(x)   subject to F_j(x) > 0,
// with G and F_j affine symmetric matrix functions of x in R^n. Primal barrier method: for
// t = t0, mu t0, ... minimise t (c' x - log det G) - sum_j log det F_j by damped Newton steps,
// with the analytic derivatives of log det F: gradient -tr(F^-1 F_i), Hessian
// tr(F^-1 F_i F^-1 F_k), both through S_i = L^-1 F_i L^-T with F = L L'. The barrier is
// self-concordant (t >= 1), so the damped Newton step 1 / (1 + decrement) needs no line search
// on values. The central point at t is (sum_j size F_j) / t from optimal. Deterministic; meant for
// offline design of a few dozen variables (dense matrices).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace dnmpc {

// F(x) = constant + sum_i x_i coefficients[i] (all symmetric, same size).
struct AffineSymmetricMatrix {
  Eigen::MatrixXd constant;
  std::vector<Eigen::MatrixXd> coefficients;  // one per variable; zero matrices allowed

  AffineSymmetricMatrix() = default;
  AffineSymmetricMatrix(int size, int variable_count);
  Eigen::MatrixXd evaluate(const Eigen::Ref<const Eigen::VectorXd>& x) const;
};

struct LogDetProgram {
  int variable_count = 0;
  Eigen::VectorXd linear_cost;                     // c (size n)
  AffineSymmetricMatrix objective;                 // G(x) > 0
  std::vector<AffineSymmetricMatrix> constraints;  // F_j(x) > 0
};

struct LogDetSettings {
  double gap_tolerance = 1e-7;         // stop when sum_j size F_j / t is below this
  double initial_barrier = 1.0;        // t0
  double barrier_growth = 20.0;        // mu
  double centering_tolerance = 1e-10;  // Newton decrement^2 / 2 that ends a centering
  int max_centering_steps = 50;        // per value of t
  int max_newton_steps = 1000;
};

struct LogDetResult {
  Eigen::VectorXd x;
  double objective = 0.0;  // c' x - log det G(x)
  double gap_bound = 0.0;  // sum_j size F_j / t at the last centre
  int newton_steps = 0;
  bool converged = false;
};

// start must be strictly feasible (G and every F_j positive definite); throws
// std::invalid_argument otherwise.
LogDetResult solveLogDetProgram(const LogDetProgram& program, const Eigen::VectorXd& start,
                                const LogDetSettings& settings = LogDetSettings());

}  // namespace dnmpc
