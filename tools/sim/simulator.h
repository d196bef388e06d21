// dnmpc-sim: the vehicles of a scenario as their own process, behind the vehicle interface
// (idl/dnmpc.idl: VehicleMeasurement, VehicleCommand) that the agents use with
// --external-vehicle and a real vehicle's driver would speak instead
// (agent/simulated_vehicles.h has the physics; this is the DDS loop around it).
//
// Lockstep (the agents' and the clock's mode): measurements of step 0 once every simulated
// vehicle's agent matched; at each tick n of dnmpc-record --clock, the commands of step n - 1
// of the agents the tick lists (they finished that step) are waited for (up to the delivery
// timeout, then the vehicle holds its last command, counted), every vehicle is integrated over
// step n - 1 and the measurements of step n are published; the stop tick ends it. No timing
// enters: the run is the in-process loop's, byte for byte.
//
// Both: a vehicle that took no command for options.command_timeout_s of run time applies zero
// thrust (its safe action) until the next command, and the log says when (the watchdog).
//
// Real time: step 0 at the run's start (the leader's dnmpc/run_start, or start_at_unix_ns);
// through each period the commands are applied when they arrive (zero-order hold: the previous
// one until then), at the period's end the vehicles are integrated and the next measurements
// published, for the run's steps.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "common/bus/daemon_messages.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc {

struct SimulatorOptions {
  std::vector<int> ids;   // vehicles to simulate; empty: every agent of the scenario
  DaemonMode mode = DaemonMode::kLockstep;
  int domain_id = 0;
  std::string partition;
  // DDS Security: authenticate as "simulator" of this keystore (with one --id N: driver_N)
  std::string keystore;
  bool insecure = false;  // no keystore although the profile is off loopback
  std::string out_dir;    // simulator.csv goes here; empty: no log
  double duration_s = -1.0;             // real time: run length (< 0: the scenario's)
  std::int64_t start_at_unix_ns = 0;    // real time: step 0's wall time; 0: the leader's choice
  double discovery_timeout_s = 120.0;   // waiting for the agents (and the clock, the start)
  double delivery_timeout_s = 10.0;     // lockstep: waiting for a step's commands
  double clock_timeout_s = 10.0;        // lockstep: give up when the clock is gone this long
  // The command watchdog: a vehicle without a command for this long (run time) applies zero
  // thrust until the next one; 0: off (agent/simulated_vehicles.h).
  double command_timeout_s = 0.5;
  bool quiet = false;
};

// What a run of the simulator counted (also printed at its end).
struct SimulatorSummary {
  std::uint64_t steps = 0;             // steps integrated
  std::uint64_t commands_taken = 0;
  std::uint64_t commands_dropped = 0;  // unknown vehicle, not finite, stale, future
  std::uint64_t held_steps = 0;        // vehicle-steps without a command meant for the step
  std::uint64_t command_timeouts = 0;  // lockstep: a listed agent's command did not come
  std::uint64_t watchdog_stops = 0;    // times a vehicle's watchdog applied zero thrust
};

// Runs until the stop tick (lockstep), the last step (real time) or stop_requested. Returns
// 0; throws DaemonError (3: agents or clock missing; 2: configuration), std::invalid_argument
// (bad options) or DdsError. The scenario must be validated.
int runSimulator(const ScenarioSettings& scenario, const SimulatorOptions& options,
                 const std::atomic<bool>& stop_requested, SimulatorSummary* summary = nullptr);

}  // namespace dnmpc
