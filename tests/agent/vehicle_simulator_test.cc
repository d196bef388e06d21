// The plant behind the controllers (agent/vehicle_simulator.h): the model exactly by default,
// and each disturbance against what physics says it must do.
#include "agent/vehicle_simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "common/core/vehicle_model.h"
#include "common/settings/scenario_yaml.h"

namespace dnmpc {
namespace {

ScenarioSettings paperWeak() {
  const char* root = std::getenv("DNMPC_SOURCE_DIR");
  return loadScenarioFile(std::string(root != nullptr ? root : ".") + "/scenarios/paper_weak.yaml");
}

// Heading east at rest, thrust u on both thrusters, for `steps` steps from step 0.
State straightRun(const VehicleSimulator& plant, double thrust_n, int steps) {
  State x = State::Zero();
  for (int n = 0; n < steps; ++n) {
    x = plant.step(static_cast<std::uint64_t>(n), x, Input(thrust_n, thrust_n));
  }
  return x;
}

TEST(VehicleSimulator, WithTheDefaultsThePlantIsTheModelBitForBit) {
  const ScenarioSettings scenario = paperWeak();
  for (const AgentSettings& agent : scenario.agents) {
    const VehicleSimulator plant(scenario, agent.id);
    const VehicleModel model(agent.vehicle, scenario.horizon.sample_time_s);
    EXPECT_TRUE(plant.exact());
    State x = agent.initial_state;
    for (int n = 0; n < 50; ++n) {
      const Input u(0.5 + 0.1 * n, 1.5 - 0.05 * n);
      EXPECT_EQ(plant.step(static_cast<std::uint64_t>(n), x, u), model.step(x, u));
      EXPECT_EQ(plant.measure(static_cast<std::uint64_t>(n), x), x);
      x = model.step(x, u);
    }
  }
  EXPECT_THROW(VehicleSimulator(scenario, 42), std::invalid_argument);
}

// m v' = -mu v + F: a vehicle without thrust in a steady wind F reaches F / mu downwind.
TEST(VehicleSimulator, ASteadyWindCarriesACoastingVehicleAtForceOverDamping) {
  ScenarioSettings scenario = paperWeak();
  scenario.simulation.wind_force_n = Vector2(0.5, -0.2);
  const VehicleSimulator plant(scenario, 1);
  EXPECT_FALSE(plant.exact());
  const double mu = scenario.agents[0].vehicle.linear_damping_nspm;
  const State x = straightRun(plant, 0.0, 400);  // 40 s, time constant m / mu = 3.3 s
  EXPECT_NEAR(x(kVx), 0.5 / mu, 1e-3);
  EXPECT_NEAR(x(kVy), -0.2 / mu, 1e-3);
  EXPECT_EQ(x(kTheta), 0.0);  // a force on the centre turns nothing
}

// From rest under thrust F = 2u along the heading: v(t) = F / mu (1 - exp(-mu t / m)).
TEST(VehicleSimulator, MassAndDampingMismatchChangeTheResponseAsTheOdeSays) {
  ScenarioSettings scenario = paperWeak();
  scenario.simulation.mass_factor = 1.2;
  scenario.simulation.damping_factor = 0.8;
  const VehicleSimulator plant(scenario, 1);
  const VehicleParameters& p = scenario.agents[0].vehicle;
  const double m = 1.2 * p.mass_kg;
  const double mu = 0.8 * p.linear_damping_nspm;
  EXPECT_DOUBLE_EQ(plant.plantParameters().mass_kg, m);
  EXPECT_DOUBLE_EQ(plant.plantParameters().yaw_inertia_kgm2, 1.2 * p.yaw_inertia_kgm2);
  EXPECT_DOUBLE_EQ(plant.plantParameters().yaw_damping_nmsprad, 0.8 * p.yaw_damping_nmsprad);
  const double thrust = 1.0;  // per thruster
  for (int steps : {5, 20, 80}) {
    const double t = 0.1 * steps;
    const State x = straightRun(plant, thrust, steps);
    EXPECT_NEAR(x(kVx), 2.0 * thrust / mu * (1.0 - std::exp(-mu * t / m)), 1e-6) << t;
  }
}

TEST(VehicleSimulator, ThrustersSaturateAtTheLimit) {
  ScenarioSettings scenario = paperWeak();
  scenario.simulation.thrust_limit_n = 2.0;
  const VehicleSimulator limited(scenario, 1);
  const State x = scenario.agents[0].initial_state;
  EXPECT_EQ(limited.step(0, x, Input(6.0, -6.0)), limited.step(0, x, Input(2.0, -2.0)));
  EXPECT_EQ(limited.step(0, x, Input(1.0, -1.5)),
            VehicleSimulator(paperWeak(), 1).step(0, x, Input(1.0, -1.5)));
}

// A late command: the previous one (here none, from rest) holds until it arrives, so the
// vehicle starts to accelerate only then: v(T) = F / mu (1 - exp(-mu (T - d) / m)).
TEST(VehicleSimulator, ALateCommandTakesEffectWhenItArrives) {
  ScenarioSettings scenario = paperWeak();
  scenario.simulation.substeps = 16;
  const VehicleSimulator plant(scenario, 1);
  const VehicleParameters& p = scenario.agents[0].vehicle;
  const State rest = State::Zero();
  const Input none = Input::Zero();
  const Input thrust(1.0, 1.0);
  EXPECT_EQ(plant.stepHeld(0, rest, none, thrust, 0.0), plant.step(0, rest, thrust));
  EXPECT_EQ(plant.stepHeld(0, rest, none, thrust, 0.1), plant.step(0, rest, none));
  EXPECT_EQ(plant.stepHeld(0, rest, none, thrust, 0.25), plant.step(0, rest, none));
  for (double delay_s : {0.01, 0.03, 0.07}) {
    const State x = plant.stepHeld(0, rest, none, thrust, delay_s);
    const double expected = 2.0 / p.linear_damping_nspm *
                            (1.0 - std::exp(-p.linear_damping_nspm * (0.1 - delay_s) / p.mass_kg));
    EXPECT_NEAR(x(kVx), expected, 1e-9) << delay_s;
  }
}

// The general hold: thrust from 0.02 s, none from 0.06 s (straight from rest: the exact
// flow of m v' = 2 u - mu1 v piece by piece); a change at 0 only replaces the held input, one
// at or after T changes nothing in this step.
TEST(VehicleSimulator, SegmentsHoldEachCommandFromItsOffset) {
  ScenarioSettings scenario = paperWeak();
  scenario.simulation.substeps = 20;
  const VehicleSimulator plant(scenario, 1);
  const VehicleParameters& p = scenario.agents[0].vehicle;
  const State rest = State::Zero();
  const Input none = Input::Zero();
  const Input thrust(1.0, 1.0);
  using Change = VehicleSimulator::CommandChange;
  const State x = plant.stepSegments(0, rest, none, {Change{0.02, thrust}, Change{0.06, none}});
  const double rate = p.linear_damping_nspm / p.mass_kg;
  const double expected = 2.0 / p.linear_damping_nspm * (1.0 - std::exp(-rate * 0.04)) *
                          std::exp(-rate * 0.04);
  EXPECT_NEAR(x(kVx), expected, 1e-9);
  EXPECT_EQ(plant.stepSegments(0, rest, none, {Change{0.0, thrust}}), plant.step(0, rest, thrust));
  EXPECT_EQ(plant.stepSegments(0, rest, thrust, {Change{0.1, none}, Change{0.3, none}}),
            plant.step(0, rest, thrust));
  EXPECT_EQ(plant.stepSegments(0, rest, thrust, {}), plant.step(0, rest, thrust));
}

// RK4 is fourth order: more substeps approach the exact flow, each halving of h much closer.
TEST(VehicleSimulator, SubstepsConvergeToTheExactFlow) {
  const auto endState = [](int substeps) {
    ScenarioSettings scenario = paperWeak();
    scenario.simulation.substeps = substeps;
    scenario.simulation.wind_force_n = Vector2(0.3, 0.1);
    const VehicleSimulator plant(scenario, 1);
    State x = State::Zero();
    x(kVx) = 3.0;
    x(kOmega) = 0.8;
    for (int n = 0; n < 30; ++n) x = plant.step(static_cast<std::uint64_t>(n), x, Input(1.5, 0.5));
    return x;
  };
  const State reference = endState(256);
  const double error1 = (endState(1) - reference).norm();
  const double error2 = (endState(2) - reference).norm();
  const double error4 = (endState(4) - reference).norm();
  EXPECT_GT(error1, 0.0);
  EXPECT_LT(error2, error1 / 8.0);  // 2^4 = 16 in the limit
  EXPECT_LT(error4, error2 / 8.0);
}

// Seeded draws: the same (seed, agent, step) gives the same value in every process; the
// sample moments match the settings (n = 20000: the standard error of a std. dev. is 0.5 %).
TEST(VehicleSimulator, NoiseAndGustsAreSeededGaussiansOfTheGivenSpread) {
  ScenarioSettings scenario = paperWeak();
  scenario.simulation.position_noise_m = 0.2;
  scenario.simulation.heading_noise_rad = 0.01;
  scenario.simulation.gust_force_n = 0.5;
  scenario.simulation.gust_period_s = 0.5;
  const VehicleSimulator a1(scenario, 1);
  const VehicleSimulator again(scenario, 1);
  const VehicleSimulator a2(scenario, 2);
  const State x = scenario.agents[0].initial_state;
  EXPECT_EQ(a1.measure(7, x), again.measure(7, x));
  EXPECT_NE(a1.measure(7, x), a1.measure(8, x));
  EXPECT_NE(a1.measure(7, x), a2.measure(7, x));
  EXPECT_EQ(a1.measure(7, x)(kVx), x(kVx));  // no velocity noise set
  // A gust holds for its period, then changes.
  EXPECT_EQ(a1.disturbance_n(1.0), a1.disturbance_n(1.49));
  EXPECT_NE(a1.disturbance_n(1.0), a1.disturbance_n(1.5));

  constexpr int kSamples = 20000;
  double sum = 0.0;
  double sum_sq = 0.0;
  double gust_sum_sq = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const double e = a1.measure(static_cast<std::uint64_t>(n), x)(kX) - x(kX);
    sum += e;
    sum_sq += e * e;
    const double g = a1.disturbance_n(0.5 * n)(1);
    gust_sum_sq += g * g;
  }
  const double mean = sum / kSamples;
  EXPECT_LT(std::abs(mean), 4.0 * 0.2 / std::sqrt(kSamples));
  EXPECT_NEAR(std::sqrt(sum_sq / kSamples - mean * mean), 0.2, 0.2 * 0.03);
  EXPECT_NEAR(std::sqrt(gust_sum_sq / kSamples), 0.5, 0.5 * 0.03);
}

}  // namespace
}  // namespace dnmpc
