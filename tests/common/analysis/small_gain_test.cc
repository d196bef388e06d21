#include "common/analysis/small_gain.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "common/analysis/small_gain_cycles.h"
#include "common/graph/formation.h"
#include "common/terminal/agent_terminal.h"

namespace dnmpc {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The paper's weak topology: A4 hears only A2, A5 only A3; blocks {4}, {5}, {1, 2, 3}.
Topology paperWeakTopology() {
  return Topology({1, 2, 3, 4, 5}, {{2, 3}, {1, 3}, {1, 2}, {2}, {3}});
}

TEST(SmallGainTest, RemarkOneGainWithThePapersK) {
  // N_p = 50, w_max = 2, lambda_S = 0.25, lambda_Q = 0.1, M = 3, k = 5e3, by hand:
  // a = 49 * 2 * 0.25 / (5001 * 0.316227766) = 24.5 / 1581.455 = 0.0154920621
  // b = 2 * 0.25 / (5001 * 0.1) = 0.5 / 500.1 = 0.00099980004
  const SmallGainFunction gain = remarkOneGain(50, 2.0, 0.25, 0.1, 3, kPaperSmallGainK);
  EXPECT_NEAR(gain.sqrt_coefficient, 0.0154920621, 1e-10);
  EXPECT_NEAR(gain.linear_coefficient, 0.00099980004, 1e-11);
  // gamma(100) = 10 a + 100 b = 0.154920621 + 0.099980004
  EXPECT_NEAR(gain(100.0), 0.254900625, 1e-9);
  EXPECT_DOUBLE_EQ(gain(0.0), 0.0);
}

TEST(SmallGainTest, RemarkOneGainWithRoundNumbers) {
  // N_p = 5, w = 1, lambda_S = 1, lambda_Q = 0.25, M = 2, k = 1: a = 4 / (2 * 0.5) = 4 and
  // b = 1 / (2 * 0.25) = 2, so gamma(4) = 4 * 2 + 2 * 4 = 16 and gamma(0.25) = 2 + 0.5.
  const SmallGainFunction gain = remarkOneGain(5, 1.0, 1.0, 0.25, 2, 1.0);
  EXPECT_DOUBLE_EQ(gain.sqrt_coefficient, 4.0);
  EXPECT_DOUBLE_EQ(gain.linear_coefficient, 2.0);
  EXPECT_DOUBLE_EQ(gain(4.0), 16.0);
  EXPECT_DOUBLE_EQ(gain(0.25), 2.5);
  // An agent alone in its neighbourhood term (M = 1) and N_p = 1 has no gain at all.
  EXPECT_DOUBLE_EQ(remarkOneGain(1, 1.0, 1.0, 0.25, 1, 1.0)(9.0), 0.0);
}

TEST(SmallGainTest, RemarkOneGainRejectsBadParameters) {
  EXPECT_THROW(remarkOneGain(0, 1.0, 1.0, 0.25, 2, 1.0), std::invalid_argument);
  EXPECT_THROW(remarkOneGain(5, -1.0, 1.0, 0.25, 2, 1.0), std::invalid_argument);
  EXPECT_THROW(remarkOneGain(5, 1.0, -1.0, 0.25, 2, 1.0), std::invalid_argument);
  EXPECT_THROW(remarkOneGain(5, 1.0, 1.0, 0.0, 2, 1.0), std::invalid_argument);
  EXPECT_THROW(remarkOneGain(5, 1.0, 1.0, 0.25, 0, 1.0), std::invalid_argument);
  EXPECT_THROW(remarkOneGain(5, 1.0, 1.0, 0.25, 2, 0.0), std::invalid_argument);
  EXPECT_THROW(remarkOneGain(5, kNan, 1.0, 0.25, 2, 1.0), std::invalid_argument);
}

// lambda_S = 0.01, lambda_Q = 0.25, w = 1, N_p = 5, k = 1: a = 4 * 0.01 / (2 * 0.5) = 0.04;
// b = (M - 1) 0.01 / 0.5 = 0.04 for A1..A3 (M = 3) and 0.02 for A4, A5 (M = 2).
SmallGainNetwork handNetwork() {
  SmallGainAgentParameters p;
  p.lambda_s_max = 0.01;
  p.lambda_q_min = 0.25;
  p.neighbour_bound = 1.0;
  return makeSmallGainNetwork(paperWeakTopology(), std::vector<SmallGainAgentParameters>(5, p), 5,
                              1.0);
}

TEST(SmallGainTest, CorrectedGainWithRoundNumbers) {
  // N_p = 5, w = 1, lambda_S = 1, own lambda_Q = 0.5 and lambda_Qf = 2 (rho = 4), the
  // neighbour's lambda_Q = 0.25, M = 2. At k = 0:
  //   a = 4 * 1 * 4 * 4 * 1 * 1 / sqrt(0.25) = 128, b = 2 * (4 + 5) * 1 * 1 / 0.25 = 72;
  // at k = 1 (rho counted twice): a = 256, b = 2 * (8 + 5) / 0.25 = 104.
  const SmallGainFunction at_zero = correctedGain(5, 1.0, 1.0, 0.5, 2.0, 0.25, 2, 0.0);
  EXPECT_DOUBLE_EQ(at_zero.sqrt_coefficient, 128.0);
  EXPECT_DOUBLE_EQ(at_zero.linear_coefficient, 72.0);
  const SmallGainFunction at_one = correctedGain(5, 1.0, 1.0, 0.5, 2.0, 0.25, 2, 1.0);
  EXPECT_DOUBLE_EQ(at_one.sqrt_coefficient, 256.0);
  EXPECT_DOUBLE_EQ(at_one.linear_coefficient, 104.0);
  // Remark 1's gain from the same numbers at k = 1 is a = 4, b = 2 (the test above): the
  // orientation turns 1 / (k + 1) into (1 + k) and brings in Q_f and the horizon.
  // Alone (M = 1) there is no neighbour term in b.
  EXPECT_DOUBLE_EQ(correctedGain(5, 1.0, 1.0, 0.5, 2.0, 0.25, 1, 0.0).linear_coefficient, 0.0);
}

TEST(SmallGainTest, CorrectedGainRejectsBadParameters) {
  EXPECT_THROW(correctedGain(5, 1.0, 1.0, 0.5, 2.0, 0.25, 2, -0.1), std::invalid_argument);
  EXPECT_THROW(correctedGain(5, 1.0, 1.0, 0.0, 2.0, 0.25, 2, 0.0), std::invalid_argument);
  EXPECT_THROW(correctedGain(5, 1.0, 1.0, 0.5, 0.0, 0.25, 2, 0.0), std::invalid_argument);
  EXPECT_THROW(correctedGain(5, 1.0, 1.0, 0.5, kNan, 0.25, 2, 0.0), std::invalid_argument);
  EXPECT_THROW(correctedGain(5, 1.0, 1.0, 0.5, 2.0, 0.0, 2, 0.0), std::invalid_argument);
  EXPECT_THROW(correctedGain(0, 1.0, 1.0, 0.5, 2.0, 0.25, 2, 0.0), std::invalid_argument);
  EXPECT_THROW(correctedGain(5, -1.0, 1.0, 0.5, 2.0, 0.25, 2, 0.0), std::invalid_argument);
  EXPECT_THROW(correctedGain(5, 1.0, 1.0, 0.5, 2.0, 0.25, 0, 0.0), std::invalid_argument);
}

TEST(SmallGainTest, NetworkFollowsTheBlockDecomposition) {
  const SmallGainNetwork network = handNetwork();
  ASSERT_EQ(network.blocks.size(), 3u);
  EXPECT_EQ(network.blocks[2], (std::vector<int>{1, 2, 3}));
  EXPECT_FALSE(network.strongly_connected);
  ASSERT_EQ(network.agents.size(), 5u);
  EXPECT_EQ(network.agents[0].neighbourhood_size, 3);
  EXPECT_EQ(network.agents[3].neighbourhood_size, 2);
  EXPECT_EQ(network.agents[3].block, 0);
  EXPECT_EQ(network.agents[4].block, 1);
  EXPECT_EQ(network.agents[0].block, 2);
  ASSERT_EQ(network.agents[3].edges.size(), 1u);
  EXPECT_EQ(network.agents[3].edges[0].neighbour_id, 2);
  EXPECT_FALSE(network.agents[3].edges[0].same_block);
  EXPECT_TRUE(network.agents[0].edges[0].same_block);
  EXPECT_NEAR(network.agents[0].edges[0].gain.sqrt_coefficient, 0.04, 1e-15);
  EXPECT_NEAR(network.agents[0].edges[0].gain.linear_coefficient, 0.04, 1e-15);
  EXPECT_NEAR(network.agents[3].edges[0].gain.linear_coefficient, 0.02, 1e-15);
  // Ball values (a / (1 - b))^2: (0.04 / 0.96)^2 = 0.00173611 and (0.04 / 0.98)^2 = 0.00166597.
  EXPECT_NEAR(network.agents[0].offset, 0.0017361111, 1e-10);
  EXPECT_NEAR(network.agents[3].offset, 0.0016659725, 1e-10);
}

TEST(SmallGainTest, LemmaTwoHoldsWhereTheFullConditionFailsAcrossBlocks) {
  const SmallGainNetwork network = handNetwork();
  SmallGainStepCheck check;
  // gamma_1j(1) = 0.04 + 0.04 = 0.08 < 1 inside {1, 2, 3}; A4 and A5 hear the upstream block:
  // gamma_42(1) = 0.04 + 0.02 = 0.06 > V_4 = 0.01, but alone in their blocks they need only V > 0.
  checkSmallGain(network, (Eigen::VectorXd(5) << 1.0, 1.0, 1.0, 0.01, 0.01).finished(), &check);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(check.agents[k].satisfied) << k;
    EXPECT_TRUE(check.agents[k].block_satisfied) << k;
    EXPECT_NEAR(check.agents[k].max_gain, 0.08, 1e-15);
  }
  for (int k = 3; k < 5; ++k) {
    EXPECT_FALSE(check.agents[k].satisfied) << k;
    EXPECT_TRUE(check.agents[k].block_satisfied) << k;
    EXPECT_NEAR(check.agents[k].max_gain, 0.06, 1e-15);
    EXPECT_DOUBLE_EQ(check.agents[k].max_block_gain, 0.0);
    EXPECT_EQ(check.agents[k].max_block_neighbour, -1);
  }
  EXPECT_EQ(check.agents[3].max_gain_neighbour, 2);
  EXPECT_EQ(check.agents[4].max_gain_neighbour, 3);
  EXPECT_TRUE(check.network_satisfied);
  EXPECT_TRUE(check.agents[0].above_offset);  // 1 > 0.0017
  EXPECT_TRUE(check.agents[3].above_offset);  // 0.01 > 0.0017
  checkSmallGain(network, (Eigen::VectorXd(5) << 1.0, 1.0, 1.0, 0.001, 0.01).finished(), &check);
  EXPECT_FALSE(check.agents[3].above_offset);  // 0.001 < 0.0017
}

TEST(SmallGainTest, AViolationInsideABlockFailsTheNetwork) {
  const SmallGainNetwork network = handNetwork();
  SmallGainStepCheck check;
  // V_1 = 0.05 < gamma_12(1) = 0.08: A1 fails, so block {1, 2, 3} and the network fail; A2
  // still holds: max(gamma(0.05), gamma(1)) = 0.08 < 1.
  checkSmallGain(network, (Eigen::VectorXd(5) << 0.05, 1.0, 1.0, 1.0, 1.0).finished(), &check);
  EXPECT_FALSE(check.agents[0].block_satisfied);
  EXPECT_EQ(check.agents[0].max_gain_neighbour, 2);  // ties go to the first neighbour
  EXPECT_TRUE(check.agents[1].block_satisfied);
  EXPECT_NEAR(check.agents[1].max_gain, 0.08, 1e-15);
  EXPECT_EQ(check.agents[1].max_gain_neighbour, 3);
  EXPECT_EQ(check.block_satisfied, (std::vector<bool>{true, true, false}));
  EXPECT_FALSE(check.network_satisfied);
}

TEST(SmallGainTest, MissingValuesAreSkipped) {
  const SmallGainNetwork network = handNetwork();
  SmallGainStepCheck check;
  checkSmallGain(network, (Eigen::VectorXd(5) << 1.0, 1.0, kNan, 1.0, 0.5).finished(), &check);
  EXPECT_FALSE(check.agents[2].has_value);
  EXPECT_EQ(check.agents[0].max_gain_neighbour, 2);  // A3 has no value
  EXPECT_EQ(check.agents[4].max_gain_neighbour, -1);
  EXPECT_TRUE(check.agents[4].satisfied);  // nobody to compare with: V_5 > 0
  EXPECT_TRUE(check.network_satisfied);
}

TEST(SmallGainTest, ZeroCostFailsEvenAlone) {
  const SmallGainNetwork network = handNetwork();
  SmallGainStepCheck check;
  checkSmallGain(network, (Eigen::VectorXd(5) << 1.0, 1.0, 1.0, 0.0, 1.0).finished(), &check);
  EXPECT_FALSE(check.agents[3].block_satisfied);  // the condition is strict: V > 0
  EXPECT_FALSE(check.network_satisfied);
}

ScenarioSettings paperWeakScenario() {
  ScenarioSettings scenario;
  const std::vector<Vector2> offsets = triangleFormationOffsets();
  const std::vector<std::vector<int>> in{{2, 3}, {1, 3}, {1, 2}, {2}, {3}};
  for (int k = 0; k < 5; ++k) {
    AgentSettings agent;
    agent.id = k + 1;
    agent.role = k == 0 ? AgentRole::kLeader : AgentRole::kFollower;
    agent.formation_offset_m = offsets[k];
    agent.in_neighbours = in[k];
    scenario.agents.push_back(agent);
  }
  scenario.mission.waypoints_m = {Vector2(0, 0), Vector2(90, 0)};
  return scenario;
}

TEST(SmallGainTest, ScenarioWeightsGiveTheSectionFiveGains) {
  const ScenarioSettings scenario = paperWeakScenario();
  // Q = diag(0.1, 0.1, 1, 0.1, 1, 0.1): lambda_Q,min = 0.1, lambda_Q,max = 1. The leader hears
  // followers with S = 0.2 * 0.25 Q (lambda 0.05), followers hear followers with 0.25 Q
  // (lambda 0.25) and the leader with S = 0 (it enters through the goal).
  EXPECT_DOUBLE_EQ(interactionWeight(scenario, scenario.agents[0], scenario.agents[1])(2, 2), 0.05);
  EXPECT_DOUBLE_EQ(interactionWeight(scenario, scenario.agents[1], scenario.agents[2])(2, 2), 0.25);
  EXPECT_TRUE(interactionWeight(scenario, scenario.agents[1], scenario.agents[0]).isZero());
  const std::map<int, double> bounds{{1, 2.0}, {2, 3.0}, {3, 3.0}, {4, 4.0}, {5, 4.0}};
  const SmallGainNetwork network = designSmallGainNetwork(scenario, bounds);
  EXPECT_DOUBLE_EQ(network.agents[0].parameters.lambda_s_max, 0.05);
  EXPECT_DOUBLE_EQ(network.agents[3].parameters.lambda_s_max, 0.25);
  EXPECT_DOUBLE_EQ(network.agents[0].parameters.lambda_q_min, 0.1);
  // A1 -> A2: a = 49 * 2 * 0.05 / (5001 * 0.316227766) = 4.9 / 1581.455 = 0.00309841242,
  //           b = 2 * 0.05 / 500.1 = 0.000199960008.
  EXPECT_NEAR(network.agents[0].edges[0].gain.sqrt_coefficient, 0.00309841242, 1e-11);
  EXPECT_NEAR(network.agents[0].edges[0].gain.linear_coefficient, 0.000199960008, 1e-12);
  // A4 -> A2: a = 49 * 4 * 0.25 / 1581.455 = 0.0309841242, b = 0.25 / 500.1 = 0.00049990002.
  EXPECT_NEAR(network.agents[3].edges[0].gain.sqrt_coefficient, 0.0309841242, 1e-10);
  EXPECT_NEAR(network.agents[3].edges[0].gain.linear_coefficient, 0.00049990002, 1e-12);
  EXPECT_THROW(designSmallGainNetwork(scenario, {{1, 2.0}}), std::invalid_argument);
}

TEST(SmallGainTest, CorrectedGainsOfTheSectionFiveWeightsFailEveryCycle) {
  // docs/design/theory.md, "Verdicts": with section V's Q and S, the gains in the correct
  // orientation do not certify the block {1, 2, 3} at any decrease margin (k = 0 gives the
  // smallest gains), while Remark 1's pass with k = 5e3.
  const ScenarioSettings scenario = paperWeakScenario();
  const std::map<int, double> bounds{{1, 2.0}, {2, 3.0}, {3, 3.0}, {4, 4.0}, {5, 4.0}};
  const SmallGainNetwork corrected =
      designSmallGainNetwork(scenario, bounds, kCorrectedSmallGainK, SmallGainGains::kCorrected);
  EXPECT_EQ(corrected.gains, SmallGainGains::kCorrected);
  // A4 hears A2 (S = 0.25 Q, lambda 0.25; M = 2): by the formula with A4's own Q_f,
  //   a = 4 rho 49 * 4 * 0.25 / sqrt(0.1), b = 2 (rho + 50) * 0.25 / 0.1, rho = lambda_Qf / 0.1.
  const double lambda_qf = Eigen::SelfAdjointEigenSolver<StateMatrix>(
                               designAgentTerminal(scenario, scenario.agents[3]).terminal_weight)
                               .eigenvalues()
                               .maxCoeff();
  ASSERT_GT(lambda_qf, 0.1);  // Q_f >= Q: the terminal cost bounds at least the stage cost
  const double rho = lambda_qf / 0.1;
  EXPECT_DOUBLE_EQ(corrected.agents[3].parameters.lambda_qf_max, lambda_qf);
  EXPECT_NEAR(corrected.agents[3].edges[0].gain.sqrt_coefficient,
              4.0 * rho * 49.0 * 4.0 * 0.25 / std::sqrt(0.1), 1e-9 * rho);
  EXPECT_NEAR(corrected.agents[3].edges[0].gain.linear_coefficient, 2.0 * (rho + 50.0) * 0.25 / 0.1,
              1e-9 * rho);
  // Between followers b alone exceeds 2 * 50 * 0.25 / 0.1 = 250 per edge, so every cycle's
  // slope is far above 1 and no cycle holds; with Remark 1's gains every cycle holds above
  // its offset.
  const SmallGainCycleCheck corrected_cycles = checkSmallGainCycles(corrected, 1e5);
  ASSERT_EQ(corrected_cycles.cycles.size(), 5u);  // 1-2, 1-3, 2-3, 1-2-3, 1-3-2
  for (const SmallGainCycle& cycle : corrected_cycles.cycles) {
    EXPECT_FALSE(cycle.holds);
    EXPECT_GT(cycle.linear_product, 1.0);
  }
  EXPECT_TRUE(checkSmallGainCycles(designSmallGainNetwork(scenario, bounds), 1e5).all_hold());
}

}  // namespace
}  // namespace dnmpc
