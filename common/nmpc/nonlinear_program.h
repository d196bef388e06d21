// A solver-agnostic nonlinear program (ifopt's split, STYLE.md 1):
//   min f(z)  s.t.  g_l <= g(z) <= g_u,  z_l <= z <= z_u,
// with sparse first and exact second derivatives. The Ipopt adapter only forwards to it.
#pragma once

#include <Eigen/Core>
#include <string>

namespace dnmpc {

struct NlpDimensions {
  int variables = 0;
  int constraints = 0;
  int jacobian_nonzeros = 0;
  int hessian_nonzeros = 0;  // lower triangle of the Lagrangian's Hessian
};

class NonlinearProgram {
 public:
  virtual ~NonlinearProgram() = default;
  virtual NlpDimensions dimensions() const = 0;
  // Bounds; a magnitude >= 1e19 means unbounded.
  virtual void bounds(Eigen::Ref<Eigen::VectorXd> variable_lower,
                      Eigen::Ref<Eigen::VectorXd> variable_upper,
                      Eigen::Ref<Eigen::VectorXd> constraint_lower,
                      Eigen::Ref<Eigen::VectorXd> constraint_upper) const = 0;
  virtual void startingPoint(Eigen::Ref<Eigen::VectorXd> z) const = 0;
  virtual double objective(const Eigen::Ref<const Eigen::VectorXd>& z) = 0;
  virtual void objectiveGradient(const Eigen::Ref<const Eigen::VectorXd>& z,
                                 Eigen::Ref<Eigen::VectorXd> gradient) = 0;
  virtual void constraints(const Eigen::Ref<const Eigen::VectorXd>& z,
                           Eigen::Ref<Eigen::VectorXd> g) = 0;
  // Triplet structure (row, column), fixed for the life of the program.
  virtual void jacobianStructure(Eigen::Ref<Eigen::VectorXi> rows,
                                 Eigen::Ref<Eigen::VectorXi> columns) const = 0;
  virtual void jacobianValues(const Eigen::Ref<const Eigen::VectorXd>& z,
                              Eigen::Ref<Eigen::VectorXd> values) = 0;
  // Lower triangle (row >= column) of objective_factor * Hess f + sum_i multipliers(i) Hess g_i.
  virtual void hessianStructure(Eigen::Ref<Eigen::VectorXi> rows,
                                Eigen::Ref<Eigen::VectorXi> columns) const = 0;
  virtual void hessianValues(const Eigen::Ref<const Eigen::VectorXd>& z, double objective_factor,
                             const Eigen::Ref<const Eigen::VectorXd>& multipliers,
                             Eigen::Ref<Eigen::VectorXd> values) = 0;
};

// Outcome of one solve; a failure is a status, never only a line on stderr (STYLE.md 7).
enum class SolveStatus : int {
  kOptimal = 0,        // converged to the requested tolerance
  kAcceptable = 1,     // converged to the acceptable tolerance
  kMaxIterations = 2,  // iteration limit reached
  kTimeLimit = 3,      // CPU-time budget exceeded
  kInfeasible = 4,     // the solver declared the problem locally infeasible
  kFailed = 5,         // any other solver failure (restoration failure, NaN, ...)
};

const char* toString(SolveStatus status);
inline bool isConverged(SolveStatus status) {
  return status == SolveStatus::kOptimal || status == SolveStatus::kAcceptable;
}

struct SolveResult {
  SolveStatus status = SolveStatus::kFailed;
  int iterations = 0;
  double solve_time_s = 0.0;  // wall time
  double objective = 0.0;
  std::string message;        // the solver's own status name
  int retries = 0;            // solves repeated with a fallback solver (retrying_solver.h)
};

// What a local controller needs from a solver; implemented by the Ipopt adapter.
class NlpSolver {
 public:
  virtual ~NlpSolver() = default;
  // Solves from problem.startingPoint(); *solution gets the final iterate (also on failure).
  virtual SolveResult solve(NonlinearProgram& problem, Eigen::VectorXd* solution) = 0;
};

}  // namespace dnmpc
