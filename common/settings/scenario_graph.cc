#include "common/settings/scenario_graph.h"

#include <stdexcept>
#include <string>

namespace dnmpc {

Topology scenarioTopology(const ScenarioSettings& settings) {
  std::vector<int> ids;
  std::vector<std::vector<int>> in_neighbours;
  for (const AgentSettings& agent : settings.agents) {
    ids.push_back(agent.id);
    in_neighbours.push_back(agent.in_neighbours);
  }
  return Topology(std::move(ids), std::move(in_neighbours));
}

int leaderId(const ScenarioSettings& settings) {
  for (const AgentSettings& agent : settings.agents) {
    if (agent.role == AgentRole::kLeader) return agent.id;
  }
  return -1;
}

StateMatrix interactionWeight(const ScenarioSettings& settings, const AgentSettings& agent,
                              const AgentSettings& neighbour) {
  const WeightSettings& w = settings.weights;
  if (neighbour.role != AgentRole::kFollower) return StateMatrix::Zero();
  const StateMatrix q = w.state_weight_diag.asDiagonal();
  if (agent.role == AgentRole::kFollower) return w.neighbour_weight_scale * q;
  if (agent.role == AgentRole::kLeader) {
    return w.leader_neighbour_weight_scale * w.neighbour_weight_scale * q;
  }
  return StateMatrix::Zero();
}

const AgentSettings& agentById(const ScenarioSettings& settings, int agent_id) {
  for (const AgentSettings& agent : settings.agents) {
    if (agent.id == agent_id) return agent;
  }
  throw std::invalid_argument("scenario '" + settings.name + "' has no agent with id " +
                              std::to_string(agent_id));
}

WaypointPath referencePath(const ScenarioSettings& settings, int agent_id) {
  const AgentSettings& agent = agentById(settings, agent_id);
  const std::vector<Vector2>& waypoints_m =
      agent.role == AgentRole::kIndependent ? agent.waypoints_m : settings.mission.waypoints_m;
  return WaypointPath(waypoints_m, settings.mission.cruise_speed_mps);
}

}  // namespace dnmpc
