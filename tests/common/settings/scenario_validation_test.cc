#include "common/settings/scenario_validation.h"

#include <gtest/gtest.h>

#include <string>

#include "common/graph/formation.h"
#include "common/settings/scenario_graph.h"

namespace dnmpc {
namespace {

// The paper's weak set-up built in code, as a program without a YAML file would.
ScenarioSettings paperWeakInCode() {
  ScenarioSettings settings;
  settings.name = "in_code";
  const std::vector<Vector2> offsets = triangleFormationOffsets();
  const std::vector<std::vector<int>> in_neighbours{{2, 3}, {1, 3}, {1, 2}, {2}, {3}};
  for (int k = 0; k < 5; ++k) {
    AgentSettings agent;
    agent.id = k + 1;
    agent.role = k == 0 ? AgentRole::kLeader : AgentRole::kFollower;
    agent.formation_offset_m = offsets[k];
    agent.initial_state(kX) = offsets[k].x() - 2.0;
    agent.initial_state(kY) = offsets[k].y() + 1.0;
    agent.in_neighbours = in_neighbours[k];
    settings.agents.push_back(agent);
  }
  settings.mission.waypoints_m = {Vector2(0, 0), Vector2(90, 0), Vector2(90, 90)};
  return settings;
}

// The ScenarioError validateScenario throws; fails the test when there is none.
ScenarioError validationErrorOf(const ScenarioSettings& settings) {
  try {
    validateScenario(settings);
  } catch (const ScenarioError& error) {
    return error;
  }
  ADD_FAILURE() << "validateScenario accepted the settings";
  return ScenarioError("", "");
}

TEST(ScenarioValidationTest, PaperSetUpBuiltInCodeIsValid) {
  EXPECT_NO_THROW(validateScenario(paperWeakInCode()));
}

TEST(ScenarioValidationTest, DefaultSettingsHaveNoAgents) {
  const ScenarioError error = validationErrorOf(ScenarioSettings{});
  EXPECT_EQ(error.keyPath(), "agents");
  // Without a file there is no source or line in the message.
  EXPECT_EQ(std::string(error.what()), "agents: expected at least one agent, got none");
  EXPECT_EQ(error.line(), 0);
}

TEST(ScenarioValidationTest, CodeBuiltErrorsCarryTheKeyPath) {
  ScenarioSettings settings = paperWeakInCode();
  settings.horizon.control_steps = 60;
  EXPECT_EQ(validationErrorOf(settings).keyPath(), "horizon.control_steps");

  settings = paperWeakInCode();
  settings.agents[3].initial_state(kVy) = std::nan("");
  EXPECT_EQ(validationErrorOf(settings).keyPath(), "agents[3].initial_state");

  settings = paperWeakInCode();
  settings.agents[4].vehicle.yaw_inertia_kgm2 = -1.0;
  EXPECT_EQ(validationErrorOf(settings).keyPath(), "agents[4].vehicle.yaw_inertia_kgm2");

  settings = paperWeakInCode();
  settings.collision.forgetting_factor = 1.5;
  EXPECT_EQ(validationErrorOf(settings).keyPath(), "collision.forgetting_factor");

  settings = paperWeakInCode();
  settings.collision.min_weight_ratio = 0.5;
  EXPECT_EQ(validationErrorOf(settings).keyPath(), "collision.min_weight_ratio");

  settings = paperWeakInCode();
  settings.codec.nn_hidden_neurons = 0;
  EXPECT_EQ(validationErrorOf(settings).keyPath(), "codec.nn_hidden_neurons");

  settings = paperWeakInCode();
  settings.name.clear();
  EXPECT_EQ(validationErrorOf(settings).keyPath(), "name");
}

TEST(ScenarioValidationTest, FollowerBehindABrokenRelayIsUnreachable) {
  // A5 hears only A3; if A3 hears nobody but A5, the leader's plan never reaches either.
  ScenarioSettings settings = paperWeakInCode();
  settings.agents[2].in_neighbours = {5};
  const ScenarioError error = validationErrorOf(settings);
  EXPECT_EQ(error.keyPath(), "agents[2].in_neighbours");
  EXPECT_NE(std::string(error.what()).find("follower 3 is unreachable from the leader 1"),
            std::string::npos)
      << error.what();
}

TEST(ScenarioValidationTest, IndependentAgentsNeedNoLeader) {
  ScenarioSettings settings;
  for (int k = 0; k < 2; ++k) {
    AgentSettings agent;
    agent.id = 10 + k;
    agent.role = AgentRole::kIndependent;
    agent.waypoints_m = {Vector2(k, 0), Vector2(k, 10)};
    settings.agents.push_back(agent);
  }
  EXPECT_NO_THROW(validateScenario(settings));
  // The mission is checked only when given: one waypoint is no mission, but it must be finite.
  settings.mission.waypoints_m = {Vector2(std::nan(""), 0)};
  EXPECT_EQ(validationErrorOf(settings).keyPath(), "mission.waypoints_m[0]");
}

TEST(ScenarioErrorTest, MessageFormats) {
  EXPECT_EQ(std::string(ScenarioError("a.b", "bad").what()), "a.b: bad");
  EXPECT_EQ(std::string(ScenarioError("f.yaml", 23, "agents[2].id", "bad").what()),
            "f.yaml:23: agents[2].id: bad");
  EXPECT_EQ(std::string(ScenarioError("f.yaml", 0, "", "cannot open").what()),
            "f.yaml: cannot open");
}

TEST(ScenarioGraphTest, TopologyLeaderAndPaths) {
  ScenarioSettings settings = paperWeakInCode();
  AgentSettings independent;
  independent.id = 9;
  independent.role = AgentRole::kIndependent;
  independent.waypoints_m = {Vector2(100, 100), Vector2(100, 0)};
  independent.initial_state(kX) = 100.0;
  independent.initial_state(kY) = 100.0;
  settings.agents.push_back(independent);
  ASSERT_NO_THROW(validateScenario(settings));

  const Topology topology = scenarioTopology(settings);
  EXPECT_EQ(topology.ids(), (std::vector<int>{1, 2, 3, 4, 5, 9}));
  EXPECT_EQ(topology.inNeighbours(4), (std::vector<int>{2}));
  EXPECT_EQ(leaderId(settings), 1);
  EXPECT_EQ(agentById(settings, 9).role, AgentRole::kIndependent);
  EXPECT_THROW(agentById(settings, 6), std::invalid_argument);

  const WaypointPath mission = referencePath(settings, 1);
  EXPECT_EQ(mission.waypoints(), settings.mission.waypoints_m);
  EXPECT_EQ(referencePath(settings, 4).waypoints(), settings.mission.waypoints_m);
  const WaypointPath own = referencePath(settings, 9);
  EXPECT_EQ(own.waypoints(), independent.waypoints_m);
  EXPECT_EQ(own.cruiseSpeed(), settings.mission.cruise_speed_mps);
}

}  // namespace
}  // namespace dnmpc
