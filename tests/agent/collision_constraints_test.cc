// Constraint mode (collision.mode: constraints) in closed loop, asserted on the step reports
// with the collision benchmark's own score (tools/bench/collision_benchmark.h), so that the
// docs' promise and the benchmark's success are one definition: no pair inside R_min at any
// step, every agent within 2 m of its path's end (or past it) at the end of the run.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "agent/closed_loop.h"
#include "common/settings/scenario_yaml.h"
#include "tools/bench/collision_benchmark.h"

namespace dnmpc {
namespace {

using bench::CollisionRunScore;
using bench::scoreCollisionRun;

std::string scenarioPath(const std::string& name) {
  const char* root = std::getenv("DNMPC_SOURCE_DIR");
  return std::string(root != nullptr ? root : ".") + "/scenarios/" + name;
}

CollisionRunScore runAndScore(const std::string& file, ScenarioSettings* scenario) {
  *scenario = loadScenarioFile(scenarioPath(file));
  EXPECT_EQ(scenario->collision.mode, CollisionMode::kConstraints) << file;
  const ClosedLoopResult result = runClosedLoop(*scenario, ClosedLoopOptions{});
  return scoreCollisionRun(*scenario, result.reports);
}

// A generated 8-agent crossing (seed 8: not one of the benchmark's seeds): every pair stays
// outside R_min and every agent arrives.
TEST(CollisionConstraintsTest, EightAgentCrossingKeepsEveryPairOutsideRminAndArrives) {
  ScenarioSettings scenario;
  const CollisionRunScore score = runAndScore("crossing8.yaml", &scenario);
  ASSERT_EQ(score.scored_agents.size(), 8u);
  EXPECT_TRUE(score.separated) << "min separation " << score.min_separation_m << " m between "
                               << score.min_separation_pair[0] << " and "
                               << score.min_separation_pair[1] << " at "
                               << score.min_separation_time_s << " s";
  EXPECT_EQ(score.at_goal_at_end, 8);
  EXPECT_TRUE(score.success);
  RecordProperty("min_separation_m", std::to_string(score.min_separation_m));
}

// The exactly symmetric four-way crossing (no offsets): the pass-on-the-right rule resolves it,
// nobody deadlocks, every agent arrives, and no pair comes inside R_min (the docs' claim for
// the shipped crossing).
TEST(CollisionConstraintsTest, SymmetricCrossingCompletesWithoutDeadlock) {
  ScenarioSettings scenario;
  const CollisionRunScore score = runAndScore("crossing.yaml", &scenario);
  ASSERT_EQ(score.scored_agents.size(), 4u);
  EXPECT_EQ(score.at_goal_at_end, 4) << "a deadlock leaves agents short of their goals";
  EXPECT_TRUE(score.separated) << "min separation " << score.min_separation_m << " m";
  EXPECT_TRUE(score.success);
  RecordProperty("min_separation_m", std::to_string(score.min_separation_m));
}

// Every nearby agent counts, link or not: the crossing without any communication link. With
// sensing (each agent's state, predicted at constant velocity) they keep apart and arrive;
// with the sensing radius 0 nobody knows of anybody and they meet at the centre.
TEST(CollisionConstraintsTest, AgentsWithoutLinksAvoidEachOtherBySensingAlone) {
  ScenarioSettings scenario = loadScenarioFile(scenarioPath("crossing.yaml"));
  for (AgentSettings& agent : scenario.agents) agent.in_neighbours.clear();
  const double r_min = scenario.collision.safety_radius_m;
  ASSERT_GT(scenario.collision.sensing_radius_m, 0.0);
  const CollisionRunScore sensed =
      scoreCollisionRun(scenario, runClosedLoop(scenario, ClosedLoopOptions{}).reports);
  EXPECT_FALSE(sensed.deep_intrusion) << "min separation " << sensed.min_separation_m << " m";
  EXPECT_EQ(sensed.at_goal_at_end, 4);

  scenario.collision.sensing_radius_m = 0.0;
  ClosedLoopOptions options;
  options.duration_s = 12.0;  // past the meeting at the centre (t = 10 s)
  const CollisionRunScore blind = scoreCollisionRun(scenario, runClosedLoop(scenario, options).reports);
  EXPECT_LT(blind.min_separation_m, 0.5 * r_min);
  RecordProperty("min_separation_sensed_m", std::to_string(sensed.min_separation_m));
  RecordProperty("min_separation_blind_m", std::to_string(blind.min_separation_m));
}

}  // namespace
}  // namespace dnmpc
