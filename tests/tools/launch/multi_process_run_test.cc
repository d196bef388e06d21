#include "tools/launch/multi_process_run.h"

#include <gtest/gtest.h>

#include <thread>

namespace dnmpc {
namespace {

// The budget docs/operations.md ("Solve budget") describes: T/2 (the agent's own default) until
// there are
// more than 8 agents per core, then kSolveBudgetShares times the share T x cores / agents.
TEST(SharedHostSolveBudget, HalfAPeriodUpToEightAgentsPerCore) {
  EXPECT_DOUBLE_EQ(sharedHostSolveBudget_s(0.1, 1, 2), 0.05);
  EXPECT_DOUBLE_EQ(sharedHostSolveBudget_s(0.1, 2, 2), 0.05);
  EXPECT_DOUBLE_EQ(sharedHostSolveBudget_s(0.1, 5, 2), 0.05);  // 4 x 0.04 s is more
  EXPECT_DOUBLE_EQ(sharedHostSolveBudget_s(0.2, 8, 64), 0.1);
  EXPECT_DOUBLE_EQ(sharedHostSolveBudget_s(0.1, 16, 2), 0.05);  // 8 per core: equal
  EXPECT_LT(sharedHostSolveBudget_s(0.1, 17, 2), 0.05);
}

TEST(SharedHostSolveBudget, NonsenseCountsFallBackToHalfAPeriodOrOneCore) {
  EXPECT_DOUBLE_EQ(sharedHostSolveBudget_s(0.1, 0, 2), 0.05);
  EXPECT_NEAR(sharedHostSolveBudget_s(0.1, 50, 0), sharedHostSolveBudget_s(0.1, 50, 1), 1e-15);
  EXPECT_GT(sharedHostSolveBudget_s(0.1, 50, -3), 0.0);  // never 0, which would mean no limit
}

TEST(SharedHostSolveBudget, FourSharesOfTheHostForACrowd) {
  EXPECT_NEAR(sharedHostSolveBudget_s(0.1, 20, 2), 0.04, 1e-15);
  EXPECT_NEAR(sharedHostSolveBudget_s(0.1, 50, 2), 0.016, 1e-15);
  EXPECT_NEAR(sharedHostSolveBudget_s(0.05, 50, 4), 0.016, 1e-15);
}

// What sched_getaffinity allows, not a cgroup CPU quota (a container's --cpus).
TEST(UsableCores, BetweenOneAndTheMachinesCores) {
  const int cores = usableCores();
  EXPECT_GE(cores, 1);
  const unsigned machine = std::thread::hardware_concurrency();
  if (machine > 0) {
    EXPECT_LE(cores, static_cast<int>(machine));
  }
}

}  // namespace
}  // namespace dnmpc
