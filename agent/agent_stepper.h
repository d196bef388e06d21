// One control step of one agent, the same in the in-process loop (agent/closed_loop.cc) and in
// the daemon (agent/agent_daemon.cc), so that the two cannot drift apart: the inbox releases
// what is due, the core receives it, the controller plans from the measured state (predicted
// forward to when its command will act, with latency compensation), and afterwards the agent's
// own simulated vehicle moves with the previous command held until the new one arrives.
// The transports (in-memory hub, DDS), the logs and the clocks stay with the callers.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "agent/agent_core.h"
#include "agent/delay_inbox.h"
#include "agent/vehicle_simulator.h"
#include "common/bus/packets.h"

namespace dnmpc {

// How the state a step planned from relates to the step's time.
struct PlannedFrom {
  std::int64_t measured_ns = 0;    // stamp of the measurement
  double measurement_age_s = 0.0;  // now - measured_ns
  double predicted_s = 0.0;        // how far it was predicted ahead (0 without compensation)
};

class AgentStepper {
 public:
  // The own vehicle is the scenario's plant for agent_id (vehicle_simulator.h), starting at
  // the agent's initial state, unless external_vehicle: then a driver moves the vehicle and
  // each plan() is given its measurement. core and inbox must outlive this.
  AgentStepper(AgentCore* core, DelayInbox* inbox, const ScenarioSettings& scenario, int agent_id,
               bool external_vehicle);

  // Step n at now_ns: releases what the inbox holds for now_ns to the core, then solves from
  // the vehicle's measurement (external_vehicle: `measurement`, which then is the state the
  // logs show; else the plant's sensor on the simulated state). With compensation_s set, the
  // state is predicted forward by the measurement's age plus *compensation_s under the command
  // applied last. out->report.state is the true state (simulated, or the measurement).
  PlannedFrom plan(std::uint64_t n, std::int64_t now_ns, const VehicleMeasurement* measurement,
                   std::optional<double> compensation_s, AgentStepOutput* out);

  // After step n: the simulated vehicle keeps the previous command for command_delay_s of the
  // step, then `input` (an external vehicle is moved by its driver: only the command is noted).
  void actuate(std::uint64_t n, const Input& input, double command_delay_s);

  // A step the agent skipped (real time, late): the vehicle keeps the last command all along.
  void coast(std::uint64_t n);

  // Rejoining or resuming: the vehicle is at `state` (the last command stays noted).
  void setState(const State& state) { state_ = state; }
  const State& state() const { return state_; }
  const Input& appliedInput() const { return applied_input_; }

 private:
  AgentCore* core_;
  DelayInbox* inbox_;
  VehicleSimulator plant_;  // unused for an external vehicle
  bool external_vehicle_;
  State state_;
  Input applied_input_ = Input::Zero();  // the last command the vehicle received
  std::vector<TrajectoryPacket> released_;
};

}  // namespace dnmpc
