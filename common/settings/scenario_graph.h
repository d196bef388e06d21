// The graph-module objects a scenario describes: its topology and the agents' reference paths.
#pragma once

#include "common/graph/topology.h"
#include "common/graph/waypoint_path.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc {

// The information graph of the agents' in_neighbours, agents in scenario order.
Topology scenarioTopology(const ScenarioSettings& settings);
// Id of the agent with role leader, or -1 when there is none.
int leaderId(const ScenarioSettings& settings);
// The agent with this id; throws std::invalid_argument when there is none.
const AgentSettings& agentById(const ScenarioSettings& settings, int agent_id);

// S_ij of section V that agent `agent` puts on in-neighbour `neighbour`: 0.25 Q between
// followers, 0.2 of that for the leader's neighbours. A follower's leader enters through its
// goal (g = w_1 + a), so not again as a neighbour term; independent agents use neighbours for
// collision avoidance only (zero).
StateMatrix interactionWeight(const ScenarioSettings& settings, const AgentSettings& agent,
                              const AgentSettings& neighbour);
// The path an agent's reference comes from, flown at mission.cruise_speed_mps: its own
// waypoints_m for an independent agent, the mission (the leader's path, which the leader also
// publishes to the followers) otherwise. Throws std::invalid_argument for an unknown id or a
// path that is not valid (validateScenario rules those out).
WaypointPath referencePath(const ScenarioSettings& settings, int agent_id);

}  // namespace dnmpc
