// Ipopt's clock (common/ipopt/ipopt_clock.h): our definition is the one the dynamic linker's
// global lookup finds (the one libipopt's PLT entries bind to), it follows the thread's CPU time,
// not the wall clock, and the solve's CPU budget is counted per solve with it.
#include "common/ipopt/ipopt_clock.h"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>

#include "common/core/cpu_time.h"
#include "common/ipopt/ipopt_solver.h"
#include "common/nmpc/local_controller.h"
#include "tests/support/straight_line.h"

namespace dnmpc {
namespace {

TEST(IpoptClockTest, LibipoptBindsToOurDefinition) { EXPECT_TRUE(ipoptClockInterposed()); }

TEST(IpoptClockTest, FollowsTheThreadCpuTimeWithinTheResyncInterval) {
  const double clock_start = ipoptThreadCpuTime_s();
  const double cpu_start = threadCpuTime_s();
  volatile double sink = 0.0;
  double last = clock_start;
  while (threadCpuTime_s() - cpu_start < 0.05) {  // 50 ms of work, read as Ipopt reads it
    for (int i = 0; i < 1000; ++i) sink = sink + 1e-9 * i;
    const double now = ipoptThreadCpuTime_s();
    ASSERT_GE(now, last) << "the clock went back";
    last = now;
  }
  const double clock_elapsed = ipoptThreadCpuTime_s() - clock_start;
  const double cpu_elapsed = threadCpuTime_s() - cpu_start;
  // Behind by at most what was consumed since its last kernel read, ahead by at most the wall
  // time it was advanced by while preempted: either way less than one resync interval.
  EXPECT_NEAR(clock_elapsed, cpu_elapsed, 2 * kIpoptClockResync_s);
}

TEST(IpoptClockTest, ASleepingThreadUsesNoCpuTime) {
  const double before = ipoptThreadCpuTime_s();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  EXPECT_LT(ipoptThreadCpuTime_s() - before, 0.01) << "30 ms of sleep counted as CPU time";
}

TEST(IpoptClockTest, TheCpuBudgetStopsASolve) {
  const VehicleModel model(VehicleParameters{}, 0.1);
  IpoptSettings budget;
  budget.max_cpu_time_s = 1e-5;  // less than one interior-point iteration
  budget.retry_with_mumps = false;
  LocalController controller(model, testing::straightLineConfig(),
                             std::make_unique<IpoptSolver>(budget));
  State x = State::Zero();
  x(kY) = 20.0;  // far from the goal: many iterations without a budget
  x(kTheta) = 1.0;
  const ControlStep step = controller.step(x, testing::straightLineGoal(), {});
  EXPECT_EQ(step.solve.status, SolveStatus::kTimeLimit) << step.solve.message;
}

// The budget is per solve, also while Ipopt's objects are kept between solves (Ipopt 3.11 takes
// its own max_cpu_time start once, at the first solve: with it, 40 solves under a budget of
// three first solves all timed out after the first few).
TEST(IpoptClockTest, TheBudgetIsPerSolveWhenIpoptsObjectsAreKept) {
  const VehicleModel model(VehicleParameters{}, 0.1);
  State start = State::Zero();
  start(kVx) = 3.0;
  start(kY) = 2.0;
  // The budget: three times the first solve's CPU time (the hardest, from the farthest state).
  double first_solve_s = 0.0;
  {
    LocalController probe(model, testing::straightLineConfig(), std::make_unique<IpoptSolver>());
    const double before = ipoptThreadCpuTime_s();
    ASSERT_TRUE(isConverged(probe.step(start, testing::straightLineGoal(0), {}).solve.status));
    first_solve_s = ipoptThreadCpuTime_s() - before;
  }
  IpoptSettings budget;
  budget.max_cpu_time_s = 3.0 * first_solve_s;
  budget.retry_with_mumps = false;
  auto solver = std::make_unique<IpoptSolver>(budget);
  const IpoptSolver& view = *solver;
  LocalController controller(model, testing::straightLineConfig(), std::move(solver));
  State x = start;
  double cpu_s = 0.0;
  constexpr int kSteps = 40;
  for (int step = 0; step < kSteps; ++step) {
    const double before = ipoptThreadCpuTime_s();
    const ControlStep out = controller.step(x, testing::straightLineGoal(step), {});
    cpu_s += ipoptThreadCpuTime_s() - before;
    ASSERT_TRUE(isConverged(out.solve.status)) << out.solve.message << " at step " << step;
    x = model.step(x, out.applied_input);
  }
  ASSERT_GT(cpu_s, budget.max_cpu_time_s) << "the premise: together the solves exceed one budget";
  EXPECT_LT(view.objectBuilds(), kSteps) << "the premise: the objects were kept";
}

// min (z - 1)^2 over one variable, from `start`.
class Parabola final : public NonlinearProgram {
 public:
  explicit Parabola(double start) : start_(start) {}
  NlpDimensions dimensions() const override { return {1, 0, 0, 1}; }
  void bounds(Eigen::Ref<Eigen::VectorXd> zl, Eigen::Ref<Eigen::VectorXd> zu,
              Eigen::Ref<Eigen::VectorXd>, Eigen::Ref<Eigen::VectorXd>) const override {
    zl(0) = -1e20;
    zu(0) = 1e20;
  }
  void startingPoint(Eigen::Ref<Eigen::VectorXd> z) const override { z(0) = start_; }
  double objective(const Eigen::Ref<const Eigen::VectorXd>& z) override {
    return (z(0) - 1.0) * (z(0) - 1.0);
  }
  void objectiveGradient(const Eigen::Ref<const Eigen::VectorXd>& z,
                         Eigen::Ref<Eigen::VectorXd> gradient) override {
    gradient(0) = 2.0 * (z(0) - 1.0);
  }
  void constraints(const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd>) override {}
  void jacobianStructure(Eigen::Ref<Eigen::VectorXi>, Eigen::Ref<Eigen::VectorXi>) const override {}
  void jacobianValues(const Eigen::Ref<const Eigen::VectorXd>&,
                      Eigen::Ref<Eigen::VectorXd>) override {}
  void hessianStructure(Eigen::Ref<Eigen::VectorXi> rows,
                        Eigen::Ref<Eigen::VectorXi> columns) const override {
    rows(0) = columns(0) = 0;
  }
  void hessianValues(const Eigen::Ref<const Eigen::VectorXd>&, double objective_factor,
                     const Eigen::Ref<const Eigen::VectorXd>&,
                     Eigen::Ref<Eigen::VectorXd> values) override {
    values(0) = 2.0 * objective_factor;
  }

 private:
  double start_;
};

// A solve whose iterate meets the tolerance when the budget is spent ends optimal, as with
// Ipopt's own max_cpu_time (which Ipopt checks after its convergence test). A budget of 1 ns is
// spent by the first iterate.
TEST(IpoptClockTest, AConvergedIterateWinsOverASpentBudget) {
  IpoptSettings budget;
  budget.max_cpu_time_s = 1e-9;
  IpoptSolver solver(budget);
  Eigen::VectorXd z;
  Parabola away(5.0);
  EXPECT_EQ(solver.solve(away, &z).status, SolveStatus::kTimeLimit)
      << "the premise: the budget is spent before the solution is reached";
  Parabola at_the_solution(1.0);
  const SolveResult converged = solver.solve(at_the_solution, &z);
  EXPECT_EQ(converged.status, SolveStatus::kOptimal) << converged.message;
  EXPECT_EQ(converged.iterations, 0);
  EXPECT_NEAR(z(0), 1.0, 1e-9);
}

}  // namespace
}  // namespace dnmpc
