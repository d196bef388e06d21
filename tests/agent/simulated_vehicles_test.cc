// dnmpc-sim's vehicles without DDS (agent/simulated_vehicles.h): the closed loop's plant when
// every command comes at its step's start, the zero-order hold when one does not, and the
// commands a hostile or confused writer sends dropped with their reason; the command watchdog
// is exactly a zero command at the moment the timeout runs out, and off at 0.
#include "agent/simulated_vehicles.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <vector>

#include "common/settings/scenario_yaml.h"

namespace dnmpc {
namespace {

ScenarioSettings disturbedPaper() {
  const char* root = std::getenv("DNMPC_SOURCE_DIR");
  ScenarioSettings scenario =
      loadScenarioFile(std::string(root != nullptr ? root : ".") + "/scenarios/paper_weak.yaml");
  scenario.simulation.substeps = 4;
  scenario.simulation.gust_force_n = 0.5;
  scenario.simulation.mass_factor = 1.2;
  scenario.simulation.position_noise_m = 0.05;
  return scenario;
}

VehicleCommand commandFor(int id, std::int64_t stamp_ns, const Input& u) {
  VehicleCommand command;
  command.agent_id = id;
  command.stamp_ns = stamp_ns;
  command.input = u;
  return command;
}

constexpr std::int64_t kStep_ns = 100'000'000;  // paper_weak's T

TEST(SimulatedVehicles, CommandsAtEachStepsStartFlyThePlantOfTheClosedLoop) {
  const ScenarioSettings scenario = disturbedPaper();
  SimulatedVehicles vehicles(scenario, {});
  ASSERT_EQ(vehicles.ids(), (std::vector<int>{1, 2, 3, 4, 5}));
  std::vector<VehicleSimulator> plants;
  std::vector<State> states;
  for (const AgentSettings& agent : scenario.agents) {
    plants.emplace_back(scenario, agent.id);
    states.push_back(agent.initial_state);
  }
  std::vector<SimulatedVehicleRow> rows;
  std::vector<VehicleMeasurement> measured;
  for (std::uint64_t k = 0; k < 30; ++k) {
    measured.clear();
    vehicles.measurements(k, &measured);
    ASSERT_EQ(measured.size(), 5u);
    rows.clear();
    for (std::size_t i = 0; i < 5; ++i) {
      EXPECT_EQ(measured[i].stamp_ns, static_cast<std::int64_t>(k) * kStep_ns);
      EXPECT_EQ(measured[i].state, plants[i].measure(k, states[i]));
      const Input u(0.3 * static_cast<double>(i), 1.0 - 0.02 * static_cast<double>(k));
      EXPECT_EQ(vehicles.take(commandFor(vehicles.ids()[i], measured[i].stamp_ns, u), k, 0.0), "");
      EXPECT_TRUE(vehicles.commanded(vehicles.ids()[i], k));
      states[i] = plants[i].step(k, states[i], u);
    }
    vehicles.advance(k, &rows);
    ASSERT_EQ(rows.size(), 5u);
    for (std::size_t i = 0; i < 5; ++i) {
      EXPECT_EQ(rows[i].commands, 1);
      EXPECT_EQ(rows[i].command_offset_s, 0.0);
      EXPECT_EQ(vehicles.trueState(vehicles.ids()[i]), states[i]);
    }
  }
}

TEST(SimulatedVehicles, AVehicleWithoutACommandHoldsTheLastOne) {
  const ScenarioSettings scenario = disturbedPaper();
  SimulatedVehicles vehicles(scenario, {2});
  const VehicleSimulator plant(scenario, 2);
  State x = scenario.agents[1].initial_state;
  const Input u(2.0, 1.0);
  ASSERT_EQ(vehicles.take(commandFor(2, 0, u), 0, 0.0), "");
  std::vector<SimulatedVehicleRow> rows;
  vehicles.advance(0, &rows);
  x = plant.step(0, x, u);
  vehicles.advance(1, &rows);  // no command for step 1
  x = plant.step(1, x, u);
  EXPECT_EQ(vehicles.trueState(2), x);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].commands, 0);
  EXPECT_LT(rows[1].command_offset_s, 0.0);
  EXPECT_EQ(rows[1].input, u);
  EXPECT_FALSE(vehicles.commanded(2, 1));
  // A late command (for step 1, arriving 30 ms into step 2) acts from its arrival.
  const Input late(0.0, 0.0);
  ASSERT_EQ(vehicles.take(commandFor(2, kStep_ns, late), 2, 0.03), "");
  vehicles.advance(2, &rows);
  EXPECT_EQ(vehicles.trueState(2), plant.stepHeld(2, x, u, late, 0.03));
  EXPECT_LT(rows[2].command_offset_s, 0.0);  // it was not meant for step 2
}

TEST(SimulatedVehicles, BadCommandsAreDroppedWithTheirReason) {
  SimulatedVehicles vehicles(disturbedPaper(), {1, 3});
  const Input u(1.0, 1.0);
  EXPECT_EQ(vehicles.take(commandFor(2, 0, u), 0, 0.0), "unknown_agent");
  EXPECT_EQ(vehicles.take(commandFor(1, 0, Input(std::nan(""), 0.0)), 0, 0.0), "not_finite");
  EXPECT_EQ(vehicles.take(commandFor(1, 0, u), 0, std::numeric_limits<double>::infinity()),
            "not_finite");
  EXPECT_EQ(vehicles.take(commandFor(1, 5 * kStep_ns, u), 0, 0.0), "future");
  EXPECT_EQ(vehicles.take(commandFor(1, 0, u), 0, 0.0), "");
  EXPECT_EQ(vehicles.take(commandFor(1, 0, u), 0, 0.01), "stale");  // the same step again
  EXPECT_EQ(vehicles.take(commandFor(1, kStep_ns, u), 0, 0.05), "");  // one step ahead: taken
  EXPECT_EQ(vehicles.take(commandFor(1, 0, u), 0, 0.06), "stale");
  EXPECT_THROW(SimulatedVehicles(disturbedPaper(), {9}), std::invalid_argument);
  EXPECT_THROW(SimulatedVehicles(disturbedPaper(), {1, 1}), std::invalid_argument);
}

// The watchdog, 0.5 s: commands of (2, 1) N for steps 0..2 and none after, then one at step 10.
// From 0.2 s + 0.5 s = step 7's start the vehicle flies as if it had been commanded zero
// thrust there (states equal to those of a twin given that command), the event says when and
// after how long, and the command of step 10 releases it. Every vehicle of the scenario:
// vehicle 2 is commanded every step and never stopped.
TEST(SimulatedVehicles, TheWatchdogIsAZeroCommandWhenTheTimeoutRunsOut) {
  const ScenarioSettings scenario = disturbedPaper();
  SimulatedVehicles watched(scenario, {2, 3});
  watched.setCommandTimeout(500'000'000);
  SimulatedVehicles twin(scenario, {2, 3});  // no watchdog: commanded zero instead
  const Input thrust(2.0, 1.0);
  std::vector<SimulatedVehicleRow> rows;
  std::vector<SimulatedVehicleRow> twin_rows;
  std::vector<SimulatedVehicles::WatchdogEvent> events;
  for (std::uint64_t k = 0; k < 14; ++k) {
    const std::int64_t stamp = static_cast<std::int64_t>(k) * kStep_ns;
    ASSERT_EQ(watched.take(commandFor(2, stamp, thrust), k, 0.0), "");
    ASSERT_EQ(twin.take(commandFor(2, stamp, thrust), k, 0.0), "");
    if (k <= 2 || k == 10) {
      ASSERT_EQ(watched.take(commandFor(3, stamp, thrust), k, 0.0), "");
      ASSERT_EQ(twin.take(commandFor(3, stamp, thrust), k, 0.0), "");
    } else if (k == 7) {
      ASSERT_EQ(twin.take(commandFor(3, stamp, Input::Zero()), k, 0.0), "");
    }
    rows.clear();
    twin_rows.clear();
    watched.advance(k, &rows);
    twin.advance(k, &twin_rows);
    ASSERT_EQ(rows.size(), 2u);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      EXPECT_EQ(rows[i].state, twin_rows[i].state) << "step " << k << " vehicle " << rows[i].agent_id;
      EXPECT_EQ(rows[i].input, twin_rows[i].input) << "step " << k;
    }
    EXPECT_EQ(rows[1].input, (k >= 7 && k < 10) ? Input::Zero() : thrust) << "step " << k;
    watched.takeWatchdogEvents(&events);
  }
  EXPECT_EQ(watched.trueState(3), twin.trueState(3));
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].agent_id, 3);
  EXPECT_TRUE(events[0].engaged);
  EXPECT_EQ(events[0].time_ns, 7 * kStep_ns);
  EXPECT_EQ(events[0].silent_ns, 5 * kStep_ns);
  EXPECT_FALSE(events[1].engaged);
  EXPECT_EQ(events[1].time_ns, 10 * kStep_ns);
  EXPECT_EQ(watched.watchdogStops(), 1u);
}

// In real time the timeout runs out inside a step: a command taken 30 ms into step 2 stops the
// vehicle 30 ms into step 7, as a zero command taken there would. Without a command ever, it
// engages at the timeout, on zero thrust already. At 0 it is off: the command is held.
TEST(SimulatedVehicles, TheWatchdogEngagesWithinAStepAndNotWhenOff) {
  const ScenarioSettings scenario = disturbedPaper();
  SimulatedVehicles watched(scenario, {1, 4});
  watched.setCommandTimeout(500'000'000);
  SimulatedVehicles twin(scenario, {1, 4});
  SimulatedVehicles off(scenario, {1});
  const Input thrust(1.5, 1.5);
  std::vector<SimulatedVehicles::WatchdogEvent> events;
  std::vector<SimulatedVehicleRow> rows;
  for (std::uint64_t k = 0; k < 10; ++k) {
    const std::int64_t stamp = static_cast<std::int64_t>(k) * kStep_ns;
    if (k <= 2) {
      ASSERT_EQ(watched.take(commandFor(1, stamp, thrust), k, 0.03), "");
      ASSERT_EQ(twin.take(commandFor(1, stamp, thrust), k, 0.03), "");
      ASSERT_EQ(off.take(commandFor(1, stamp, thrust), k, 0.03), "");
    } else if (k == 7) {
      ASSERT_EQ(twin.take(commandFor(1, stamp, Input::Zero()), k, 0.03), "");
    }
    watched.advance(k, nullptr);
    twin.advance(k, nullptr);
    rows.clear();
    off.advance(k, &rows);
    EXPECT_EQ(rows.at(0).input, thrust) << "step " << k;
    watched.takeWatchdogEvents(&events);
    EXPECT_EQ(watched.trueState(1), twin.trueState(1)) << "step " << k;
  }
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].agent_id, 4);  // never commanded: at the timeout
  EXPECT_EQ(events[0].time_ns, 5 * kStep_ns);
  EXPECT_EQ(events[1].agent_id, 1);
  EXPECT_EQ(events[1].time_ns, 7 * kStep_ns + 30'000'000);
  EXPECT_EQ(events[1].silent_ns, 500'000'000);
  std::vector<SimulatedVehicles::WatchdogEvent> none;
  off.takeWatchdogEvents(&none);
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace dnmpc
