// The vehicles behind the vehicle interface as dnmpc-sim simulates them, without DDS: one
// VehicleSimulator per vehicle (the plant of the scenario's `simulation:` section, the same
// code as agent/closed_loop.cc), a zero-order hold on the last command each vehicle took, and
// the measurements it publishes at every step's start, and a command watchdog: a vehicle that
// took no command for the timeout applies its safe action, zero thrust, until the next one.
//
// Per step k: take() the commands that arrive during [k T, (k + 1) T) with their offset into
// the step (lockstep: all at offset 0, before the step is integrated), then advance(k)
// integrates every vehicle over the step (VehicleSimulator::stepSegments: the input held from
// the step before until the first command's offset, and so on) and measurements(k + 1) are what
// the sensors report at (k + 1) T. A vehicle without a command in a step keeps the last one.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "agent/vehicle_simulator.h"
#include "common/bus/packets.h"
#include "common/rundir/run_writer.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc {

class SimulatedVehicles {
 public:
  // ids empty: every agent of the scenario. Throws std::invalid_argument for an id that is not
  // in the scenario (or given twice). Vehicles start at their initial states with zero thrust.
  SimulatedVehicles(const ScenarioSettings& scenario, std::vector<int> ids);

  // The command watchdog (docs/vehicle-interface.md): from the moment a vehicle has taken no
  // command for `timeout_ns` of run time (counted from step 0 before its first one) it holds
  // zero thrust until the next command. 0: off (the last command is held for ever).
  void setCommandTimeout(std::int64_t timeout_ns) { command_timeout_ns_ = timeout_ns; }

  // What the watchdog did, in run-time order per vehicle, since the last call.
  struct WatchdogEvent {
    int agent_id = 0;
    std::int64_t time_ns = 0;      // run time
    bool engaged = false;          // true: zero thrust from now; false: a command again
    std::int64_t silent_ns = 0;    // engaged: run time since the last command (or step 0)
  };
  void takeWatchdogEvents(std::vector<WatchdogEvent>* events);
  std::uint64_t watchdogStops() const { return watchdog_stops_; }

  const std::vector<int>& ids() const { return ids_; }
  bool simulates(int agent_id) const { return vehicles_.count(agent_id) > 0; }

  // A command received offset_s into step `step`. Returns "" when taken, else why it is
  // dropped: "unknown_agent" (no vehicle of this simulator), "not_finite" (an input or stamp
  // that is not a number), "stale" (for an earlier step than the command in force, or the same
  // step again), "future" (for a step after `step` + 1: another run's clock).
  std::string take(const VehicleCommand& command, std::uint64_t step, double offset_s);

  // Integrates every vehicle over step `step`, then records its row (true state at the step's
  // start, what was applied).
  void advance(std::uint64_t step, std::vector<SimulatedVehicleRow>* rows);

  // What the sensors report at step `step` (stamp step T), in ids() order.
  void measurements(std::uint64_t step, std::vector<VehicleMeasurement>* out) const;

  // Whether the vehicle took a command meant for step `step` (lockstep: wait until it has).
  bool commanded(int agent_id, std::uint64_t step) const;

  const State& trueState(int agent_id) const { return vehicles_.at(agent_id).state; }

 private:
  struct Vehicle {
    std::unique_ptr<VehicleSimulator> plant;
    State state = State::Zero();
    Input held = Input::Zero();        // in force at the step's start
    std::int64_t held_stamp_ns = -1;   // the step the newest command taken was meant for
    std::vector<VehicleSimulator::CommandChange> changes;  // taken in the current step
    double first_offset_s = -1.0;      // of the first command meant for the current step
    std::int64_t last_command_ns = 0;  // run time the newest command was taken (0: none yet)
    bool safe = false;                 // the watchdog holds zero thrust
  };
  // Inserts the watchdog's zero-thrust change into the vehicle's changes of step `step`.
  void applyWatchdog(int agent_id, std::uint64_t step, Vehicle* vehicle);

  std::int64_t sample_time_ns_;
  std::int64_t command_timeout_ns_ = 0;
  std::uint64_t watchdog_stops_ = 0;
  std::vector<WatchdogEvent> events_;
  std::vector<VehicleSimulator::CommandChange> watched_;  // reused by applyWatchdog
  std::vector<int> ids_;
  std::map<int, Vehicle> vehicles_;
};

}  // namespace dnmpc
