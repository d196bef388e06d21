// Ipopt's clock (common/ipopt/ipopt_clock.h): our definition is the one libipopt binds to, it
// follows the thread's CPU time, not the wall clock, and Ipopt's max_cpu_time still stops a
// solve through it.
#include "common/ipopt/ipopt_clock.h"

#include <gtest/gtest.h>
#include <time.h>

#include <chrono>
#include <memory>
#include <thread>

#include "common/ipopt/ipopt_solver.h"
#include "common/nmpc/local_controller.h"
#include "tests/support/straight_line.h"

namespace dnmpc {
namespace {

double threadCpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

TEST(IpoptClockTest, LibipoptBindsToOurDefinition) { EXPECT_TRUE(ipoptClockInterposed()); }

TEST(IpoptClockTest, FollowsTheThreadCpuTimeWithinTheResyncInterval) {
  const double clock_start = ipoptThreadCpuTime_s();
  const double cpu_start = threadCpu_s();
  volatile double sink = 0.0;
  double last = clock_start;
  while (threadCpu_s() - cpu_start < 0.05) {  // 50 ms of work, read as Ipopt reads it
    for (int i = 0; i < 1000; ++i) sink = sink + 1e-9 * i;
    const double now = ipoptThreadCpuTime_s();
    ASSERT_GE(now, last) << "the clock went back";
    last = now;
  }
  const double clock_elapsed = ipoptThreadCpuTime_s() - clock_start;
  const double cpu_elapsed = threadCpu_s() - cpu_start;
  // Behind by at most what was consumed since its last kernel read, ahead by at most the wall
  // time it was advanced by while preempted: either way less than one resync interval.
  EXPECT_NEAR(clock_elapsed, cpu_elapsed, 2 * kIpoptClockResync_s);
}

TEST(IpoptClockTest, ASleepingThreadUsesNoCpuTime) {
  const double before = ipoptThreadCpuTime_s();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  EXPECT_LT(ipoptThreadCpuTime_s() - before, 0.01) << "30 ms of sleep counted as CPU time";
}

TEST(IpoptClockTest, MaxCpuTimeStillStopsASolve) {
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
// its own max_cpu_time start once, at the first solve: 30 solves of a few ms each under a 50 ms
// budget then all timed out after the first few).
TEST(IpoptClockTest, TheBudgetIsPerSolveWhenIpoptsObjectsAreKept) {
  const VehicleModel model(VehicleParameters{}, 0.1);
  IpoptSettings budget;
  budget.max_cpu_time_s = 0.05;
  budget.retry_with_mumps = false;
  auto solver = std::make_unique<IpoptSolver>(budget);
  const IpoptSolver& view = *solver;
  LocalController controller(model, testing::straightLineConfig(), std::move(solver));
  State x = State::Zero();
  x(kVx) = 3.0;
  x(kY) = 2.0;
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

}  // namespace
}  // namespace dnmpc
