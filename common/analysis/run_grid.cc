#include "common/analysis/run_grid.h"

#include <algorithm>
#include <string>

#include "common/analysis/run_data.h"

namespace dnmpc {

RunGrid::RunGrid(const ScenarioSettings& scenario, const std::vector<AgentStepReport>& reports) {
  for (const AgentSettings& agent : scenario.agents) agent_ids_.push_back(agent.id);
  stamps_ns_.reserve(reports.size() / std::max<std::size_t>(1, agent_ids_.size()) + 1);
  for (const AgentStepReport& r : reports) stamps_ns_.push_back(r.stamp_ns);
  std::sort(stamps_ns_.begin(), stamps_ns_.end());
  stamps_ns_.erase(std::unique(stamps_ns_.begin(), stamps_ns_.end()), stamps_ns_.end());
  cells_.assign(stamps_ns_.size() * agent_ids_.size(), nullptr);
  for (const AgentStepReport& r : reports) {
    const int agent = agentIndex(r.agent_id);
    if (agent < 0) {
      throw RunDataError("the run has reports of agent " + std::to_string(r.agent_id) +
                         ", which is not in scenario '" + scenario.name +
                         "'; expected the scenario the run was made with");
    }
    const auto time = std::lower_bound(stamps_ns_.begin(), stamps_ns_.end(), r.stamp_ns);
    const std::size_t cell =
        static_cast<std::size_t>(time - stamps_ns_.begin()) * agent_ids_.size() +
        static_cast<std::size_t>(agent);
    if (cells_[cell] != nullptr) {
      throw RunDataError("the run has two reports of agent " + std::to_string(r.agent_id) +
                         " at t = " + std::to_string(static_cast<double>(r.stamp_ns) * 1e-9) +
                         " s; expected one per agent and step");
    }
    cells_[cell] = &r;
  }
}

int RunGrid::agentIndex(int agent_id) const {
  const auto it = std::find(agent_ids_.begin(), agent_ids_.end(), agent_id);
  return it == agent_ids_.end() ? -1 : static_cast<int>(it - agent_ids_.begin());
}

}  // namespace dnmpc
