#include "common/analysis/real_time_timing.h"

#include <algorithm>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace dnmpc {

RealTimeTiming realTimeTiming(const std::vector<DaemonStepRow>& rows, double after_s) {
  RealTimeTiming timing;
  timing.after_s = after_s;
  // Per agent: (time, process CPU) of its rows in the window.
  std::map<std::int32_t, std::vector<std::pair<std::int64_t, double>>> cpu_by_agent;
  for (const DaemonStepRow& row : rows) {
    if (!row.real_time || static_cast<double>(row.time_ns) * 1e-9 < after_s) continue;
    if (row.process_cpu_s >= 0.0) {
      cpu_by_agent[row.agent_id].emplace_back(row.time_ns, row.process_cpu_s);
    }
    ++timing.agent_steps;
    timing.overruns += row.overrun ? 1 : 0;
    timing.deadline_misses += row.deadline_missed ? 1 : 0;
    timing.skipped_steps += row.skipped_before;
    timing.mean_command_delay_ms += row.command_delay_s * 1e3;
    timing.max_command_delay_ms = std::max(timing.max_command_delay_ms, row.command_delay_s * 1e3);
    timing.mean_predicted_ms += row.predicted_s * 1e3;
  }
  double cpu_s = 0.0;
  double sim_s = 0.0;
  for (auto& [agent, samples] : cpu_by_agent) {
    std::sort(samples.begin(), samples.end());
    // One process's CPU time never falls; a fall means records of two processes (an agent
    // restarted with --rejoin), which the records cannot tell apart: such an agent is left out.
    const bool one_process =
        std::is_sorted(samples.begin(), samples.end(),
                       [](const auto& a, const auto& b) { return a.second < b.second; });
    const std::int64_t span_ns = samples.back().first - samples.front().first;
    if (!one_process || span_ns <= 0) continue;
    ++timing.cpu_agents;
    sim_s += static_cast<double>(span_ns) * 1e-9;
    cpu_s += samples.back().second - samples.front().second;
  }
  if (sim_s > 0.0) timing.cpu_s_per_sim_s_per_agent = cpu_s / sim_s;
  if (timing.agent_steps == 0) return timing;
  const double count = static_cast<double>(timing.agent_steps);
  timing.overrun_rate = static_cast<double>(timing.overruns) / count;
  timing.deadline_miss_rate = static_cast<double>(timing.deadline_misses) / count;
  timing.mean_command_delay_ms /= count;
  timing.mean_predicted_ms /= count;
  return timing;
}

}  // namespace dnmpc
