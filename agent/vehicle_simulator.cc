#include "agent/vehicle_simulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "agent/delay_model.h"  // mix64

namespace dnmpc {
namespace {

const AgentSettings& agentIn(const ScenarioSettings& scenario, int agent_id) {
  for (const AgentSettings& agent : scenario.agents) {
    if (agent.id == agent_id) return agent;
  }
  throw std::invalid_argument("vehicle simulator: agent " + std::to_string(agent_id) +
                              " is not in scenario '" + scenario.name + "'");
}

VehicleParameters plantOf(const VehicleParameters& model, const SimulationSettings& simulation) {
  VehicleParameters plant = model;
  plant.mass_kg *= simulation.mass_factor;
  plant.yaw_inertia_kgm2 *= simulation.mass_factor;
  plant.linear_damping_nspm *= simulation.damping_factor;
  plant.yaw_damping_nmsprad *= simulation.damping_factor;
  return plant;
}

// Streams of the generator: one per kind of draw.
constexpr std::uint64_t kGustStream = 1;
constexpr std::uint64_t kNoiseStream = 2;

}  // namespace

VehicleSimulator::VehicleSimulator(const ScenarioSettings& scenario, int agent_id)
    : agent_id_(agent_id),
      settings_(scenario.simulation),
      sample_time_s_(scenario.horizon.sample_time_s),
      plant_(plantOf(agentIn(scenario, agent_id).vehicle, scenario.simulation)),
      model_(plant_, scenario.horizon.sample_time_s) {
  const SimulationSettings& s = settings_;
  exact_dynamics_ = s.substeps == 1 && s.wind_force_n.isZero() && s.gust_force_n == 0.0 &&
                    s.mass_factor == 1.0 && s.damping_factor == 1.0 && s.thrust_limit_n == 0.0;
  noisy_ = s.position_noise_m > 0.0 || s.velocity_noise_mps > 0.0 || s.heading_noise_rad > 0.0 ||
           s.yaw_rate_noise_radps > 0.0;
}

double VehicleSimulator::normal(std::uint64_t stream, std::uint64_t index, int component) const {
  std::uint64_t key = mix64(settings_.seed);
  key = mix64(key ^ stream);
  key = mix64(key ^ static_cast<std::uint32_t>(agent_id_));
  key = mix64(key ^ index);
  key = mix64(key ^ static_cast<std::uint64_t>(component));
  // Box-Muller from two uniforms of the key: u1 in (0, 1], u2 in [0, 1).
  const double u1 = (static_cast<double>(key >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(mix64(key) >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

Vector2 VehicleSimulator::disturbance_n(double time_s) const {
  Vector2 force = settings_.wind_force_n;
  if (settings_.gust_force_n > 0.0) {
    const auto gust = static_cast<std::uint64_t>(std::floor(std::max(time_s, 0.0) /
                                                            settings_.gust_period_s + 1e-9));
    force(0) += settings_.gust_force_n * normal(kGustStream, gust, 0);
    force(1) += settings_.gust_force_n * normal(kGustStream, gust, 1);
  }
  return force;
}

State VehicleSimulator::derivative(const State& x, const Input& u, const Vector2& force_n) const {
  State xdot = continuousDynamicsT<double>(plant_, x, u);
  xdot(kVx) += force_n(0) / plant_.mass_kg;
  xdot(kVy) += force_n(1) / plant_.mass_kg;
  return xdot;
}

Input VehicleSimulator::saturated(const Input& u) const {
  if (!(settings_.thrust_limit_n > 0.0)) return u;
  return u.cwiseMax(-settings_.thrust_limit_n).cwiseMin(settings_.thrust_limit_n);
}

State VehicleSimulator::integrate(const State& x, const Input& u, double start_s,
                                  double duration_s, int pieces) const {
  const Input applied = saturated(u);
  const double h = duration_s / pieces;
  State state = x;
  for (int k = 0; k < pieces; ++k) {
    const Vector2 force = disturbance_n(start_s + k * h);
    const State k1 = derivative(state, applied, force);
    const State k2 = derivative(state + 0.5 * h * k1, applied, force);
    const State k3 = derivative(state + 0.5 * h * k2, applied, force);
    const State k4 = derivative(state + h * k3, applied, force);
    state += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return state;
}

State VehicleSimulator::step(std::uint64_t step, const State& x, const Input& u) const {
  if (exact_dynamics_) return model_.step(x, u);
  return integrate(x, u, static_cast<double>(step) * sample_time_s_, sample_time_s_,
                   settings_.substeps);
}

State VehicleSimulator::stepHeld(std::uint64_t step, const State& x, const Input& previous,
                                 const Input& command, double switch_s) const {
  const CommandChange change{switch_s, command};
  return stepSegments(step, x, previous, &change, 1);
}

State VehicleSimulator::stepSegments(std::uint64_t step, const State& x, const Input& held,
                                     const std::vector<CommandChange>& changes) const {
  return stepSegments(step, x, held, changes.data(), changes.size());
}

State VehicleSimulator::stepSegments(std::uint64_t step, const State& x, const Input& held,
                                     const CommandChange* changes, std::size_t count) const {
  // The parts [start, end) with their input; a change at or before the start (or at the same
  // offset as the next) only replaces the input the part starts with. Counted first: a single
  // part is the plain step.
  const auto offset = [&](std::size_t c) {
    return std::min(std::max(changes[c].offset_s, 0.0), sample_time_s_);
  };
  int parts = 0;
  Input single = held;
  {
    Input current = held;
    double part_start_s = 0.0;
    for (std::size_t c = 0; c < count; ++c) {
      if (offset(c) > part_start_s) {
        ++parts;
        single = current;
        part_start_s = offset(c);
      }
      current = changes[c].input;
    }
    if (part_start_s < sample_time_s_) {
      ++parts;
      single = current;
    }
  }
  if (parts == 1) return this->step(step, x, single);
  // Substeps by where each part ends (they add up to `substeps` when no part is too short).
  const double start_s = static_cast<double>(step) * sample_time_s_;
  State state = x;
  double part_start_s = 0.0;
  long used = 0;
  const auto integratePart = [&](double end_s, const Input& input) {
    const long upto = std::lround(settings_.substeps * (end_s / sample_time_s_));
    const int pieces = static_cast<int>(std::max(1L, upto - used));
    used = std::max(used + 1, upto);
    state = integrate(state, input, start_s + part_start_s, end_s - part_start_s, pieces);
    part_start_s = end_s;
  };
  Input current = held;
  for (std::size_t c = 0; c < count; ++c) {
    if (offset(c) > part_start_s) integratePart(offset(c), current);
    current = changes[c].input;
  }
  if (part_start_s < sample_time_s_) integratePart(sample_time_s_, current);
  return state;
}

State VehicleSimulator::measure(std::uint64_t step, const State& x) const {
  if (!noisy_) return x;
  const double sigma[kStateSize] = {settings_.position_noise_m, settings_.velocity_noise_mps,
                                    settings_.position_noise_m, settings_.velocity_noise_mps,
                                    settings_.heading_noise_rad, settings_.yaw_rate_noise_radps};
  State measured = x;
  for (int i = 0; i < kStateSize; ++i) {
    if (sigma[i] > 0.0) measured(i) += sigma[i] * normal(kNoiseStream, step, i);
  }
  return measured;
}

}  // namespace dnmpc
