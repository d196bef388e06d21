// One agent as its own process over Fast DDS (the composition root of dnmpc-agent): the
// AgentCore with its Ipopt solver, a DelayInbox, the DDS trajectory bus filtered on the
// in-neighbours, the mission (published by the leader, checked by the followers), the step
// log for the recorder and, in lockstep, the clock protocol of agent/daemon_protocol.h. The
// true vehicle state is simulated here (x+ = model.step(x, u)) from the scenario's initial
// state, as agent/closed_loop.cc does, so a lockstep run reproduces it exactly. When the
// scenario senses nearby agents (AgentCore::sensingEnabled), each step also publishes the state
// it started from on dnmpc/vehicle_state and hands every state received to AgentCore::sense.
//
// Real time: step n starts at the wall-clock tick start + n T (start chosen by the leader and
// published on dnmpc/run_start, or given with start_at_unix_ns); the inbox releases what is due
// at the tick's time n T, so real DDS latency adds on top of the drawn delay; a step that ends
// after the next tick is an overrun, counted and logged (the next step then starts late).
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/bus/daemon_messages.h"
#include "common/bus/trajectory_bus.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc {

enum class DaemonLogLevel { kQuiet = 0, kInfo = 1, kDebug = 2 };

struct DaemonOptions {
  int agent_id = -1;  // must be an agent of the scenario
  DaemonMode mode = DaemonMode::kLockstep;
  int domain_id = 0;                   // DDS domain
  std::string partition;               // DDS partition; runs in different ones never meet
  std::string keystore;                // DDS Security keystore (dnmpc-keys); empty: none
  bool insecure = false;               // no keystore although the profile is off loopback
  double discovery_timeout_s = 120.0;  // waiting for the peers (and the mission, the start)
  double duration_s = -1.0;            // real time: run length (< 0: the scenario's)
  std::int64_t start_at_unix_ns = 0;   // real time: step 0's wall time; 0: the leader's choice
  double start_delay_s = 1.0;          // real time, leader: start this long after discovery
  // Real time: this agent's earlier process died in a run under way; resume it from the
  // recorder's resume point (needs wait_for_recorder) at the next step instead of step 0.
  bool rejoin = false;
  // The vehicle behind the interface (docs/vehicle-interface.md): each step's state is the
  // vehicle's measurement on dnmpc/vehicle_measurement (dnmpc-sim or a real vehicle's driver),
  // the command goes out on dnmpc/vehicle_command; the agent integrates no plant. Without it
  // the agent simulates its own vehicle (agent/vehicle_simulator.h) as the closed loop does.
  bool external_vehicle = false;
  // Real time: predict the measured state forward to when the command will be applied (the
  // recent steps' computing delay, averaged; the command in force held meanwhile), and from an
  // older measurement's stamp to the step's. Off: the controller plans from the measurement
  // as if the command acted at once.
  bool compensate_latency = false;
  // Real time: wait this long after each solve before the command goes out, as a slower
  // computer would (the latency experiment); 0: none.
  double added_compute_delay_s = 0.0;
  bool wait_for_recorder = false;      // real time: wait for dnmpc-record before starting
                                       // (lockstep always waits for it: it is the clock)
  // CPU-time limit per solve (IpoptSettings::max_cpu_time_s): < 0 chooses 0 (no limit) in
  // lockstep, where a time limit would break determinism, and 0.5 T in real time.
  double max_solve_time_s = -1.0;
  int plan_every_steps = 10;         // raw plan in the step log every n-th step (0: never)
  // How the in-neighbours' plans are received (common/bus/trajectory_bus.h): empty chooses
  // reliable in lockstep, which needs it, and best effort in real time; best effort in
  // lockstep is refused.
  std::optional<PlanDelivery> plan_delivery;
  // Lockstep: wait this long for what the tick says the previous step wrote (the clock gives
  // up on a dead writer first); also the longest wait for acknowledgements before a writer
  // replaces a plan copy.
  double delivery_timeout_s = 10.0;
  double clock_timeout_s = 10.0;     // lockstep: give up when the clock is gone this long
  DaemonLogLevel log_level = DaemonLogLevel::kInfo;
  std::vector<std::string> ipopt_options;  // extra Ipopt name=value
};

// A failure with the exit code dnmpc-agent returns for it.
class DaemonError : public std::runtime_error {
 public:
  // 2: configuration (scenario or mission mismatch); 3: peers missing or the clock gone.
  DaemonError(int exit_code, const std::string& message)
      : std::runtime_error(message), exit_code_(exit_code) {}
  int exitCode() const { return exit_code_; }

 private:
  int exit_code_;
};

// The plan delivery the options make: their own, or the mode's (reliable in lockstep, best
// effort in real time).
PlanDelivery planDelivery(const DaemonOptions& options);

// Runs the agent until the run ends (lockstep: the clock's stop tick; real time: the last
// step) or stop_requested becomes true. Returns 0; throws DaemonError, std::invalid_argument
// (bad options) or DdsError. The scenario must be validated.
int runAgentDaemon(const ScenarioSettings& scenario, const DaemonOptions& options,
                   const std::atomic<bool>& stop_requested);

}  // namespace dnmpc
