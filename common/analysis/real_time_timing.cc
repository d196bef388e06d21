#include "common/analysis/real_time_timing.h"

#include <algorithm>

namespace dnmpc {

RealTimeTiming realTimeTiming(const std::vector<DaemonStepRow>& rows, double after_s) {
  RealTimeTiming timing;
  timing.after_s = after_s;
  for (const DaemonStepRow& row : rows) {
    if (!row.real_time || static_cast<double>(row.time_ns) * 1e-9 < after_s) continue;
    ++timing.agent_steps;
    timing.overruns += row.overrun ? 1 : 0;
    timing.deadline_misses += row.deadline_missed ? 1 : 0;
    timing.skipped_steps += row.skipped_before;
    timing.mean_command_delay_ms += row.command_delay_s * 1e3;
    timing.max_command_delay_ms = std::max(timing.max_command_delay_ms, row.command_delay_s * 1e3);
    timing.mean_predicted_ms += row.predicted_s * 1e3;
  }
  if (timing.agent_steps == 0) return timing;
  const double count = static_cast<double>(timing.agent_steps);
  timing.overrun_rate = static_cast<double>(timing.overruns) / count;
  timing.deadline_miss_rate = static_cast<double>(timing.deadline_misses) / count;
  timing.mean_command_delay_ms /= count;
  timing.mean_predicted_ms /= count;
  return timing;
}

}  // namespace dnmpc
