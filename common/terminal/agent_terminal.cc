#include "common/terminal/agent_terminal.h"

#include "common/core/vehicle_model.h"
#include "common/settings/scenario_graph.h"

namespace dnmpc {

StateMatrix neighbourWeightSum(const ScenarioSettings& scenario, const AgentSettings& agent) {
  StateMatrix sum = StateMatrix::Zero();
  for (int j : agent.in_neighbours)
    sum += interactionWeight(scenario, agent, agentById(scenario, j));
  return sum;
}

TerminalIngredients designAgentTerminal(const ScenarioSettings& scenario,
                                        const AgentSettings& agent) {
  const StateMatrix state_weight = scenario.weights.state_weight_diag.asDiagonal();
  const InputWeight input_weight = scenario.weights.input_weight_diag.asDiagonal();
  const VehicleModel model(agent.vehicle, scenario.horizon.sample_time_s);
  return designTerminalIngredients(
      model, scenario.mission.cruise_speed_mps, state_weight,
      scenario.weights.auxiliary_input_weight_scale * input_weight,
      neighbourWeightSum(scenario, agent), scenario.constraints.max_thrust_n,
      scenario.constraints.max_yaw_rate_radps, scenario.weights.terminal_method);
}

}  // namespace dnmpc
