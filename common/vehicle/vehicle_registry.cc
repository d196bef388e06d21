#include "common/vehicle/vehicle_registry.h"

#include <sstream>

#include "common/vehicle/bicycle.h"
#include "common/vehicle/hovercraft.h"
#include "common/vehicle/multirotor3d.h"
#include "common/vehicle/unicycle.h"

namespace dnmpc {
namespace {

template <typename Model>
VehicleModelEntry entry() {
  return {Model::staticDescription().model, &Model::staticDescription, &Model::parameterSpecs,
          [](const ParameterValues& p, double sample_time_s) -> std::unique_ptr<Vehicle> {
            return std::make_unique<Model>(p, sample_time_s);
          }};
}

}  // namespace

const std::vector<VehicleModelEntry>& vehicleModels() {
  // The registration: one line per model, the default first.
  static const std::vector<VehicleModelEntry> models{
      entry<Hovercraft>(),
      entry<Unicycle>(),
      entry<Multirotor3d>(),
      entry<Bicycle>(),
  };
  return models;
}

const VehicleModelEntry& vehicleModel(const std::string& name) {
  std::string names;
  for (const VehicleModelEntry& e : vehicleModels()) {
    if (e.name == name) return e;
    names += (names.empty() ? "" : ", ") + e.name;
  }
  throw VehicleModelError("model: unknown vehicle model '" + name + "'; expected one of " + names);
}

std::unique_ptr<Vehicle> makeVehicle(const std::string& name,
                                     const std::map<std::string, double>& parameters,
                                     double sample_time_s) {
  const VehicleModelEntry& model = vehicleModel(name);
  ParameterValues values(model.parameters());
  try {
    for (const auto& [key, value] : parameters) values.set(key, value);
    return model.make(values, sample_time_s);
  } catch (const VehicleModelError& e) {
    throw VehicleModelError("vehicle model " + name + ": " + e.what());
  }
}

std::string describeVehicleModels() {
  std::ostringstream out;
  out.precision(6);
  for (const VehicleModelEntry& model : vehicleModels()) {
    const VehicleDescription& d = model.description();
    out << d.model << (d.model == kDefaultVehicleModel ? " (default)" : "") << ": " << d.summary
        << "\n  position: " << d.position_indices.size() << "D\n  states:\n";
    for (const VectorComponent& c : d.states) {
      out << "    " << c.name << " [" << c.unit << "]  " << c.meaning << "\n";
    }
    out << "  inputs:\n";
    for (const VectorComponent& c : d.inputs) {
      out << "    " << c.name << " [" << c.unit << "]  " << c.meaning << "\n";
    }
    out << "  parameters (vehicle: block):\n";
    for (const ParameterSpec& p : model.parameters()) {
      out << "    " << p.key << " [" << p.unit << "] = " << p.default_value << ", "
          << acceptedRange(p) << "  " << p.meaning << "\n";
    }
  }
  return out.str();
}

}  // namespace dnmpc
