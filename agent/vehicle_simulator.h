// The plant behind one controller: the true vehicle, which the controller's model
// (common/core/vehicle_model.h) only approximates, as the scenario's `simulation:` section
// describes it (common/settings/scenario_settings.h: SimulationSettings).
//
// One sample time T of the plant from state x with the command u held (zero-order hold):
// `substeps` classical RK4 steps of the hovercraft with the plant's parameters (the model's,
// mass and yaw inertia x mass_factor, dampings x damping_factor), each thruster saturated at
// thrust_limit_n (when > 0), and a force on the vehicle's centre in the world frame: the
// constant wind plus the gust of the period the substep starts in (each component drawn
// N(0, gust_force_n^2) per agent and gust period). A sensor reports the true state plus
// N(0, sigma^2) noise per component, drawn per agent and step. Every draw comes from a
// counter-based generator keyed by (seed, agent, index), so the same scenario gives the same
// plant in the in-process loop and in every process of a multi-process run.
//
// With the defaults the plant is the model exactly: step() returns VehicleModel::step, bit for
// bit, and measure() the true state.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/core/types.h"
#include "common/core/vehicle_model.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc {

class VehicleSimulator {
 public:
  // Throws std::invalid_argument for an agent that is not in the scenario.
  VehicleSimulator(const ScenarioSettings& scenario, int agent_id);

  // The true state one sample time after step `step` (time step T), from x under command u.
  State step(std::uint64_t step, const State& x, const Input& u) const;
  // The same step when the command arrives late: `previous` stays applied for the first
  // switch_s of the step (zero-order hold on the last command received), `command` after it.
  // switch_s <= 0 is step(); switch_s >= T holds `previous` for the whole step.
  State stepHeld(std::uint64_t step, const State& x, const Input& previous, const Input& command,
                 double switch_s) const;
  // The general zero-order hold over step `step`: `held` from the step's start, then each
  // change's input from its offset [s] into the step (offsets non-decreasing, within [0, T);
  // a later one wins at equal offsets). Substeps are shared by where each part ends, at least
  // one RK4 step per part. stepHeld is this with one change.
  struct CommandChange {
    double offset_s = 0.0;
    Input input = Input::Zero();
  };
  State stepSegments(std::uint64_t step, const State& x, const Input& held,
                     const std::vector<CommandChange>& changes) const;
  // The same over changes[0..count) (allocates nothing: the per-step paths use it).
  State stepSegments(std::uint64_t step, const State& x, const Input& held,
                     const CommandChange* changes, std::size_t count) const;
  // What the vehicle's sensors report of its true state x at step `step`.
  State measure(std::uint64_t step, const State& x) const;
  // The disturbance force [N] (wind and gust, world frame) on the vehicle at time_s.
  Vector2 disturbance_n(double time_s) const;
  // True when the plant is the controller's model and the sensors are exact.
  bool exact() const { return exact_dynamics_ && !noisy_; }

  const VehicleParameters& plantParameters() const { return plant_; }

 private:
  State derivative(const State& x, const Input& u, const Vector2& force_n) const;
  // RK4 over [start_s, start_s + duration_s) in `pieces` steps, u held.
  State integrate(const State& x, const Input& u, double start_s, double duration_s,
                  int pieces) const;
  Input saturated(const Input& u) const;
  // A standard normal draw keyed by (stream, index, component).
  double normal(std::uint64_t stream, std::uint64_t index, int component) const;

  int agent_id_;
  SimulationSettings settings_;
  double sample_time_s_;
  VehicleParameters plant_;
  VehicleModel model_;  // the plant's parameters, one RK4 step of T
  bool exact_dynamics_;
  bool noisy_;
};

}  // namespace dnmpc
