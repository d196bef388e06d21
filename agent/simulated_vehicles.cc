#include "agent/simulated_vehicles.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "agent/daemon_protocol.h"

namespace dnmpc {

SimulatedVehicles::SimulatedVehicles(const ScenarioSettings& scenario, std::vector<int> ids)
    : sample_time_ns_(sampleTimeNs(scenario)), ids_(std::move(ids)) {
  if (ids_.empty()) {
    for (const AgentSettings& agent : scenario.agents) ids_.push_back(agent.id);
  }
  for (int id : ids_) {
    const auto agent = std::find_if(scenario.agents.begin(), scenario.agents.end(),
                                    [&](const AgentSettings& a) { return a.id == id; });
    if (agent == scenario.agents.end()) {
      throw std::invalid_argument("vehicle " + std::to_string(id) + " is not an agent of scenario '" +
                                  scenario.name + "'");
    }
    Vehicle vehicle;
    vehicle.plant = std::make_unique<VehicleSimulator>(scenario, id);
    vehicle.state = agent->initial_state;
    if (!vehicles_.emplace(id, std::move(vehicle)).second) {
      throw std::invalid_argument("vehicle " + std::to_string(id) + " given twice");
    }
  }
}

std::string SimulatedVehicles::take(const VehicleCommand& command, std::uint64_t step,
                                    double offset_s) {
  const auto found = vehicles_.find(command.agent_id);
  if (found == vehicles_.end()) return "unknown_agent";
  Vehicle& vehicle = found->second;
  if (!command.input.allFinite() || !std::isfinite(offset_s)) return "not_finite";
  const std::int64_t step_ns = static_cast<std::int64_t>(step) * sample_time_ns_;
  if (command.stamp_ns > step_ns + sample_time_ns_) return "future";
  if (command.stamp_ns <= vehicle.held_stamp_ns) return "stale";
  vehicle.changes.push_back({offset_s, command.input});
  if (command.stamp_ns == step_ns && vehicle.first_offset_s < 0.0) {
    vehicle.first_offset_s = std::max(offset_s, 0.0);
  }
  vehicle.held_stamp_ns = command.stamp_ns;
  return "";
}

bool SimulatedVehicles::commanded(int agent_id, std::uint64_t step) const {
  const auto found = vehicles_.find(agent_id);
  return found != vehicles_.end() &&
         found->second.held_stamp_ns >= static_cast<std::int64_t>(step) * sample_time_ns_;
}

void SimulatedVehicles::takeWatchdogEvents(std::vector<WatchdogEvent>* events) {
  events->insert(events->end(), events_.begin(), events_.end());
  events_.clear();
}

void SimulatedVehicles::applyWatchdog(int agent_id, std::uint64_t step, Vehicle* vehicle) {
  const std::int64_t step_ns = static_cast<std::int64_t>(step) * sample_time_ns_;
  const std::int64_t end_ns = step_ns + sample_time_ns_;
  watched_.clear();
  auto engageBefore = [&](std::int64_t until_ns) {
    const std::int64_t engage_ns = vehicle->last_command_ns + command_timeout_ns_;
    if (vehicle->safe || engage_ns >= until_ns) return;
    const std::int64_t at_ns = std::max(engage_ns, step_ns);
    // Divided, not multiplied by 1e-9: 30 ms is then the double 0.03 a command would carry.
    watched_.push_back({static_cast<double>(at_ns - step_ns) / 1e9, Input::Zero()});
    vehicle->safe = true;
    ++watchdog_stops_;
    events_.push_back({agent_id, at_ns, true, at_ns - vehicle->last_command_ns});
  };
  for (const VehicleSimulator::CommandChange& change : vehicle->changes) {
    const std::int64_t at_ns = step_ns + std::llround(change.offset_s * 1e9);
    engageBefore(at_ns);
    watched_.push_back(change);
    vehicle->last_command_ns = at_ns;
    if (vehicle->safe) {
      vehicle->safe = false;
      events_.push_back({agent_id, at_ns, false, 0});
    }
  }
  engageBefore(end_ns);
  vehicle->changes.swap(watched_);
}

void SimulatedVehicles::advance(std::uint64_t step, std::vector<SimulatedVehicleRow>* rows) {
  for (int id : ids_) {
    Vehicle& vehicle = vehicles_.at(id);
    SimulatedVehicleRow row;
    row.stamp_ns = static_cast<std::int64_t>(step) * sample_time_ns_;
    row.agent_id = id;
    row.state = vehicle.state;
    row.commands = static_cast<int>(vehicle.changes.size());
    row.command_offset_s = vehicle.first_offset_s;
    if (command_timeout_ns_ > 0) applyWatchdog(id, step, &vehicle);
    vehicle.state = vehicle.plant->stepSegments(step, vehicle.state, vehicle.held, vehicle.changes);
    if (!vehicle.changes.empty()) vehicle.held = vehicle.changes.back().input;
    row.input = vehicle.held;
    vehicle.changes.clear();
    vehicle.first_offset_s = -1.0;
    if (rows != nullptr) rows->push_back(row);
  }
}

void SimulatedVehicles::measurements(std::uint64_t step,
                                     std::vector<VehicleMeasurement>* out) const {
  for (int id : ids_) {
    const Vehicle& vehicle = vehicles_.at(id);
    VehicleMeasurement measurement;
    measurement.agent_id = id;
    measurement.stamp_ns = static_cast<std::int64_t>(step) * sample_time_ns_;
    measurement.state = vehicle.plant->measure(step, vehicle.state);
    out->push_back(measurement);
  }
}

}  // namespace dnmpc
