#include "common/vehicle/vehicle_registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/vehicle/hovercraft.h"

namespace dnmpc {
namespace {

using ::testing::HasSubstr;

std::string errorOf(const std::string& model, const std::map<std::string, double>& parameters) {
  try {
    makeVehicle(model, parameters, 0.1);
  } catch (const VehicleModelError& e) {
    return e.what();
  }
  return "";
}

TEST(VehicleRegistry, ShipsTheThreeModelsWithTheHovercraftFirst) {
  ASSERT_GE(vehicleModels().size(), 3u);
  EXPECT_EQ(vehicleModels().front().name, kDefaultVehicleModel);
  for (const char* name : {"hovercraft", "unicycle", "multirotor3d"}) {
    EXPECT_EQ(vehicleModel(name).name, name);
  }
}

TEST(VehicleRegistry, AnUnknownModelIsRefusedNamingTheRegisteredOnes) {
  const std::string error = errorOf("hovercaft", {});
  EXPECT_THAT(error, HasSubstr("'hovercaft'"));
  EXPECT_THAT(error, HasSubstr("hovercraft, unicycle, multirotor3d"));
}

TEST(VehicleRegistry, AnUnknownParameterIsRefusedNamingTheAcceptedKeys) {
  const std::string error = errorOf("unicycle", {{"max_sped_mps", 1.0}});
  EXPECT_THAT(error, HasSubstr("vehicle model unicycle: max_sped_mps: unknown parameter"));
  EXPECT_THAT(error, HasSubstr("max_speed_mps"));
}

TEST(VehicleRegistry, AValueOutOfRangeIsRefusedNamingKeyValueAndRange) {
  EXPECT_THAT(errorOf("unicycle", {{"max_speed_mps", -1.0}}),
              HasSubstr("max_speed_mps: expected a number in (0, 5] [m/s], found -1"));
  EXPECT_THAT(errorOf("hovercraft", {{"mass_kg", 0.0}}),
              HasSubstr("mass_kg: expected a number > 0 [kg], found 0"));
  EXPECT_THAT(errorOf("multirotor3d", {{"max_tilt_rad", std::nan("")}}),
              HasSubstr("max_tilt_rad: expected a number in (0, 1.4] [rad], found nan"));
}

TEST(VehicleRegistry, AMultirotorThatCannotHoverIsRefused) {
  EXPECT_THAT(errorOf("multirotor3d", {{"max_thrust_mps2", 9.0}}),
              HasSubstr("so that the vehicle can hover"));
  EXPECT_THAT(errorOf("multirotor3d", {{"min_thrust_mps2", 10.0}}),
              HasSubstr("min_thrust_mps2 < gravity_mps2 < max_thrust_mps2"));
}

TEST(VehicleRegistry, ABadSampleTimeIsRefused) {
  EXPECT_THROW(makeVehicle("unicycle", {}, 0.0), VehicleModelError);
  EXPECT_THROW(makeVehicle("hovercraft", {}, -0.1), VehicleModelError);
}

TEST(VehicleRegistry, ParametersReachTheModel) {
  const auto vehicle = makeVehicle("unicycle", {{"max_speed_mps", 0.8}}, 0.1);
  EXPECT_EQ(vehicle->parameters().get("max_speed_mps"), 0.8);
  EXPECT_EQ(vehicle->stateBounds().upper(3), 0.8);
}

TEST(VehicleRegistry, TheListingNamesEveryModelStateInputAndParameter) {
  const std::string listing = describeVehicleModels();
  for (const VehicleModelEntry& model : vehicleModels()) {
    EXPECT_THAT(listing, HasSubstr(model.name + (model.name == kDefaultVehicleModel ? " (default): " : ": ")));
    for (const VectorComponent& c : model.description().states) EXPECT_THAT(listing, HasSubstr(c.name));
    for (const VectorComponent& c : model.description().inputs) EXPECT_THAT(listing, HasSubstr(c.name));
    for (const ParameterSpec& p : model.parameters()) EXPECT_THAT(listing, HasSubstr(p.key));
  }
}

// The hovercraft behind the interface is the agents' VehicleModel, bit for bit.
TEST(Hovercraft, IsTheAgentsVehicleModelBitForBit) {
  const auto vehicle = makeVehicle("hovercraft", {{"mass_kg", 1.3}}, 0.1);
  VehicleParameters p;
  p.mass_kg = 1.3;
  const VehicleModel model(p, 0.1);
  const State x = (State() << 1.0, 2.0, -3.0, 0.5, 0.3, -0.2).finished();
  const Input u(2.5, -1.0);
  StateMatrix a;
  InputMatrix b;
  const State next = model.step(x, u, &a, &b);
  Eigen::MatrixXd va, vb;
  const Eigen::VectorXd vnext = vehicle->step(x, u, &va, &vb);
  EXPECT_EQ(Eigen::VectorXd(next), vnext);
  EXPECT_EQ(Eigen::MatrixXd(a), va);
  EXPECT_EQ(Eigen::MatrixXd(b), vb);
  EXPECT_EQ(Eigen::VectorXd(model.predict(x, u, 0.37)), vehicle->predict(x, u, 0.37));
}

}  // namespace
}  // namespace dnmpc
