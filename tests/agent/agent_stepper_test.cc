// The step both loops share (agent/agent_stepper.h): what it plans from, and how the own
// vehicle moves with the command held.
#include "agent/agent_stepper.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "common/ipopt/ipopt_solver.h"
#include "common/settings/scenario_yaml.h"

namespace dnmpc {
namespace {

// paper_weak with a noisy position sensor, so that the measured state is not the true one.
ScenarioSettings paperWeakWithNoise() {
  const char* root = std::getenv("DNMPC_SOURCE_DIR");
  ScenarioSettings scenario =
      loadScenarioFile(std::string(root != nullptr ? root : ".") + "/scenarios/paper_weak.yaml");
  scenario.simulation.position_noise_m = 0.1;
  return scenario;
}

class AgentStepperTest : public ::testing::Test {
 protected:
  // The leader (agent 1): it hears no one, so the inbox stays empty.
  AgentStepperTest()
      : scenario_(paperWeakWithNoise()),
        delays_(scenario_.delay),
        core_(scenario_, 1, std::make_unique<IpoptSolver>()),
        inbox_(1, delays_),
        plant_(scenario_, 1) {}

  ScenarioSettings scenario_;
  DelayModel delays_;
  AgentCore core_;
  DelayInbox inbox_;
  VehicleSimulator plant_;
};

TEST_F(AgentStepperTest, OwnVehiclePlansFromItsStateAndMovesWithTheCommandHeld) {
  AgentStepper stepper(&core_, &inbox_, scenario_, 1, /*external_vehicle=*/false);
  const State start = core_.settings().initial_state;
  EXPECT_EQ(stepper.state(), start);
  AgentStepOutput out;
  const PlannedFrom from = stepper.plan(0, 0, nullptr, std::nullopt, &out);
  EXPECT_EQ(from.measured_ns, 0);
  EXPECT_EQ(from.predicted_s, 0.0);
  EXPECT_EQ(out.own_state.state, plant_.measure(0, start));  // planned from the sensor
  EXPECT_EQ(out.report.state, start);                        // logged: the true state
  EXPECT_NE(out.own_state.state, out.report.state);
  ASSERT_NE(out.input, Input::Zero());  // the leader accelerates to cruise: a command to hold

  // The command arrives 40 ms into the step: the previous one (zero) is held until then.
  stepper.actuate(0, out.input, 0.04);
  const State after = plant_.stepHeld(0, start, Input::Zero(), out.input, 0.04);
  EXPECT_EQ(stepper.state(), after);
  EXPECT_NE(after, plant_.step(0, start, out.input));
  EXPECT_EQ(stepper.appliedInput(), out.input);
  // A skipped step: the last command stays applied for all of it.
  stepper.coast(1);
  EXPECT_EQ(stepper.state(), plant_.step(1, after, out.input));
}

TEST_F(AgentStepperTest, CompensationPredictsToWhenTheCommandActs) {
  AgentStepper stepper(&core_, &inbox_, scenario_, 1, /*external_vehicle=*/false);
  const State start = core_.settings().initial_state;
  const Input held(1.0, 0.5);
  stepper.actuate(0, held, 0.0);  // the vehicle has received `held`
  const State now = stepper.state();
  AgentStepOutput out;
  const PlannedFrom from = stepper.plan(1, 100'000'000, nullptr, 0.03, &out);
  EXPECT_EQ(from.measurement_age_s, 0.0);
  EXPECT_DOUBLE_EQ(from.predicted_s, 0.03);
  EXPECT_EQ(out.own_state.state, core_.model().predict(plant_.measure(1, now), held, 0.03));
  EXPECT_EQ(out.report.state, now);
  EXPECT_NE(now, start);
}

TEST_F(AgentStepperTest, ExternalVehicleIsMeasuredAndMovedByItsDriver) {
  AgentStepper stepper(&core_, &inbox_, scenario_, 1, /*external_vehicle=*/true);
  AgentStepOutput out;
  EXPECT_THROW(stepper.plan(0, 0, nullptr, std::nullopt, &out), std::invalid_argument);
  EXPECT_TRUE(out.events.empty());  // refused before anything was taken from the inbox
  VehicleMeasurement measurement;
  measurement.agent_id = 1;
  measurement.stamp_ns = -20'000'000;  // 20 ms old at the step
  measurement.state = core_.settings().initial_state;
  measurement.state(kX) += 0.5;
  out = AgentStepOutput();
  const PlannedFrom from = stepper.plan(0, 0, &measurement, 0.01, &out);
  EXPECT_EQ(from.measured_ns, measurement.stamp_ns);
  EXPECT_DOUBLE_EQ(from.measurement_age_s, 0.02);
  EXPECT_DOUBLE_EQ(from.predicted_s, 0.03);  // its age plus the expected delay
  EXPECT_EQ(out.report.state, measurement.state);
  EXPECT_EQ(stepper.state(), measurement.state);
  stepper.actuate(0, out.input, 0.0);
  EXPECT_EQ(stepper.state(), measurement.state);  // the driver moves it, not the agent
  EXPECT_EQ(stepper.appliedInput(), out.input);
}

}  // namespace
}  // namespace dnmpc
