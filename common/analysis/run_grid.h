// A run's step reports on a grid: the distinct step times (sorted) against the scenario's
// agents (in scenario order). A multi-process run may miss an agent at some steps (late start,
// early stop); such cells are empty rather than an error.
#pragma once

#include <cstdint>
#include <vector>

#include "common/bus/packets.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc {

class RunGrid {
 public:
  // reports must outlive the grid. Throws RunDataError for an agent id that is not in the
  // scenario or two reports of the same agent at the same time.
  RunGrid(const ScenarioSettings& scenario, const std::vector<AgentStepReport>& reports);

  int timeCount() const { return static_cast<int>(stamps_ns_.size()); }
  int agentCount() const { return static_cast<int>(agent_ids_.size()); }
  const std::vector<std::int64_t>& stamps_ns() const { return stamps_ns_; }
  double time_s(int time_index) const { return static_cast<double>(stamps_ns_[time_index]) * 1e-9; }
  const std::vector<int>& agentIds() const { return agent_ids_; }
  // Index of an agent id in agentIds(), -1 when it is not there.
  int agentIndex(int agent_id) const;
  // The report of an agent at a time, nullptr when the run has none.
  const AgentStepReport* at(int time_index, int agent_index) const {
    return cells_[static_cast<std::size_t>(time_index) * agent_ids_.size() +
                  static_cast<std::size_t>(agent_index)];
  }

 private:
  std::vector<std::int64_t> stamps_ns_;
  std::vector<int> agent_ids_;
  std::vector<const AgentStepReport*> cells_;  // row-major: time, then agent
};

}  // namespace dnmpc
