// The multi-agent closed loop in one process: every agent's AgentCore stepping together in
// lockstep over the in-memory bus, with the same delay inbox, codec and packets as the DDS
// daemons, so it is deterministic for a scenario seed and serves tests, benchmarks and the
// reference for the multi-process runs.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/bus/packets.h"
#include "common/ipopt/ipopt_solver.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc {

struct ClosedLoopProgress {
  std::uint64_t step = 0;        // steps done
  std::uint64_t steps = 0;       // steps in the run
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double worst_solve_ms = 0.0;   // so far
};

struct ClosedLoopOptions {
  double duration_s = -1.0;      // < 0: the scenario's duration_s
  IpoptSettings solver;          // one Ipopt application per agent
  std::string run_directory;     // empty: keep results in memory only
  int plan_every_steps = 10;     // plans.csv gets every n-th plan (0: none)
  std::function<void(const ClosedLoopProgress&)> progress;  // after every step, if set
};

struct ClosedLoopResult {
  std::vector<AgentStepReport> reports;  // agent by agent within a step, steps in order
  std::uint64_t steps = 0;
  double sim_duration_s = 0.0;
  double wall_time_s = 0.0;
  std::uint64_t packets_sent = 0;
  std::uint64_t packets_accepted = 0;
  std::uint64_t packets_dropped = 0;
};

// Runs the scenario (validated by the caller). Throws std::runtime_error when the run
// directory cannot be written.
ClosedLoopResult runClosedLoop(const ScenarioSettings& scenario, const ClosedLoopOptions& options);

}  // namespace dnmpc
