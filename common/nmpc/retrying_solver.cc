#include "common/nmpc/retrying_solver.h"

#include <stdexcept>
#include <utility>

namespace dnmpc {

RetryingSolver::RetryingSolver(std::unique_ptr<NlpSolver> primary,
                               std::unique_ptr<NlpSolver> fallback)
    : primary_(std::move(primary)), fallback_(std::move(fallback)) {
  if (!primary_ || !fallback_) {
    throw std::invalid_argument("RetryingSolver: both solvers are required");
  }
}

SolveResult RetryingSolver::solve(NonlinearProgram& problem, Eigen::VectorXd* solution) {
  const SolveResult first = primary_->solve(problem, solution);
  if ((isConverged(first.status) && solution->allFinite()) ||
      first.status == SolveStatus::kTimeLimit) {
    return first;
  }
  SolveResult second = fallback_->solve(problem, solution);
  second.iterations += first.iterations;
  second.solve_time_s += first.solve_time_s;
  second.retries += first.retries + 1;
  second.message = second.message + " (retried after " + first.message + ")";
  return second;
}

}  // namespace dnmpc
