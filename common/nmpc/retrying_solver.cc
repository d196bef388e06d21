#include "common/nmpc/retrying_solver.h"

#include <stdexcept>
#include <utility>

namespace dnmpc {

RetryingSolver::RetryingSolver(std::unique_ptr<NlpSolver> primary,
                               std::unique_ptr<NlpSolver> fallback, double retry_within_s)
    : primary_(std::move(primary)),
      fallback_(std::move(fallback)),
      retry_within_s_(retry_within_s) {
  if (!primary_ || !fallback_) {
    throw std::invalid_argument("RetryingSolver: both solvers are required");
  }
  if (!(retry_within_s_ >= 0.0)) {
    throw std::invalid_argument("RetryingSolver: retry_within_s must be >= 0");
  }
}

SolveResult RetryingSolver::solve(NonlinearProgram& problem, Eigen::VectorXd* solution) {
  const SolveResult first = primary_->solve(problem, solution);
  if ((isConverged(first.status) && solution->allFinite()) ||
      first.status == SolveStatus::kTimeLimit ||
      (retry_within_s_ > 0.0 && first.solve_time_s > retry_within_s_)) {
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
