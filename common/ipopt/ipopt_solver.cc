#include "common/ipopt/ipopt_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpIpoptCalculatedQuantities.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <IpUtils.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/ipopt/ipopt_clock.h"
#include "common/ipopt/ma27_compatible.h"
#include "common/nmpc/retrying_solver.h"

namespace dnmpc {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Forwards every Ipopt callback to the NonlinearProgram; adds nothing (STYLE.md 1).
class ProgramAdapter final : public Ipopt::TNLP {
 public:
  // Duals of the previous solve, reused as the next starting duals when sizes match.
  struct Duals {
    Eigen::VectorXd constraints;
    Eigen::VectorXd lower_bounds;
    Eigen::VectorXd upper_bounds;
  };

  // cpu_budget_s > 0: the solve stops (timedOut()) at the end of the first iteration after it
  // has used that much of its thread's CPU time, unless that iterate meets Ipopt's tolerance
  // `tol` (Ipopt's own max_cpu_time also lets a converged iterate win: it checks the time after
  // the convergence test). Ipopt's own max_cpu_time cannot be used with kept objects: Ipopt 3.11
  // takes its start time once, in the first solve (IpoptData's cpu_time_start_ is set only while
  // it is -1), so from then on it would count every solve since.
  ProgramAdapter(Duals* duals, bool use_duals, double cpu_budget_s, double tolerance,
                 const std::function<void(const IpoptIteration&)>& on_iteration)
      : duals_(duals),
        use_duals_(use_duals),
        cpu_budget_s_(cpu_budget_s),
        tolerance_(tolerance),
        on_iteration_(on_iteration) {}

  // The program and solution of the next solve, which starts now. Ipopt's ReOptimizeTNLP needs
  // the same TNLP object again, so one adapter serves every solve of one sparsity structure.
  void bind(NonlinearProgram& program, Eigen::VectorXd* solution) {
    program_ = &program;
    dimensions_ = program.dimensions();
    solution_ = solution;
    timed_out_ = false;
    cpu_start_s_ = ipoptThreadCpuTime_s();
  }
  bool timedOut() const { return timed_out_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = dimensions_.variables;
    m = dimensions_.constraints;
    nnz_jac_g = dimensions_.jacobian_nonzeros;
    nnz_h_lag = dimensions_.hessian_nonzeros;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    program_->bounds(Eigen::Map<Eigen::VectorXd>(x_l, n), Eigen::Map<Eigen::VectorXd>(x_u, n),
                     Eigen::Map<Eigen::VectorXd>(g_l, m), Eigen::Map<Eigen::VectorXd>(g_u, m));
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_l, Number* z_u,
                          Index m, bool init_lambda, Number* lambda) override {
    if (init_x) program_->startingPoint(Eigen::Map<Eigen::VectorXd>(x, n));
    const bool reuse = use_duals_ && duals_->constraints.size() == m &&
                       duals_->lower_bounds.size() == n;
    if (init_z) {
      Eigen::Map<Eigen::VectorXd> lower(z_l, n), upper(z_u, n);
      if (reuse) {
        lower = duals_->lower_bounds;
        upper = duals_->upper_bounds;
      } else {
        lower.setZero();
        upper.setZero();
      }
    }
    if (init_lambda) {
      Eigen::Map<Eigen::VectorXd> map(lambda, m);
      if (reuse) {
        map = duals_->constraints;
      } else {
        map.setZero();
      }
    }
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    obj_value = program_->objective(Eigen::Map<const Eigen::VectorXd>(x, n));
    return std::isfinite(obj_value);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    program_->objectiveGradient(Eigen::Map<const Eigen::VectorXd>(x, n),
                                Eigen::Map<Eigen::VectorXd>(grad_f, n));
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    program_->constraints(Eigen::Map<const Eigen::VectorXd>(x, n),
                          Eigen::Map<Eigen::VectorXd>(g, m));
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index, Index nele_jac, Index* i_row,
                  Index* j_col, Number* values) override {
    if (values == nullptr) {
      program_->jacobianStructure(Eigen::Map<Eigen::VectorXi>(i_row, nele_jac),
                                  Eigen::Map<Eigen::VectorXi>(j_col, nele_jac));
    } else {
      program_->jacobianValues(Eigen::Map<const Eigen::VectorXd>(x, n),
                               Eigen::Map<Eigen::VectorXd>(values, nele_jac));
    }
    return true;
  }
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index m, const Number* lambda,
              bool, Index nele_hess, Index* i_row, Index* j_col, Number* values) override {
    if (values == nullptr) {
      program_->hessianStructure(Eigen::Map<Eigen::VectorXi>(i_row, nele_hess),
                                 Eigen::Map<Eigen::VectorXi>(j_col, nele_hess));
    } else {
      program_->hessianValues(Eigen::Map<const Eigen::VectorXd>(x, n), obj_factor,
                              Eigen::Map<const Eigen::VectorXd>(lambda, m),
                              Eigen::Map<Eigen::VectorXd>(values, nele_hess));
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_l,
                         const Number* z_u, Index m, const Number*, const Number* lambda, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    *solution_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    duals_->constraints = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    duals_->lower_bounds = Eigen::Map<const Eigen::VectorXd>(z_l, n);
    duals_->upper_bounds = Eigen::Map<const Eigen::VectorXd>(z_u, n);
  }
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number, Number, Number,
                             Number mu, Number, Number, Number, Number, Index,
                             const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities* quantities) override {
    if (on_iteration_) {
      IpoptIteration report;
      report.iteration = iter;
      report.mu = mu;
      report.restoration = mode == Ipopt::RestorationPhaseMode;
      report.variables = dimensions_.variables;
      report.constraints = dimensions_.constraints;
      on_iteration_(report);
    }
    if (cpu_budget_s_ > 0.0 && ipoptThreadCpuTime_s() - cpu_start_s_ >= cpu_budget_s_) {
      const bool converged = mode == Ipopt::RegularMode && quantities != nullptr &&
                             quantities->curr_nlp_error() <= tolerance_;
      if (converged) return true;  // Ipopt ends it as optimal in this same check
      timed_out_ = true;
      return false;  // Ipopt stops with User_Requested_Stop
    }
    return true;
  }

 private:
  NonlinearProgram* program_ = nullptr;
  NlpDimensions dimensions_;
  Eigen::VectorXd* solution_ = nullptr;
  Duals* duals_;
  bool use_duals_;
  double cpu_budget_s_;
  double tolerance_;
  double cpu_start_s_ = 0.0;
  bool timed_out_ = false;
  const std::function<void(const IpoptIteration&)>& on_iteration_;
};

SolveStatus toStatus(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return SolveStatus::kOptimal;
    case Ipopt::Solved_To_Acceptable_Level: return SolveStatus::kAcceptable;
    case Ipopt::Maximum_Iterations_Exceeded: return SolveStatus::kMaxIterations;
    case Ipopt::Maximum_CpuTime_Exceeded: return SolveStatus::kTimeLimit;
    case Ipopt::Infeasible_Problem_Detected: return SolveStatus::kInfeasible;
    default: return SolveStatus::kFailed;
  }
}

const char* ipoptStatusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    default: return "Ipopt_Internal_Error";
  }
}

// What Ipopt keeps of a program between solves with warm_start_same_structure (its
// OrigIpoptNLP and TNLPAdapter): the sparsity, which variables and constraints have finite,
// equal or no bounds (fixed variables and equality constraints are split off once), and the
// NLP scaling, determined once from the gradients at the starting point. Two programs that
// agree in all of it, scaling included, are solved by the kept objects exactly as by new ones
// (paper_weak's closed loop is byte-identical either way; docs/measurements/
// 2026-12-22-solver-cost.md).
struct KeptStructure {
  NlpDimensions dimensions;
  Eigen::VectorXi jacobian_rows, jacobian_columns, hessian_rows, hessian_columns;
  std::vector<std::uint8_t> variable_bounds, constraint_bounds;  // boundPattern
  // Ipopt's scaling of this program: the objective's factor, and whether it scales no
  // constraint; known = false when it cannot be predicted (then the objects are built again).
  bool scaling_known = false;
  double objective_scale = 1.0;

  static std::uint8_t boundPattern(double lower, double upper) {
    constexpr double kInfinity = 1e19;  // Ipopt's nlp_lower/upper_bound_inf
    return static_cast<std::uint8_t>((lower > -kInfinity ? 1 : 0) | (upper < kInfinity ? 2 : 0) |
                                     (lower == upper ? 4 : 0));
  }

  // max_gradient < 0: every program counts as scaled (a scaling Ipopt always applies).
  void read(NonlinearProgram& program, double max_gradient) {
    dimensions = program.dimensions();
    const int n = dimensions.variables;
    const int m = dimensions.constraints;
    jacobian_rows.resize(dimensions.jacobian_nonzeros);
    jacobian_columns.resize(dimensions.jacobian_nonzeros);
    hessian_rows.resize(dimensions.hessian_nonzeros);
    hessian_columns.resize(dimensions.hessian_nonzeros);
    program.jacobianStructure(jacobian_rows, jacobian_columns);
    program.hessianStructure(hessian_rows, hessian_columns);
    lower_.resize(n);
    upper_.resize(n);
    constraint_lower_.resize(m);
    constraint_upper_.resize(m);
    program.bounds(lower_, upper_, constraint_lower_, constraint_upper_);
    variable_bounds.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) variable_bounds[i] = boundPattern(lower_(i), upper_(i));
    constraint_bounds.resize(static_cast<std::size_t>(m));
    for (int i = 0; i < m; ++i) {
      constraint_bounds[i] = boundPattern(constraint_lower_(i), constraint_upper_(i));
    }
    scaling_known = false;
    if (max_gradient < 0.0) return;
    // Ipopt's gradient-based scaling (3.11, GradientScaling) from the starting point z0: the
    // objective's factor is max_gradient / max |grad f(z0)| where that is < 1 (else 1), and a
    // constraint row is scaled when its largest Jacobian entry at z0 exceeds max_gradient.
    // Here the objective's gradient peaks at a constant (the exact penalty on a slack, 1e3 on the
    // soft constraints' sigma), so its factor is the same solve after solve. The Jacobian test
    // takes all columns, fixed variables' included, so a borderline row counts as scaled (then
    // the objects are built again).
    start_.resize(n);
    gradient_.resize(n);
    jacobian_.resize(dimensions.jacobian_nonzeros);
    program.startingPoint(start_);
    program.objectiveGradient(start_, gradient_);
    program.jacobianValues(start_, jacobian_);
    double largest_gradient = 0.0;  // over the free variables, as Ipopt (fixed ones are removed)
    for (int i = 0; i < n; ++i) {
      if (lower_(i) != upper_(i)) largest_gradient = std::max(largest_gradient, std::abs(gradient_(i)));
    }
    objective_scale = largest_gradient > max_gradient ? max_gradient / largest_gradient : 1.0;
    scaling_known = jacobian_.size() == 0 || jacobian_.cwiseAbs().maxCoeff() <= max_gradient;
  }

  // The kept objects can solve `next` as new ones would.
  bool servesAlso(const KeptStructure& next) const {
    const NlpDimensions& a = dimensions;
    const NlpDimensions& b = next.dimensions;
    return scaling_known && next.scaling_known && objective_scale == next.objective_scale &&
           a.variables == b.variables && a.constraints == b.constraints &&
           a.jacobian_nonzeros == b.jacobian_nonzeros && a.hessian_nonzeros == b.hessian_nonzeros &&
           jacobian_rows == next.jacobian_rows && jacobian_columns == next.jacobian_columns &&
           hessian_rows == next.hessian_rows && hessian_columns == next.hessian_columns &&
           variable_bounds == next.variable_bounds && constraint_bounds == next.constraint_bounds;
  }

 private:
  Eigen::VectorXd lower_, upper_, constraint_lower_, constraint_upper_;  // scratch
  Eigen::VectorXd start_, gradient_, jacobian_;
};

// A solve that ended in one of these leaves Ipopt's objects fit for the next solve of the same
// structure (checked: the paper run with its iteration-limit fallbacks is byte-identical with
// kept objects). After any other end the next solve builds them again: after our budget's
// User_Requested_Stop, kept objects failed the next solve with Ipopt_Internal_Error
// (IpoptClockTest.AConvergedIterateWinsOverASpentBudget), and the rarer ends are not tested.
bool leavesReusableObjects(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
    case Ipopt::Maximum_Iterations_Exceeded: return true;
    default: return false;
  }
}

}  // namespace

struct IpoptSolver::Impl {
  IpoptSettings settings;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> application;
  ProgramAdapter::Duals duals;
  // The adapter and structure Ipopt's objects were built for (null: build them on the next
  // solve). With the same structure, ReOptimizeTNLP with warm_start_same_structure keeps Ipopt's
  // algorithm objects, its vector and matrix spaces and the NLP's index maps instead of
  // building them again (docs/measurements/2026-12-22-solver-cost.md). Ipopt's MA27 interface still
  // analyses the
  // matrix anew in every solve.
  Ipopt::SmartPtr<ProgramAdapter> adapter;
  KeptStructure built_for, next;
  // Ipopt's nlp_scaling_max_gradient when its scaling is gradient-based, +inf with no scaling,
  // -1 for a scaling that always changes the program (kept objects never reused then).
  double max_gradient = -1.0;
  int rebuilds = 0;  // objectBuilds()
};

IpoptSolver::IpoptSolver(const IpoptSettings& settings) : impl_(std::make_unique<Impl>()) {
  impl_->settings = settings;
  impl_->application = IpoptApplicationFactory();
  Ipopt::OptionsList& options = *impl_->application->Options();
  options.SetNumericValue("tol", settings.tolerance);
  options.SetNumericValue("acceptable_tol", settings.acceptable_tolerance);
  options.SetIntegerValue("acceptable_iter", settings.acceptable_iterations);
  options.SetIntegerValue("max_iter", settings.max_iterations);
  // settings.max_cpu_time_s is kept by ProgramAdapter, not given to Ipopt (see there).
  options.SetIntegerValue("print_level", settings.print_level);
  options.SetStringValue("sb", "yes");  // no banner
  if (settings.linear_solver == "ldlt") {
    // Our sparse LDL^T through Ipopt's MA27 interface (common/ipopt/ma27_compatible.h).
    installMa27CompatibleLdlt();
    options.SetStringValue("linear_solver", "ma27");
    // Our zero-pivot tolerance (see ma27_compatible.cc), fixed: raising it on an inaccurate
    // solve declares good pivots zero and stalls Ipopt, so Ipopt perturbs the matrix instead.
    // Measured on paper_weak (40 s, 2000 solves): 1e-12 left 1 solve at the iteration limit,
    // 1e-14 and 1e-10 left 16 and 17 (docs/measurements/
    // 2026-12-14-linear-solver-and-cost-floor.md).
    options.SetNumericValue("ma27_pivtol", settings.zero_pivot_tolerance);
    options.SetNumericValue("ma27_pivtolmax", settings.zero_pivot_tolerance);
  } else {
    options.SetStringValue("linear_solver", settings.linear_solver);
  }
  options.SetStringValue("hessian_approximation", "exact");
  // A warm start is close to the solution: do not push it far into the interior.
  options.SetNumericValue("bound_push", 1e-6);
  options.SetNumericValue("bound_frac", 1e-6);
  options.SetStringValue("mu_strategy", settings.barrier_strategy);
  // MUMPS' automatic scaling costs more than it helps on these small, well scaled KKT systems.
  options.SetIntegerValue("mumps_scaling", settings.mumps_scaling);
  options.SetNumericValue("mu_init", settings.initial_barrier);
  for (const std::string& option : settings.extra_options) {
    const std::size_t eq = option.find('=');
    if (eq == std::string::npos) {
      throw std::invalid_argument("IpoptSolver: extra option '" + option + "' is not name=value");
    }
    const std::string name = option.substr(0, eq);
    const std::string value = option.substr(eq + 1);
    char* end = nullptr;
    const double number = std::strtod(value.c_str(), &end);
    const bool numeric = end != value.c_str() && *end == '\0';
    const bool integer = numeric && value.find_first_of(".eE") == std::string::npos;
    // "0" may name an integer or a real option: try the integer, then the real.
    const bool ok = integer ? (options.SetIntegerValue(name, static_cast<int>(number)) ||
                               options.SetNumericValue(name, number))
                    : numeric ? options.SetNumericValue(name, number)
                              : options.SetStringValue(name, value);
    if (!ok) throw std::invalid_argument("IpoptSolver: Ipopt rejected option '" + option + "'");
  }
  if (settings.warm_start_multipliers) {
    options.SetStringValue("warm_start_init_point", "yes");
  }
  if (impl_->application->Initialize() != Ipopt::Solve_Succeeded) {
    throw std::runtime_error("IpoptSolver: Ipopt failed to initialise (check the options)");
  }
  std::string scaling;
  options.GetStringValue("nlp_scaling_method", scaling, "");
  double objective_target = 0.0, constraint_target = 0.0;
  options.GetNumericValue("nlp_scaling_obj_target_gradient", objective_target, "");
  options.GetNumericValue("nlp_scaling_constr_target_gradient", constraint_target, "");
  double user_value = 0.0;
  if (options.GetNumericValue("max_cpu_time", user_value, "") ||
      options.GetNumericValue("nlp_lower_bound_inf", user_value, "") ||
      options.GetNumericValue("nlp_upper_bound_inf", user_value, "")) {
    // From extra_options: Ipopt's own time limit (counted from the first solve with kept
    // objects), or other infinite bounds than KeptStructure's: never keep the objects.
    impl_->max_gradient = -1.0;
  } else if (scaling == "none") {
    impl_->max_gradient = std::numeric_limits<double>::infinity();
  } else if (scaling == "gradient-based" && objective_target == 0.0 && constraint_target == 0.0) {
    options.GetNumericValue("nlp_scaling_max_gradient", impl_->max_gradient, "");
  }
}

IpoptSolver::~IpoptSolver() = default;

int IpoptSolver::objectBuilds() const { return impl_->rebuilds; }

std::unique_ptr<NlpSolver> makeIpoptSolver(const IpoptSettings& settings) {
  auto primary = std::make_unique<IpoptSolver>(settings);
  if (settings.linear_solver != "ldlt" || !settings.retry_with_mumps) return primary;
  IpoptSettings mumps = settings;
  mumps.linear_solver = "mumps";
  // Real time (a CPU budget B per solve): the retry gets B / 2 and only follows a first solve
  // that took at most B / 2, so both together stay within B.
  const double half_budget_s = settings.max_cpu_time_s > 0.0 ? settings.max_cpu_time_s / 2 : 0.0;
  if (half_budget_s > 0.0) mumps.max_cpu_time_s = half_budget_s;
  return std::make_unique<RetryingSolver>(std::move(primary), std::make_unique<IpoptSolver>(mumps),
                                          half_budget_s);
}

SolveResult IpoptSolver::solve(NonlinearProgram& problem, Eigen::VectorXd* solution) {
  const auto start = std::chrono::steady_clock::now();
  solution->resize(0);  // finalize_solution fills it; empty afterwards means Ipopt stopped early
  Impl& impl = *impl_;
  impl.next.read(problem, impl.max_gradient);
  const bool reuse = Ipopt::IsValid(impl.adapter) && impl.built_for.servesAlso(impl.next);
  if (!reuse) {
    impl.adapter = new ProgramAdapter(&impl.duals, impl.settings.warm_start_multipliers,
                                      impl.settings.max_cpu_time_s, impl.settings.tolerance,
                                      impl.settings.on_iteration);
    std::swap(impl.built_for, impl.next);
    ++impl.rebuilds;
  }
  impl.adapter->bind(problem, solution);
  impl.application->Options()->SetStringValue("warm_start_same_structure", reuse ? "yes" : "no");
  const Ipopt::SmartPtr<Ipopt::TNLP> tnlp = Ipopt::GetRawPtr(impl.adapter);
  const Ipopt::ApplicationReturnStatus status =
      reuse ? impl.application->ReOptimizeTNLP(tnlp) : impl.application->OptimizeTNLP(tnlp);
  const bool timed_out = impl.adapter->timedOut();
  if (!leavesReusableObjects(status)) impl.adapter = nullptr;
  SolveResult result;
  result.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.status = toStatus(status);
  result.message = ipoptStatusName(status);
  if (status == Ipopt::User_Requested_Stop && timed_out) {
    result.status = SolveStatus::kTimeLimit;
    result.message = "Maximum_CpuTime_Exceeded";
  }
  Ipopt::SmartPtr<Ipopt::SolveStatistics> statistics = impl_->application->Statistics();
  if (Ipopt::IsValid(statistics)) {
    result.iterations = statistics->IterationCount();
    result.objective = statistics->FinalObjective();
  }
  if (solution->size() != problem.dimensions().variables) {
    // Ipopt failed before finalize_solution: hand back the starting point.
    solution->resize(problem.dimensions().variables);
    problem.startingPoint(*solution);
  }
  return result;
}

}  // namespace dnmpc

// Ipopt's clock (common/ipopt/ipopt_clock.h): these take the place of libipopt's definitions.
// They are in this file, not in ipopt_clock.cc, so that every program that solves with Ipopt
// links them (a static library's member is only linked when something uses it).
namespace Ipopt {
Number CpuTime() { return dnmpc::ipoptThreadCpuTime_s(); }
Number SysTime() { return 0.0; }
}  // namespace Ipopt
