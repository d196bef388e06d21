// dnmpc-launch's multi-process mode: one dnmpc-agent per vehicle plus dnmpc-record (the clock
// too, in lockstep) and, with `simulator`, dnmpc-sim for the vehicles, the binaries next to dnmpc-launch, on a random DDS domain and partition
// so that two launches never meet. The recorder's progress line is the launcher's (it shares
// stderr); each agent's output goes to DIR/logs/agent_<id>.log and the recorder's summary to
// DIR/logs/record.log. A stop request (Ctrl-C) is forwarded as SIGINT to every child, then
// SIGKILL after a grace period. At the end every child's exit status is reported, and
// dnmpc-report DIR runs if that program is next to the launcher.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "common/bus/daemon_messages.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc {

// dnmpc-launch --discovery auto uses the discovery server from this many agents on: measured
// with tools/bench/fleet-scale.sh (docs/benchmarks.md, "A fleet of 50"), at 5 agents simple
// discovery
// matched everyone in 0.24 s against 1.04 s for the same CPU; at 20 and 50 the server cost 8 %
// and 20 % less CPU and 5-7 times fewer bytes.
inline constexpr int kDiscoveryServerFromAgents = 20;

// Real time, many agents on one host: the CPU budget of one solve (dnmpc-agent
// --max-solve-time-s) when the user sets none. The agent's own default is T/2, right for an
// agent with a core of its own; agents sharing `cores` (at least 1) get at most
// kSolveBudgetShares times their share of them, T * cores / agents, which is less than T/2 from
// 8 agents per core on. Without it a few long solves (50-100 iterations after skipped steps,
// 40-50 ms of CPU) put the others behind, who then skip steps and solve longer in turn
// (docs/benchmarks.md, "A fleet of 50": 50 agents on 2 cores, the overruns from t = 5 s with and
// without).
inline constexpr double kSolveBudgetShares = 4.0;
double sharedHostSolveBudget_s(double sample_time_s, int agents, int cores);
// Cores this process may run on (sched_getaffinity), at least 1.
int usableCores();

struct MultiProcessOptions {
  std::string scenario_path;  // passed to every child as it is
  std::string out_dir;        // run directory
  DaemonMode mode = DaemonMode::kLockstep;
  double duration_s = -1.0;                // < 0: the scenario's
  int domain_id = -1;                      // < 0: random in 1..200
  std::string partition;                   // empty: random
  std::string bin_dir;                     // empty: the launcher's own directory
  bool progress = true;                    // recorder's progress line on stderr
  bool run_report = true;                  // dnmpc-report DIR at the end, if it exists
  double grace_period_s = 5.0;             // after SIGINT, before SIGKILL
  double discovery_timeout_s = 60.0;       // for the agents and the clock
  std::vector<std::string> ipopt_options;  // passed to every agent
  // >= 0: every agent's --max-solve-time-s; < 0: none in lockstep (the agent's default), in
  // real time sharedHostSolveBudget_s for the scenario's agents on usableCores().
  double max_solve_time_s = -1.0;
  // DDS Security: every child gets --keystore this (empty: none); with secure and no keystore,
  // a keystore for the run is made in out_dir/keystore first.
  std::string keystore;
  bool secure = false;
  // The vehicles as their own process: dnmpc-sim (out_dir/simulator.csv, logs/sim.log) and
  // every agent with --external-vehicle.
  bool simulator = false;
  bool compensate_latency = false;  // every agent's --compensate-latency
  // Every agent's --plan-delivery ("reliable" or "best-effort"); empty: the agents' default
  // (reliable in lockstep, best effort in real time).
  std::string plan_delivery;
  double added_compute_delay_s = 0.0;  // > 0: every agent's --added-compute-delay-ms
  // Discovery: simple (each participant announces to the well-known ports of 127.0.0.1, or as
  // FASTRTPS_DEFAULT_PROFILES_FILE says), or server: the recorder's participant is a Fast DDS
  // discovery server on a free UDP port of 127.0.0.1 and every other child its client
  // (profiles written by tools/profile into out_dir/profiles/).
  bool discovery_server = false;
};

// Returns the launcher's exit code: 0 when every child exited 0, 1 when one failed, 130 when
// interrupted. Throws std::runtime_error when a program is missing or cannot be started.
// Runs dnmpc-report DIR if it is in bin_dir (empty: next to this executable). False only if
// it ran and failed.
bool runReportIfPresent(const std::string& bin_dir, const std::string& out_dir);

int runMultiProcess(const ScenarioSettings& scenario, const MultiProcessOptions& options,
                    const std::atomic<bool>& stop_requested);

}  // namespace dnmpc
