// Every vehicle model dnmpc knows, registered in one place (vehicle_registry.cc): a new model is
// its file, one line there and its test.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/vehicle/vehicle.h"

namespace dnmpc {

struct VehicleModelEntry {
  std::string name;  // as a scenario's vehicle.model names it
  std::function<const VehicleDescription&()> description;
  std::function<std::vector<ParameterSpec>()> parameters;
  std::function<std::unique_ptr<Vehicle>(const ParameterValues&, double sample_time_s)> make;
};

inline constexpr const char* kDefaultVehicleModel = "hovercraft";

// In registration order; the first is the default.
const std::vector<VehicleModelEntry>& vehicleModels();
// The entry of `name`; VehicleModelError naming the registered models when there is none.
const VehicleModelEntry& vehicleModel(const std::string& name);

// A vehicle of model `name` with the given parameters (the rest at their defaults), every key
// and value validated: a VehicleModelError names the model, the key, the value and what is
// accepted.
std::unique_ptr<Vehicle> makeVehicle(const std::string& name,
                                     const std::map<std::string, double>& parameters,
                                     double sample_time_s);

// The listing `dnmpc-scenario models` prints: each model with its states, inputs (name, unit,
// meaning) and parameters (key, unit, default, accepted range, meaning).
std::string describeVehicleModels();

}  // namespace dnmpc
