// Ipopt adapter: solves a NonlinearProgram. It only delegates (STYLE.md 1); no Ipopt type is
// visible here. One Ipopt application is created per solver and reused for every solve, and so
// are its algorithm objects while the program keeps its shape (objectBuilds).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/nmpc/nonlinear_program.h"

namespace dnmpc {

// What Ipopt reports after an interior-point iteration (IpoptSettings::on_iteration).
struct IpoptIteration {
  int iteration = 0;       // 0: the starting point, before any step of this solve
  double mu = 0.0;         // barrier parameter of the step that led here
  bool restoration = false;
  int variables = 0;       // the NLP's (Ipopt's KKT has variables + slacks + constraints rows)
  int constraints = 0;     // = the negative eigenvalues Ipopt wants of its KKT matrix
};

struct IpoptSettings {
  double tolerance = 1e-6;             // Ipopt `tol`
  double acceptable_tolerance = 1e-4;  // Ipopt `acceptable_tol`
  int acceptable_iterations = 5;       // Ipopt `acceptable_iter`
  int max_iterations = 100;            // Ipopt `max_iter`; the deterministic budget (lockstep)
  double max_cpu_time_s = 0.0;         // > 0: a solve stops (kTimeLimit) after the iteration in
                                       // which it used this much of its thread's CPU time,
                                       // unless that iterate meets `tol` (as with Ipopt's
                                       // `max_cpu_time`; real-time mode only: a time limit
                                       // makes runs non-deterministic)
  int print_level = 0;                 // Ipopt `print_level`
  // "ldlt": our sparse LDL^T (common/linsolve) via Ipopt's MA27 interface; or any Ipopt
  // `linear_solver` value that this Ipopt has ("mumps").
  std::string linear_solver = "ldlt";
  double zero_pivot_tolerance = 1e-12; // "ldlt" only: a pivot keeping less than this fraction of
                                       // the terms it is computed from counts as zero
  bool warm_start_multipliers = false; // reuse the previous duals (measured: see README)
  double initial_barrier = 1e-3;       // Ipopt `mu_init`: small, since the start is a warm start
  std::string barrier_strategy = "monotone";  // Ipopt `mu_strategy`
  int mumps_scaling = 0;               // Ipopt `mumps_scaling` (0: none; 77: automatic)
  // "ldlt" only, used by makeIpoptSolver: a solve that fails (not converged, not for its time
  // budget) or ends with a non-finite iterate is repeated once with MUMPS.
  bool retry_with_mumps = true;
  // Further Ipopt options as "name=value" (numbers, integers or strings), for experiments.
  std::vector<std::string> extra_options;
  // Called at the end of every interior-point iteration (Ipopt's intermediate callback, from its
  // convergence check), with the barrier parameter the iteration's step was computed with: the
  // KKT factorisations since the previous call belong to that mu. For tools (dnmpc-bench
  // kkt-capture); empty in the agents.
  std::function<void(const IpoptIteration&)> on_iteration;
};

class IpoptSolver final : public NlpSolver {
 public:
  explicit IpoptSolver(const IpoptSettings& settings = IpoptSettings{});
  ~IpoptSolver() override;
  IpoptSolver(const IpoptSolver&) = delete;
  IpoptSolver& operator=(const IpoptSolver&) = delete;

  SolveResult solve(NonlinearProgram& problem, Eigen::VectorXd* solution) override;

  // How many solves built Ipopt's objects anew: the first, each one whose program differs from
  // the one the objects were built for in its sparsity, its pattern of finite, equal and
  // infinite bounds or Ipopt's scaling of it, and each after a solve that ended other than
  // optimal, acceptable or at the iteration limit (a time-out included). The others reuse them
  // (Ipopt's ReOptimizeTNLP with warm_start_same_structure).
  int objectBuilds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The solver the agents use: an IpoptSolver with these settings, wrapped in a RetryingSolver
// whose fallback is the same settings with MUMPS when linear_solver is "ldlt" and
// retry_with_mumps is set. With max_cpu_time_s = B > 0 the retry has B / 2 and is made only
// after a first solve of at most B / 2 (wall time), so a step's two solves stay within B.
std::unique_ptr<NlpSolver> makeIpoptSolver(const IpoptSettings& settings = IpoptSettings{});

}  // namespace dnmpc
