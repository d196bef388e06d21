#include "tools/launch/multi_process_run.h"

#include <gtest/gtest.h>

#include <thread>

namespace dnmpc {
namespace {

// The README's real-time budget: T/2 for an agent with a core of its own, otherwise at most
// kSolveBudgetShares times the agent's share T x cores / agents.
TEST(SharedHostSolveBudget, HalfAPeriodUntilTheAgentsShareTheCores) {
  EXPECT_DOUBLE_EQ(sharedHostSolveBudget_s(0.1, 1, 2), 0.05);
  EXPECT_DOUBLE_EQ(sharedHostSolveBudget_s(0.1, 2, 2), 0.05);
  EXPECT_DOUBLE_EQ(sharedHostSolveBudget_s(0.1, 5, 2), 0.05);  // 4 x 0.04 s is more
  EXPECT_DOUBLE_EQ(sharedHostSolveBudget_s(0.2, 8, 64), 0.1);
}

TEST(SharedHostSolveBudget, FourSharesOfTheHostForACrowd) {
  EXPECT_NEAR(sharedHostSolveBudget_s(0.1, 20, 2), 0.04, 1e-15);
  EXPECT_NEAR(sharedHostSolveBudget_s(0.1, 50, 2), 0.016, 1e-15);
  EXPECT_NEAR(sharedHostSolveBudget_s(0.05, 50, 4), 0.016, 1e-15);
  // More agents, less each; never more than T/2.
  double previous = sharedHostSolveBudget_s(0.1, 1, 2);
  for (int agents = 2; agents <= 200; ++agents) {
    const double budget = sharedHostSolveBudget_s(0.1, agents, 2);
    EXPECT_LE(budget, previous) << agents << " agents";
    EXPECT_LE(budget, 0.05);
    EXPECT_GT(budget, 0.0);
    previous = budget;
  }
}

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
