#include "common/settings/scenario_yaml.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "common/core/angles.h"
#include "common/graph/formation.h"
#include "common/settings/scenario_graph.h"
#include "tests/common/settings/settings_equality.h"

namespace dnmpc {
namespace {

// A small valid scenario: a leader, a follower and an independent agent. Bad files are made
// from it by replacing one piece of text.
const char* const kBaseScenario = R"(name: small
duration_s: 10.0
agents:
  - id: 1
    role: leader
    initial_state: [0, 3, 0, 0, 0, 0]
    in_neighbours: [2]
  - id: 2
    role: follower
    initial_state: [-10, 3, 5, 0, 0, 0]
    formation_offset_m: [-10, 5]
    in_neighbours: [1]
  - id: 3
    role: independent
    initial_state: [50, 0, 50, 0, 0, 0]
    in_neighbours: [1, 2]
    waypoints_m: [[50, 50], [60, 50]]
mission:
  waypoints_m: [[0, 0], [90, 0], [90, 90]]
  cruise_speed_mps: 3.0
horizon:
  sample_time_s: 0.1
  prediction_steps: 20
  control_steps: 5
weights:
  state_weight_diag: [0.1, 0.1, 1.0, 0.1, 1.0, 0.1]
  input_weight_diag: [0.01, 0.01]
  terminal_method: lqr
constraints:
  max_speed_mps: 40.0
delay:
  distribution: uniform
  min_delay_s: 0.1
  max_delay_s: 0.6
  seed: 7
codec:
  kind: nn
collision:
  enabled: true
  safety_radius_m: 5.0
  filter: spatial
  design_margin: 2.0
)";

std::string sourceDir() {
  const char* dir = std::getenv("DNMPC_SOURCE_DIR");
  return dir != nullptr ? dir : DNMPC_TEST_SOURCE_DIR;
}

// 1-based line of the occurrence-th (1-based) appearance of marker in text, 0 if absent.
int lineOf(const std::string& text, const std::string& marker, int occurrence = 1) {
  std::size_t position = std::string::npos;
  for (int k = 0; k < occurrence; ++k) {
    position = text.find(marker, position == std::string::npos ? 0 : position + 1);
    if (position == std::string::npos) return 0;
  }
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + position, '\n'));
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t position = text.find(from);
  EXPECT_NE(position, std::string::npos) << "the base scenario has no '" << from << "'";
  if (position != std::string::npos) text.replace(position, from.size(), to);
  return text;
}

TEST(ScenarioYamlTest, BaseScenarioIsValid) {
  const ScenarioSettings settings = parseScenario(kBaseScenario, "small.yaml");
  EXPECT_EQ(settings.name, "small");
  ASSERT_EQ(settings.agents.size(), 3u);
  EXPECT_EQ(settings.agents[0].role, AgentRole::kLeader);
  EXPECT_EQ(settings.agents[2].role, AgentRole::kIndependent);
  EXPECT_EQ(settings.agents[1].formation_offset_m, Vector2(-10, 5));
  EXPECT_EQ(settings.agents[2].waypoints_m.size(), 2u);
  EXPECT_EQ(settings.horizon.prediction_steps, 20);
  EXPECT_EQ(settings.delay.seed, 7u);
}

TEST(ScenarioYamlTest, MissingKeysKeepTheStructDefaults) {
  const ScenarioSettings settings = parseScenario(kBaseScenario, "small.yaml");
  const ScenarioSettings defaults;
  const AgentSettings default_agent;
  EXPECT_EQ(settings.description, defaults.description);
  EXPECT_EQ(settings.agents[0].formation_offset_m, default_agent.formation_offset_m);
  EXPECT_EQ(settings.agents[1].vehicle.mass_kg, default_agent.vehicle.mass_kg);
  EXPECT_EQ(settings.agents[1].vehicle.thruster_arm_m, default_agent.vehicle.thruster_arm_m);
  EXPECT_EQ(settings.weights.neighbour_weight_scale, defaults.weights.neighbour_weight_scale);
  EXPECT_EQ(settings.constraints.max_thrust_n, defaults.constraints.max_thrust_n);
  EXPECT_EQ(settings.delay.loss_threshold_s, defaults.delay.loss_threshold_s);
  EXPECT_EQ(settings.delay.per_hop, defaults.delay.per_hop);
  EXPECT_EQ(settings.codec.nn_hidden_neurons, defaults.codec.nn_hidden_neurons);
  EXPECT_EQ(settings.collision.forgetting_factor, defaults.collision.forgetting_factor);
}

TEST(ScenarioYamlTest, PerAgentVehicleOverridesOnlyTheGivenFields) {
  const std::string text = replaced(kBaseScenario, "    in_neighbours: [1]\n",
                                    "    in_neighbours: [1]\n"
                                    "    vehicle:\n"
                                    "      mass_kg: 2.5\n");
  const ScenarioSettings settings = parseScenario(text, "small.yaml");
  EXPECT_EQ(settings.agents[1].vehicle.mass_kg, 2.5);
  EXPECT_EQ(settings.agents[1].vehicle.yaw_inertia_kgm2, VehicleParameters{}.yaw_inertia_kgm2);
  EXPECT_EQ(settings.agents[0].vehicle.mass_kg, VehicleParameters{}.mass_kg);
}

// One bad file: replace `from` by `to` in the base scenario; the error must name the key path
// and the line of `line_marker` (its occurrence-th appearance in the bad file).
struct BadFileCase {
  std::string name;
  std::string from;
  std::string to;
  std::string key_path;
  std::string line_marker;
  std::string detail;  // a part of the message after the key path
  int occurrence = 1;
};

std::ostream& operator<<(std::ostream& out, const BadFileCase& bad) { return out << bad.name; }

class BadScenarioFileTest : public ::testing::TestWithParam<BadFileCase> {};

TEST_P(BadScenarioFileTest, ErrorNamesSourceLineAndKeyPath) {
  const BadFileCase& bad = GetParam();
  const std::string text = replaced(kBaseScenario, bad.from, bad.to);
  const int line = lineOf(text, bad.line_marker, bad.occurrence);
  ASSERT_GT(line, 0) << "marker '" << bad.line_marker << "' not in the bad file";
  try {
    parseScenario(text, "small.yaml");
    FAIL() << "no error for " << bad.name;
  } catch (const ScenarioError& error) {
    const std::string message = error.what();
    const std::string prefix = "small.yaml:" + std::to_string(line) + ": " + bad.key_path + ": ";
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << message << "\nexpected prefix: " << prefix;
    EXPECT_NE(message.find(bad.detail), std::string::npos) << message;
    EXPECT_EQ(error.keyPath(), bad.key_path);
    EXPECT_EQ(error.line(), line);
    EXPECT_EQ(error.sourceName(), "small.yaml");
  }
}

const std::vector<BadFileCase>& badFileCases() {
  static const std::vector<BadFileCase> cases{
      // Structure: unknown keys, wrong types, wrong lengths.
      {"UnknownTopLevelKey", "duration_s: 10.0", "duration: 10.0", "duration", "duration:",
       "unknown key 'duration'; allowed keys: name, description, duration_s, agents, mission"},
      {"UnknownNestedKey", "  prediction_steps: 20", "  prediction_step: 20",
       "horizon.prediction_step", "prediction_step:",
       "unknown key 'prediction_step'; allowed keys: sample_time_s, prediction_steps, "
       "control_steps"},
      {"UnknownAgentKey", "    in_neighbours: [2]\n", "    neighbours: [2]\n",
       "agents[0].neighbours", "neighbours: [2]", "allowed keys: id, role, initial_state"},
      {"UnknownVehicleKey", "    in_neighbours: [2]\n",
       "    in_neighbours: [2]\n    vehicle:\n      mass: 1.0\n", "agents[0].vehicle.mass",
       "mass: 1.0", "allowed keys: mass_kg, yaw_inertia_kgm2"},
      {"DuplicateKey", "  cruise_speed_mps: 3.0", "  cruise_speed_mps: 3.0\n  cruise_speed_mps: 4",
       "mission.cruise_speed_mps", "cruise_speed_mps: 4", "duplicate key 'cruise_speed_mps'"},
      {"NumberExpected", "  sample_time_s: 0.1", "  sample_time_s: fast", "horizon.sample_time_s",
       "sample_time_s: fast", "expected a number, got 'fast'"},
      {"IntegerExpected", "  prediction_steps: 20", "  prediction_steps: 20.5",
       "horizon.prediction_steps", "prediction_steps:", "expected an integer, got '20.5'"},
      {"BoolExpected", "  enabled: true", "  enabled: maybe", "collision.enabled",
       "enabled:", "expected true or false, got 'maybe'"},
      {"StringExpectedGotNull", "name: small", "name:", "name",
       "name:", "expected a string, got null"},
      {"NegativeSeed", "  seed: 7", "  seed: -7", "delay.seed",
       "seed:", "expected an integer >= 0, got '-7'"},
      {"SequenceExpected", "  waypoints_m: [[0, 0], [90, 0], [90, 90]]", "  waypoints_m: {x: 0}",
       "mission.waypoints_m", "waypoints_m: {x: 0}",
       "expected a sequence of [x, y] points, got a mapping"},
      {"MappingExpected",
       "horizon:\n  sample_time_s: 0.1\n  prediction_steps: 20\n"
       "  control_steps: 5\n",
       "horizon: 5\n", "horizon", "horizon: 5",
       "expected a mapping with keys sample_time_s, prediction_steps, control_steps, got '5'"},
      {"AgentsNotASequence", "agents:\n  - id: 1\n", "agents: 1\nunused:\n  - id: 1\n", "agents",
       "agents: 1", "expected a sequence of agents, got '1'"},
      {"InitialStateWrongLength", "[-10, 3, 5, 0, 0, 0]", "[-10, 3, 5, 0]",
       "agents[1].initial_state", "[-10, 3, 5, 0]", "expected a sequence of 6 numbers, got 4"},
      {"OffsetWrongLength", "formation_offset_m: [-10, 5]", "formation_offset_m: [-10, 5, 0]",
       "agents[1].formation_offset_m", "formation_offset_m",
       "expected a sequence of 2 numbers, got 3"},
      {"WaypointWrongLength", "[[0, 0], [90, 0], [90, 90]]", "[[0, 0], [90], [90, 90]]",
       "mission.waypoints_m[1]", "[[0, 0], [90]", "expected a sequence of 2 numbers, got 1"},
      {"WeightsWrongLength", "input_weight_diag: [0.01, 0.01]", "input_weight_diag: [0.01]",
       "weights.input_weight_diag", "input_weight_diag", "expected a sequence of 2 numbers, got 1"},
      {"NonFiniteNumber", "  sample_time_s: 0.1", "  sample_time_s: .nan", "horizon.sample_time_s",
       "sample_time_s:", "expected a finite number, got '.nan'"},
      {"NonFiniteStateElement", "[0, 3, 0, 0, 0, 0]", "[0, 3, .inf, 0, 0, 0]",
       "agents[0].initial_state[2]", "[0, 3, .inf", "expected a finite number, got '.inf'"},
      // Values out of range.
      {"NonPositiveSampleTime", "  sample_time_s: 0.1", "  sample_time_s: 0",
       "horizon.sample_time_s", "sample_time_s:", "expected a positive number, got 0"},
      {"NonPositiveDuration", "duration_s: 10.0", "duration_s: -1", "duration_s",
       "duration_s:", "expected a positive number"},
      {"ControlStepsAbovePredictionSteps", "  control_steps: 5", "  control_steps: 25",
       "horizon.control_steps", "control_steps:", "expected N_c <= N_p"},
      {"PredictionStepsBelowOne", "  prediction_steps: 20", "  prediction_steps: 0",
       "horizon.prediction_steps", "prediction_steps:", "expected an integer >= 1, got 0"},
      {"NegativeStateWeight", "[0.1, 0.1, 1.0, 0.1, 1.0, 0.1]", "[0.1, -0.1, 1.0, 0.1, 1.0, 0.1]",
       "weights.state_weight_diag[1]", "state_weight_diag", "expected a number >= 0, got -0.1"},
      {"NegativeInputWeight", "[0.01, 0.01]", "[-0.01, 0.01]", "weights.input_weight_diag[0]",
       "input_weight_diag", "expected a number >= 0"},
      {"MaxDelayBelowMinDelay", "  max_delay_s: 0.6", "  max_delay_s: 0.05", "delay.max_delay_s",
       "max_delay_s:", "expected max_delay_s >= delay.min_delay_s = 0.1, got 0.05"},
      {"NegativeDelay", "  min_delay_s: 0.1", "  min_delay_s: -0.1", "delay.min_delay_s",
       "min_delay_s:", "expected a number >= 0, got -0.1"},
      {"NonPositiveSafetyRadius", "  safety_radius_m: 5.0", "  safety_radius_m: 0",
       "collision.safety_radius_m", "safety_radius_m:", "expected a positive number"},
      {"DesignMarginNotAboveOne", "  design_margin: 2.0", "  design_margin: 1.0",
       "collision.design_margin", "design_margin:", "expected b_bar > 1"},
      {"NonPositiveVehicleParameter", "    in_neighbours: [2]\n",
       "    in_neighbours: [2]\n    vehicle:\n      mass_kg: 0\n", "agents[0].vehicle.mass_kg",
       "mass_kg: 0", "expected a positive number"},
      // Unknown enum strings.
      {"UnknownRole", "    role: leader", "    role: leeder", "agents[0].role", "role: leeder",
       "unknown value 'leeder'; expected one of leader, follower, independent"},
      {"UnknownCodecKind", "  kind: nn", "  kind: zip", "codec.kind", "kind: zip",
       "unknown value 'zip'; expected one of nn, chebyshev, raw"},
      {"UnknownCollisionFilter", "  filter: spatial", "  filter: median", "collision.filter",
       "filter: median", "expected one of spatial, average, forgetting"},
      {"UnknownDelayDistribution", "  distribution: uniform", "  distribution: gaussian",
       "delay.distribution", "distribution: gaussian", "expected one of uniform, fixed, none"},
      {"UnknownTerminalMethod", "  terminal_method: lqr", "  terminal_method: mpc",
       "weights.terminal_method", "terminal_method: mpc", "expected one of lqr, lmi"},
      {"UnknownCostFrame", "  terminal_method: lqr", "  terminal_method: lqr\n  cost_frame: body",
       "weights.cost_frame", "cost_frame: body", "expected one of reference, world"},
      // Agents and topology.
      {"DuplicateAgentId", "  - id: 3", "  - id: 2", "agents[2].id", "- id: 2",
       "duplicate agent id 2 (also agents[1].id)", 2},
      {"NegativeAgentId", "  - id: 3", "  - id: -3", "agents[2].id", "- id: -3",
       "expected an id >= 0, got -3"},
      {"UnknownNeighbour", "    in_neighbours: [1]\n", "    in_neighbours: [7]\n",
       "agents[1].in_neighbours[0]", "in_neighbours: [7]", "no agent has id 7"},
      {"SelfLoop", "    in_neighbours: [2]\n", "    in_neighbours: [2, 1]\n",
       "agents[0].in_neighbours[1]", "in_neighbours: [2, 1]", "agent 1 lists itself (self-loop)"},
      {"DuplicateNeighbour", "    in_neighbours: [2]\n", "    in_neighbours: [2, 2]\n",
       "agents[0].in_neighbours[1]", "in_neighbours: [2, 2]", "is listed twice"},
      {"FollowersWithoutLeader", "    role: leader", "    role: follower", "agents[0].role",
       "role: follower", "follower 1 has no leader; expected exactly one agent with role leader"},
      {"MoreThanOneLeader", "    role: follower", "    role: leader", "agents[1].role",
       "role: leader", "more than one leader: agents 1 and 2", 2},
      {"LeaderWithOffset", "    in_neighbours: [2]\n",
       "    in_neighbours: [2]\n    formation_offset_m: [1, 0]\n", "agents[0].formation_offset_m",
       "formation_offset_m: [1, 0]", "the leader's offset is the origin of the formation"},
      {"FollowerWithOwnWaypoints", "    in_neighbours: [1]\n",
       "    in_neighbours: [1]\n    waypoints_m: [[0, 0], [1, 0]]\n", "agents[1].waypoints_m",
       "waypoints_m: [[0, 0], [1, 0]]", "only independent agents have their own waypoints"},
      // The key is missing, so the line is the agent's own.
      {"IndependentWithoutWaypoints", "    waypoints_m: [[50, 50], [60, 50]]\n", "",
       "agents[2].waypoints_m", "- id: 3",
       "expected at least 2 waypoints for an independent agent, got 0"},
      {"IndependentEqualWaypoints", "[[50, 50], [60, 50]]", "[[50, 50], [50, 50]]",
       "agents[2].waypoints_m[1]", "[[50, 50], [50, 50]]", "consecutive waypoints must differ"},
      {"TooFewMissionWaypoints", "[[0, 0], [90, 0], [90, 90]]", "[[0, 0]]", "mission.waypoints_m",
       "waypoints_m: [[0, 0]]", "expected at least 2 waypoints for the leader's mission, got 1"},
      {"ConsecutiveEqualMissionWaypoints", "[[0, 0], [90, 0], [90, 90]]",
       "[[0, 0], [90, 0], [90, 0]]", "mission.waypoints_m[2]", "[[0, 0], [90, 0], [90, 0]]",
       "equals the previous waypoint (90, 0); consecutive waypoints must differ"},
      {"UnknownCollisionMode", "  filter: spatial", "  filter: spatial\n  mode: repulsion",
       "collision.mode", "mode: repulsion", "unknown value 'repulsion'; expected one of"},
      {"NegativeSensingRadius", "  filter: spatial", "  filter: spatial\n  sensing_radius_m: -1",
       "collision.sensing_radius_m", "sensing_radius_m: -1", "expected a number >= 0, got -1"},
      {"SensedCorrectionWithoutSensing", "  filter: spatial",
       "  filter: spatial\n  sensing_radius_m: 0\n  sensed_plan_correction: true",
       "collision.sensed_plan_correction", "sensed_plan_correction: true",
       "expected collision.sensing_radius_m > 0 with it"},
      {"SensedCorrectionNotABool", "  filter: spatial",
       "  filter: spatial\n  sensed_plan_correction: often", "collision.sensed_plan_correction",
       "sensed_plan_correction: often", "expected"},
      {"UnknownConstraintForm", "  filter: spatial", "  filter: spatial\n  constraint_form: circles",
       "collision.constraint_form", "constraint_form: circles", "unknown value 'circles'; expected one of"},
      {"UnknownSimulationKey", "  design_margin: 2.0\n", "  design_margin: 2.0\nsimulation:\n  gusts_n: 0.5\n",
       "simulation.gusts_n", "gusts_n: 0.5", "unknown key"},
      {"ZeroSubsteps", "  design_margin: 2.0\n", "  design_margin: 2.0\nsimulation:\n  substeps: 0\n",
       "simulation.substeps", "substeps: 0", "expected a whole number in [1, 1000], got 0"},
      {"NegativeNoise", "  design_margin: 2.0\n", "  design_margin: 2.0\nsimulation:\n  position_noise_m: -0.1\n",
       "simulation.position_noise_m", "position_noise_m: -0.1", "expected a number >= 0, got -0.1"},
      {"ZeroMassFactor", "  design_margin: 2.0\n", "  design_margin: 2.0\nsimulation:\n  mass_factor: 0\n",
       "simulation.mass_factor", "mass_factor: 0", "expected a positive number, got 0"},
      {"WindNotAVector", "  design_margin: 2.0\n", "  design_margin: 2.0\nsimulation:\n  wind_force_n: 0.5\n",
       "simulation.wind_force_n", "wind_force_n: 0.5", "expected"},
      {"DisturbanceGainAboveOne", "  design_margin: 2.0\n", "  design_margin: 2.0\nestimation:\n  disturbance_gain: 1.5\n",
       "estimation.disturbance_gain", "disturbance_gain: 1.5", "expected a gain in [0, 1], got 1.5"},
      {"NegativeClearance", "  filter: spatial", "  filter: spatial\n  clearance_m: -0.5",
       "collision.clearance_m", "clearance_m: -0.5", "expected a number >= 0, got -0.5"},
      {"ZeroConstraintPenalty", "  filter: spatial", "  filter: spatial\n  constraint_penalty: 0",
       "collision.constraint_penalty", "constraint_penalty: 0", "expected a positive number, got 0"},
      {"NegativeReferenceLead", "  cruise_speed_mps: 3.0", "  cruise_speed_mps: 3.0\n  max_reference_lead_m: -2",
       "mission.max_reference_lead_m", "max_reference_lead_m: -2", "expected a number >= 0, got -2"},
      {"NonPositiveCruiseSpeed", "  cruise_speed_mps: 3.0", "  cruise_speed_mps: 0",
       "mission.cruise_speed_mps", "cruise_speed_mps:", "expected a positive number, got 0"},
      {"CruiseSpeedNotBelowMaxSpeed", "  cruise_speed_mps: 3.0", "  cruise_speed_mps: 40",
       "mission.cruise_speed_mps",
       "cruise_speed_mps:", "expected a speed below constraints.max_speed_mps = 40, got 40"},
      {"FollowerUnreachableFromLeader", "    in_neighbours: [1]\n", "    in_neighbours: []\n",
       "agents[1].in_neighbours", "in_neighbours: []",
       "follower 2 is unreachable from the leader 1"},
  };
  return cases;
}

INSTANTIATE_TEST_SUITE_P(EveryKindOfBadFile, BadScenarioFileTest,
                         ::testing::ValuesIn(badFileCases()),
                         [](const ::testing::TestParamInfo<BadFileCase>& info) {
                           return info.param.name;
                         });

TEST(ScenarioYamlTest, FollowerReachedThroughARelayIsValid) {
  // The follower hears only the independent agent 3, which hears the leader: a relay.
  const std::string text =
      replaced(kBaseScenario, "    in_neighbours: [1]\n", "    in_neighbours: [3]\n");
  EXPECT_NO_THROW(parseScenario(text, "small.yaml"));
}

TEST(ScenarioYamlTest, SyntaxErrorNamesTheLine) {
  const std::string text = replaced(kBaseScenario, "[0, 3, 0, 0, 0, 0]\n", "[0, 3, 0, 0, 0, 0\n");
  try {
    parseScenario(text, "small.yaml");
    FAIL() << "no error";
  } catch (const ScenarioError& error) {
    EXPECT_NE(std::string(error.what()).find("YAML syntax error"), std::string::npos)
        << error.what();
    EXPECT_EQ(std::string(error.what()).rfind("small.yaml:", 0), 0u) << error.what();
    EXPECT_GT(error.line(), 0);
  }
}

TEST(ScenarioYamlTest, TopLevelMustBeAMapping) {
  try {
    parseScenario("- 1\n- 2\n", "list.yaml");
    FAIL() << "no error";
  } catch (const ScenarioError& error) {
    EXPECT_NE(std::string(error.what()).find("expected a mapping of scenario keys"),
              std::string::npos)
        << error.what();
  }
  EXPECT_THROW(parseScenario("", "empty.yaml"), ScenarioError);
}

TEST(ScenarioYamlTest, MissingFileIsAScenarioError) {
  try {
    loadScenarioFile("/nonexistent/dir/none.yaml");
    FAIL() << "no error";
  } catch (const ScenarioError& error) {
    EXPECT_EQ(std::string(error.what()).rfind("/nonexistent/dir/none.yaml: cannot open", 0), 0u)
        << error.what();
  }
}

TEST(ScenarioYamlTest, ErrorsAreRuntimeErrors) {
  EXPECT_THROW(parseScenario("horizon: 5\n", "x.yaml"), std::runtime_error);
}

std::string scenarioPath(const std::string& file) { return sourceDir() + "/scenarios/" + file; }

TEST(ShippedScenarioTest, PaperWeakIsTheSectionVSetUp) {
  const ScenarioSettings settings = loadScenarioFile(scenarioPath("paper_weak.yaml"));
  EXPECT_EQ(settings.name, "paper_weak");
  ASSERT_EQ(settings.agents.size(), 5u);
  EXPECT_EQ(leaderId(settings), 1);
  EXPECT_EQ(settings.horizon.sample_time_s, 0.1);
  EXPECT_EQ(settings.horizon.prediction_steps, 50);
  EXPECT_EQ(settings.horizon.control_steps, 15);
  const WeightSettings default_weights;
  EXPECT_EQ(settings.weights.state_weight_diag, default_weights.state_weight_diag);
  EXPECT_EQ(settings.weights.input_weight_diag, default_weights.input_weight_diag);
  EXPECT_EQ(settings.weights.neighbour_weight_scale, 0.25);
  EXPECT_EQ(settings.weights.leader_neighbour_weight_scale, 0.2);
  EXPECT_EQ(settings.collision.safety_radius_m, 5.0);
  EXPECT_EQ(settings.constraints.max_speed_mps, 40.0);
  EXPECT_EQ(settings.delay.distribution, DelayDistribution::kUniform);
  EXPECT_DOUBLE_EQ(settings.delay.min_delay_s, settings.horizon.sample_time_s);
  EXPECT_DOUBLE_EQ(settings.delay.max_delay_s, 6.0 * settings.horizon.sample_time_s);
  EXPECT_TRUE(settings.delay.per_hop);
  EXPECT_EQ(settings.codec.kind, CodecKind::kNeuralNetwork);
  EXPECT_NEAR(settings.duration_s, 80.0, 10.0);

  const Topology topology = scenarioTopology(settings);
  EXPECT_FALSE(topology.isStronglyConnected());
  EXPECT_TRUE(topology.isWeaklyConnected());
  EXPECT_EQ(topology.stronglyConnectedBlocks(),
            (std::vector<std::vector<int>>{{4}, {5}, {1, 2, 3}}));
  EXPECT_EQ(topology.hopsFrom(1), (std::vector<int>{0, 1, 1, 2, 2}));
  EXPECT_EQ(topology.relayFor(4, 1), 2);
  EXPECT_EQ(topology.relayFor(5, 1), 3);

  // The paper's triangle, and initial states a few metres off it.
  const std::vector<Vector2> offsets = triangleFormationOffsets(30.0);
  const WaypointPath path = referencePath(settings, 1);
  for (int k = 0; k < 5; ++k) {
    const AgentSettings& agent = settings.agents[k];
    EXPECT_EQ(agent.id, k + 1);
    EXPECT_LT((agent.formation_offset_m - offsets[k]).norm(), 1e-12) << agent.id;
    const State goal = formationGoalState(path.referenceAt(0.0), agent.formation_offset_m);
    const double miss_m =
        std::hypot(agent.initial_state(kX) - goal(kX), agent.initial_state(kY) - goal(kY));
    EXPECT_GT(miss_m, 1.0) << agent.id;
    EXPECT_LT(miss_m, 6.0) << agent.id;
  }

  // Right-angle left turns: the heading goes up by pi/2 at each corner.
  ASSERT_GE(path.waypoints().size(), 3u);
  for (std::size_t s = 1; s + 1 < path.waypoints().size(); ++s) {
    EXPECT_NEAR(
        path.segmentHeading(static_cast<int>(s)) - path.segmentHeading(static_cast<int>(s) - 1),
        kPi / 2.0, 1e-12);
  }
}

TEST(ShippedScenarioTest, PaperStrongIsStronglyConnected) {
  const ScenarioSettings weak = loadScenarioFile(scenarioPath("paper_weak.yaml"));
  const ScenarioSettings strong = loadScenarioFile(scenarioPath("paper_strong.yaml"));
  EXPECT_EQ(strong.name, "paper_strong");
  const Topology topology = scenarioTopology(strong);
  EXPECT_TRUE(topology.isStronglyConnected());
  EXPECT_EQ(topology.stronglyConnectedBlocks().size(), 1u);
  // Only the topology (and the names) differ from the weak scenario.
  ScenarioSettings strong_with_weak_graph = strong;
  strong_with_weak_graph.name = weak.name;
  strong_with_weak_graph.description = weak.description;
  for (std::size_t k = 0; k < weak.agents.size(); ++k) {
    strong_with_weak_graph.agents[k].in_neighbours = weak.agents[k].in_neighbours;
  }
  testing::expectSettingsEqual(strong_with_weak_graph, weak);
}

// The disturbance case of docs/reproducing-the-paper.md: paper_weak's controllers, only the plant
// differs.
TEST(ShippedScenarioTest, PaperWeakGustsIsPaperWeakWithADisturbedPlant) {
  const ScenarioSettings weak = loadScenarioFile(scenarioPath("paper_weak.yaml"));
  const ScenarioSettings gusts = loadScenarioFile(scenarioPath("paper_weak_gusts.yaml"));
  EXPECT_EQ(gusts.name, "paper_weak_gusts");
  EXPECT_EQ(gusts.simulation.gust_force_n, 0.5);
  EXPECT_EQ(gusts.simulation.mass_factor, 1.2);
  ScenarioSettings undisturbed = gusts;
  undisturbed.name = weak.name;
  undisturbed.description = weak.description;
  undisturbed.simulation = weak.simulation;
  testing::expectSettingsEqual(undisturbed, weak);
}

TEST(ShippedScenarioTest, CrossingAgentsMeetAtTheCentreWithoutAvoidance) {
  const ScenarioSettings settings = loadScenarioFile(scenarioPath("crossing_potential.yaml"));
  ASSERT_EQ(settings.agents.size(), 4u);
  EXPECT_EQ(leaderId(settings), -1);
  EXPECT_NEAR(settings.duration_s, 25.0, 5.0);
  EXPECT_GT(settings.collision.potential_cost_floor, 0.0);
  const Topology topology = scenarioTopology(settings);
  std::vector<Vector2> at_centre;
  for (const AgentSettings& agent : settings.agents) {
    EXPECT_EQ(agent.role, AgentRole::kIndependent);
    EXPECT_EQ(topology.inNeighbours(agent.id).size(), 3u) << "all-to-all";
    const WaypointPath path = referencePath(settings, agent.id);
    ASSERT_EQ(path.waypoints().size(), 2u);
    EXPECT_NEAR(path.waypoints()[0].norm(), 30.0, 0.1);
    // To the far side: 60 m straight on, 1 m to the right of the centre.
    EXPECT_NEAR(path.totalLength(), 60.0, 1e-9);
    EXPECT_NEAR((path.waypoints()[1] + path.waypoints()[0]).norm(), 2.0, 1e-9);
    EXPECT_EQ(path.cruiseSpeed(), 3.0);
    const State centre = path.referenceAt(10.0);
    EXPECT_NEAR(std::hypot(centre(kX), centre(kY)), 1.0, 1e-9);
    at_centre.emplace_back(centre(kX), centre(kY));
    // The initial state is the reference's: on the start point, moving along the path.
    EXPECT_LT((agent.initial_state - path.referenceAt(0.0)).norm(), 1e-12) << agent.id;
  }
  // Without avoidance they would all pass within R_min of each other at t = 10 s.
  for (std::size_t i = 0; i < at_centre.size(); ++i) {
    for (std::size_t j = i + 1; j < at_centre.size(); ++j) {
      EXPECT_LT((at_centre[i] - at_centre[j]).norm(), settings.collision.safety_radius_m);
    }
  }
}

TEST(ScenarioRoundTripTest, ShippedScenariosRoundTrip) {
  for (const char* file :
       {"paper_weak.yaml", "paper_strong.yaml", "paper_weak_lmi.yaml", "paper_weak_gusts.yaml",
        "crossing.yaml", "crossing_potential.yaml", "crossing8.yaml"}) {
    const ScenarioSettings loaded = loadScenarioFile(scenarioPath(file));
    const std::string yaml = scenarioToYaml(loaded);
    const ScenarioSettings again = parseScenario(yaml, std::string(file) + " as run");
    testing::expectSettingsEqual(again, loaded);
    EXPECT_EQ(scenarioToYaml(again), yaml) << file;
  }
}

TEST(ScenarioRoundTripTest, EveryFieldAndAwkwardValuesRoundTrip) {
  // Every field away from its default, numbers that have no short decimal form, strings that
  // YAML would otherwise read as other types.
  ScenarioSettings settings;
  settings.name = "null";
  settings.description = "line one: \"quoted\"\nline two # not a comment\n  indented";
  settings.duration_s = 1.0 / 3.0;
  AgentSettings leader;
  leader.id = 0;
  leader.role = AgentRole::kLeader;
  leader.initial_state << 0.1, -1e-300, 12345.678901234567, 2.0 / 3.0, -3.0, 1e-17;
  leader.vehicle.mass_kg = 1.1;
  leader.vehicle.yaw_inertia_kgm2 = 0.07;
  leader.vehicle.linear_damping_nspm = 0.35;
  leader.vehicle.yaw_damping_nmsprad = 0.25;
  leader.vehicle.thruster_arm_m = 0.15;
  leader.in_neighbours = {42};
  AgentSettings follower;
  follower.id = 42;
  follower.role = AgentRole::kFollower;
  follower.formation_offset_m << -7.123456789012345, 3.5;
  follower.in_neighbours = {0};
  AgentSettings independent;
  independent.id = 3;
  independent.role = AgentRole::kIndependent;
  independent.waypoints_m = {Vector2(1e6, -1e-6), Vector2(0.3, 0.7), Vector2(-5, 1e20)};
  settings.agents = {leader, follower, independent};
  settings.mission.waypoints_m = {Vector2(0, 0), Vector2(0.1, 0.2)};
  settings.mission.cruise_speed_mps = 2.9;
  settings.mission.max_reference_lead_m = 6.5;
  settings.horizon.sample_time_s = 0.05;
  settings.horizon.prediction_steps = 33;
  settings.horizon.control_steps = 33;
  settings.weights.state_weight_diag << 1, 2, 3, 4, 5, 0;
  settings.weights.input_weight_diag << 0.3, 0.7;
  settings.weights.neighbour_weight_scale = 0.1;
  settings.weights.leader_neighbour_weight_scale = 0.0;
  settings.weights.terminal_method = TerminalMethod::kLmi;
  settings.weights.cost_frame = CostFrame::kWorld;
  settings.weights.auxiliary_input_weight_scale = 250.0;
  settings.constraints.max_thrust_n = 5.5;
  settings.constraints.max_yaw_rate_radps = 0.9;
  settings.constraints.max_speed_mps = 30.0;
  settings.delay.distribution = DelayDistribution::kFixed;
  settings.delay.min_delay_s = 0.0;
  settings.delay.max_delay_s = 0.3;
  settings.delay.per_hop = false;
  settings.delay.loss_threshold_s = 0.7;
  settings.delay.seed = 18446744073709551615u;
  settings.codec.kind = CodecKind::kChebyshev;
  settings.codec.nn_hidden_neurons = 9;
  settings.codec.nn_max_iterations = 3;
  settings.codec.chebyshev_coefficients = 20;
  settings.collision.enabled = false;
  settings.collision.safety_radius_m = 4.5;
  settings.collision.filter = FilterKind::kForgetting;
  settings.collision.design_margin = 1.5;
  settings.collision.min_weight_ratio = 1.0;
  settings.collision.forgetting_factor = 0.9;
  settings.collision.potential_cost_floor = 0.25;
  settings.collision.mode = CollisionMode::kConstraints;
  settings.collision.plan_age_margin_mps = 0.7;
  settings.collision.plan_age_margin_mps2 = 4.5;
  settings.collision.prediction_margin_mps = 0.3;
  settings.collision.max_margin_m = 1.25;
  settings.collision.clearance_m = 0.75;
  settings.collision.sensed_plan_correction = true;
  settings.collision.sensing_radius_m = 25.0;
  settings.collision.constraint_form = ConstraintForm::kDistance;
  settings.collision.activation_distance_m = 7.5;
  settings.collision.constraint_penalty = 123.0;
  settings.collision.constraint_penalty_ratio = 7.0;
  settings.collision.passing_offset_m = 1.5;
  settings.simulation.substeps = 8;
  settings.simulation.wind_force_n = Vector2(0.25, -0.5);
  settings.simulation.gust_force_n = 0.5;
  settings.simulation.gust_period_s = 2.0;
  settings.simulation.position_noise_m = 0.05;
  settings.simulation.velocity_noise_mps = 0.02;
  settings.simulation.heading_noise_rad = 0.01;
  settings.simulation.yaw_rate_noise_radps = 0.005;
  settings.simulation.mass_factor = 1.2;
  settings.simulation.damping_factor = 0.8;
  settings.simulation.thrust_limit_n = 5.0;
  settings.simulation.seed = 99;
  settings.estimation.disturbance_gain = 0.3;

  const std::string yaml = scenarioToYaml(settings);
  const ScenarioSettings again = parseScenario(yaml, "as run");
  testing::expectSettingsEqual(again, settings);
  EXPECT_EQ(scenarioToYaml(again), yaml);
  // Numbers are written in their shortest exact form, not with 17 digits.
  EXPECT_NE(yaml.find("sample_time_s: 0.05\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("max_speed_mps: 30\n"), std::string::npos) << yaml;
}

}  // namespace
}  // namespace dnmpc
