// The real-time timing of a multi-process run (daemon.csv), over the agent-steps from a time
// on: how many overran T, missed their deadline, how many steps were skipped before them, and
// the command delay. One definition for dnmpc-report (metrics.json "real_time_after_5s") and
// the latency experiment. The first seconds are left out because a fleet's start (cold
// solves, the followers' first approach to their slots) is the worst load it meets.
#pragma once

#include <cstdint>
#include <vector>

#include "common/analysis/run_data.h"

namespace dnmpc {

// The window issue 10 and docs/benchmarks.md measure real time in: from t = 5 s.
inline constexpr double kRealTimeSettledAfterS = 5.0;

struct RealTimeTiming {
  double after_s = 0.0;
  std::uint64_t agent_steps = 0;      // real-time rows with t >= after_s
  std::uint64_t overruns = 0;         // of them, longer than T (daemon.csv overrun)
  std::uint64_t deadline_misses = 0;  // of them, ended after their tick + T
  std::uint64_t skipped_steps = 0;    // steps skipped just before them (skipped_before)
  double overrun_rate = 0.0;          // overruns / agent_steps (0 without steps)
  double deadline_miss_rate = 0.0;
  double mean_command_delay_ms = 0.0;
  double max_command_delay_ms = 0.0;
  double mean_predicted_ms = 0.0;
  // Everything the agent processes cost (CPU, all threads) per simulated second and agent over
  // the window: the sum over agents of the CPU between each one's first and last record at or
  // after after_s, over the sum of the simulated time between them (in real time the same as
  // wall time). Left out: agents without two records at different times there, without
  // process_cpu_s, or whose CPU time falls (a restarted process: two processes' clocks);
  // none left gives cpu_agents = 0 and 0.
  int cpu_agents = 0;
  double cpu_s_per_sim_s_per_agent = 0.0;
};

// Lockstep rows are ignored; no real-time row at or after after_s gives agent_steps = 0.
RealTimeTiming realTimeTiming(const std::vector<DaemonStepRow>& rows, double after_s);

}  // namespace dnmpc
