// The terminal ingredients an agent of a scenario flies with (Algorithm 1, line 2): its Q, the
// scaled auxiliary R, S_sum over its in-neighbours, designed at the mission's cruise speed with
// the scenario's method. One definition for the agent core and the analysis (small_gain.h).
#pragma once

#include "common/core/types.h"
#include "common/settings/scenario_settings.h"
#include "common/terminal/terminal_ingredients.h"

namespace dnmpc {

// S_sum = sum over the agent's in-neighbours j of S_ij (interactionWeight).
StateMatrix neighbourWeightSum(const ScenarioSettings& scenario, const AgentSettings& agent);

// Throws as designTerminalIngredients does.
TerminalIngredients designAgentTerminal(const ScenarioSettings& scenario,
                                        const AgentSettings& agent);

}  // namespace dnmpc
