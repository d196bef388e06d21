// The cycle condition on small networks with hand-computed gains and offsets.
#include "common/analysis/small_gain_cycles.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dnmpc {
namespace {

// Agents 1..n (network indices 0..n-1), all in one block; gains[i][j] = {a, b} of gamma_ij for
// the edges that exist (i hears j).
struct Edge {
  int i;
  int j;
  double a;
  double b;
};

SmallGainNetwork network(int n, const std::vector<Edge>& edges) {
  SmallGainNetwork net;
  for (int i = 0; i < n; ++i) {
    SmallGainAgent agent;
    agent.id = i + 1;
    agent.block = 0;
    net.agents.push_back(agent);
  }
  for (const Edge& e : edges) {
    SmallGainEdge edge;
    edge.neighbour_id = e.j + 1;
    edge.neighbour_index = e.j;
    edge.same_block = true;
    edge.gain = SmallGainFunction{e.a, e.b};
    net.agents[static_cast<std::size_t>(e.i)].edges.push_back(edge);
  }
  return net;
}

TEST(SmallGainCyclesTest, ATwoCycleOfContractionsHoldsEverywhere) {
  const SmallGainCycleCheck check =
      checkSmallGainCycles(network(2, {{0, 1, 0.0, 0.5}, {1, 0, 0.0, 0.5}}), 100.0);
  ASSERT_EQ(check.cycles.size(), 1u);
  EXPECT_EQ(check.cycles[0].agents, (std::vector<int>{1, 2}));
  EXPECT_TRUE(check.cycles[0].holds);
  EXPECT_EQ(check.cycles[0].offset, 0.0);
  EXPECT_DOUBLE_EQ(check.cycles[0].linear_product, 0.25);
  EXPECT_TRUE(check.all_hold());
}

TEST(SmallGainCyclesTest, ATwoCycleWithLoopGainAboveOneFails) {
  const SmallGainCycleCheck check =
      checkSmallGainCycles(network(2, {{0, 1, 0.0, 2.0}, {1, 0, 0.0, 0.6}}), 100.0);
  ASSERT_EQ(check.cycles.size(), 1u);
  EXPECT_FALSE(check.cycles[0].holds);
  EXPECT_EQ(check.cycles[0].offset, 100.0);
  EXPECT_FALSE(check.all_hold());
}

// gamma_12 = 0.1 sqrt(r) + 0.5 r, gamma_21 = 0.5 r: the composition 0.1 sqrt(0.5 r) + 0.25 r
// meets the identity where 0.1 sqrt(0.5 r) = 0.75 r, r* = 0.005 / 0.5625.
TEST(SmallGainCyclesTest, TheSquareRootTermGivesTheHandComputedOffset) {
  const SmallGainNetwork net = network(2, {{0, 1, 0.1, 0.5}, {1, 0, 0.0, 0.5}});
  const SmallGainCycleCheck check = checkSmallGainCycles(net, 10.0);
  ASSERT_EQ(check.cycles.size(), 1u);
  EXPECT_TRUE(check.cycles[0].holds);
  EXPECT_NEAR(check.cycles[0].offset, 0.005 / 0.5625, 1e-12);
  EXPECT_NEAR(composeCycle(net, {0, 1}, 2.0), 0.1 * std::sqrt(1.0) + 0.5, 1e-15);
}

// Every edge of the 3-cycle is below 1 but one: no pair of agents forms a cycle, and only the
// composition 2 * 0.8 * 0.8 = 1.28 > 1 shows that the network fails.
TEST(SmallGainCyclesTest, AThreeCycleFailsOnlyThroughTheComposition) {
  const SmallGainCycleCheck check = checkSmallGainCycles(
      network(3, {{0, 1, 0.0, 2.0}, {1, 2, 0.0, 0.8}, {2, 0, 0.0, 0.8}}), 50.0);
  ASSERT_EQ(check.cycles.size(), 1u);
  EXPECT_EQ(check.cycles[0].agents, (std::vector<int>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(check.cycles[0].linear_product, 1.28);
  EXPECT_FALSE(check.cycles[0].holds);
}

// A complete graph of three: three 2-cycles and the two 3-cycles, each listed once.
TEST(SmallGainCyclesTest, EverySimpleCycleOnce) {
  std::vector<Edge> edges;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) edges.push_back({i, j, 0.0, 0.5});
  const SmallGainCycleCheck check = checkSmallGainCycles(network(3, edges), 1.0);
  EXPECT_EQ(check.cycles.size(), 5u);
  EXPECT_FALSE(check.truncated);
  EXPECT_TRUE(check.all_hold());
  const SmallGainCycleCheck capped = checkSmallGainCycles(network(3, edges), 1.0, 2);
  EXPECT_EQ(capped.cycles.size(), 2u);
  EXPECT_TRUE(capped.truncated);
  EXPECT_THROW(checkSmallGainCycles(network(3, edges), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace dnmpc
