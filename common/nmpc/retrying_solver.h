// A solve that fails with one solver is repeated once with another (IpoptSolver: our LDL^T,
// then MUMPS; makeIpoptSolver in common/ipopt/ipopt_solver.h builds that pair). The retry
// starts from the same starting point; the result is the retry's, with both solves' iterations
// and time and SolveResult::retries counting it. A solve stopped by its CPU-time budget is not
// repeated: in real time the step's time is gone; nor, with retry_within_s > 0, one that took
// longer than that (real time: the retry must fit in what is left of the step's budget).
#pragma once

#include <memory>

#include "common/nmpc/nonlinear_program.h"

namespace dnmpc {

class RetryingSolver final : public NlpSolver {
 public:
  // Throws std::invalid_argument when either is null or retry_within_s < 0 (0: always retry).
  RetryingSolver(std::unique_ptr<NlpSolver> primary, std::unique_ptr<NlpSolver> fallback,
                 double retry_within_s = 0.0);

  SolveResult solve(NonlinearProgram& problem, Eigen::VectorXd* solution) override;

 private:
  std::unique_ptr<NlpSolver> primary_;
  std::unique_ptr<NlpSolver> fallback_;
  double retry_within_s_;
};

}  // namespace dnmpc
