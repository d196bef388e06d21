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

void SimulatedVehicles::advance(std::uint64_t step, std::vector<SimulatedVehicleRow>* rows) {
  for (int id : ids_) {
    Vehicle& vehicle = vehicles_.at(id);
    SimulatedVehicleRow row;
    row.stamp_ns = static_cast<std::int64_t>(step) * sample_time_ns_;
    row.agent_id = id;
    row.state = vehicle.state;
    row.commands = static_cast<int>(vehicle.changes.size());
    row.command_offset_s = vehicle.first_offset_s;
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
