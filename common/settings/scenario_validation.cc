#include "common/settings/scenario_validation.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/graph/topology.h"
#include "common/settings/setting_names.h"

namespace dnmpc {
namespace {

std::string numberText(double value) {
  std::ostringstream text;
  text.precision(10);
  text << value;
  return text.str();
}

std::string indexed(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

[[noreturn]] void fail(const std::string& key_path, const std::string& detail) {
  throw ScenarioError(key_path, detail);
}

void requireFinite(const std::string& key_path, double value) {
  if (!std::isfinite(value)) fail(key_path, "expected a finite number, got " + numberText(value));
}

void requirePositive(const std::string& key_path, double value) {
  requireFinite(key_path, value);
  if (!(value > 0.0)) fail(key_path, "expected a positive number, got " + numberText(value));
}

void requireNonNegative(const std::string& key_path, double value) {
  requireFinite(key_path, value);
  if (value < 0.0) fail(key_path, "expected a number >= 0, got " + numberText(value));
}

template <typename Vector>
void requireAllFinite(const std::string& key_path, const Vector& vector) {
  for (Eigen::Index k = 0; k < vector.size(); ++k) {
    if (!std::isfinite(vector(k))) {
      fail(key_path, "expected finite numbers, element " + std::to_string(k) + " is " +
                         numberText(vector(k)));
    }
  }
}

template <typename Vector>
void requireAllNonNegative(const std::string& key_path, const Vector& vector) {
  for (Eigen::Index k = 0; k < vector.size(); ++k) {
    requireNonNegative(indexed(key_path, static_cast<std::size_t>(k)), vector(k));
  }
}

void requireAtLeast(const std::string& key_path, int value, int minimum) {
  if (value < minimum) {
    fail(key_path,
         "expected an integer >= " + std::to_string(minimum) + ", got " + std::to_string(value));
  }
}

// Finite points with distinct neighbours; at least minimum_count of them.
void requirePolyline(const std::string& key_path, const std::vector<Vector2>& points,
                     std::size_t minimum_count, const std::string& why) {
  if (points.size() < minimum_count) {
    fail(key_path, "expected at least " + std::to_string(minimum_count) + " waypoints " + why +
                       ", got " + std::to_string(points.size()));
  }
  for (std::size_t k = 0; k < points.size(); ++k) {
    requireAllFinite(indexed(key_path, k), points[k]);
    if (k > 0 && points[k] == points[k - 1]) {
      fail(indexed(key_path, k), "equals the previous waypoint (" + numberText(points[k].x()) +
                                     ", " + numberText(points[k].y()) +
                                     "); consecutive waypoints must differ");
    }
  }
}

void validateVehicle(const std::string& path, const VehicleParameters& vehicle) {
  requirePositive(path + ".mass_kg", vehicle.mass_kg);
  requirePositive(path + ".yaw_inertia_kgm2", vehicle.yaw_inertia_kgm2);
  requirePositive(path + ".linear_damping_nspm", vehicle.linear_damping_nspm);
  requirePositive(path + ".yaw_damping_nmsprad", vehicle.yaw_damping_nmsprad);
  requirePositive(path + ".thruster_arm_m", vehicle.thruster_arm_m);
}

void validateAgents(const ScenarioSettings& settings) {
  const std::vector<AgentSettings>& agents = settings.agents;
  if (agents.empty()) fail("agents", "expected at least one agent, got none");

  int leader_index = -1;
  int first_follower_index = -1;
  for (std::size_t k = 0; k < agents.size(); ++k) {
    const AgentSettings& agent = agents[k];
    const std::string path = indexed("agents", k);
    if (agent.id < 0) fail(path + ".id", "expected an id >= 0, got " + std::to_string(agent.id));
    for (std::size_t m = 0; m < k; ++m) {
      if (agents[m].id == agent.id) {
        fail(path + ".id", "duplicate agent id " + std::to_string(agent.id) + " (also " +
                               indexed("agents", m) + ".id)");
      }
    }
    requireAllFinite(path + ".initial_state", agent.initial_state);
    validateVehicle(path + ".vehicle", agent.vehicle);
    requireAllFinite(path + ".formation_offset_m", agent.formation_offset_m);
    if (agent.role == AgentRole::kLeader) {
      if (leader_index >= 0) {
        fail(path + ".role", "more than one leader: agents " +
                                 std::to_string(agents[leader_index].id) + " and " +
                                 std::to_string(agent.id) + "; expected exactly one");
      }
      leader_index = static_cast<int>(k);
      if (!agent.formation_offset_m.isZero(0.0)) {
        fail(path + ".formation_offset_m",
             "the leader's offset is the origin of the formation; expected [0, 0]");
      }
    }
    if (agent.role == AgentRole::kFollower && first_follower_index < 0) {
      first_follower_index = static_cast<int>(k);
    }
    if (agent.role == AgentRole::kIndependent) {
      requirePolyline(path + ".waypoints_m", agent.waypoints_m, 2, "for an independent agent");
    } else if (!agent.waypoints_m.empty()) {
      fail(path + ".waypoints_m",
           "only independent agents have their own waypoints; the " + settingName(agent.role) +
               (agent.role == AgentRole::kLeader ? " flies mission.waypoints_m"
                                                 : " follows the leader's plan"));
    }
  }
  if (first_follower_index >= 0 && leader_index < 0) {
    fail(indexed("agents", first_follower_index) + ".role",
         "follower " + std::to_string(agents[first_follower_index].id) +
             " has no leader; expected exactly one agent with role leader");
  }

  for (std::size_t k = 0; k < agents.size(); ++k) {
    const AgentSettings& agent = agents[k];
    const std::vector<int>& sources = agent.in_neighbours;
    for (std::size_t m = 0; m < sources.size(); ++m) {
      const std::string path = indexed(indexed("agents", k) + ".in_neighbours", m);
      if (sources[m] == agent.id) {
        fail(path, "agent " + std::to_string(agent.id) + " lists itself (self-loop)");
      }
      const bool known = std::any_of(agents.begin(), agents.end(),
                                     [&](const AgentSettings& a) { return a.id == sources[m]; });
      if (!known) {
        fail(path, "no agent has id " + std::to_string(sources[m]) + " (in-neighbour of agent " +
                       std::to_string(agent.id) + ")");
      }
      const auto earlier_end = sources.begin() + static_cast<std::ptrdiff_t>(m);
      if (std::find(sources.begin(), earlier_end, sources[m]) != earlier_end) {
        fail(path, "in-neighbour " + std::to_string(sources[m]) + " of agent " +
                       std::to_string(agent.id) + " is listed twice");
      }
    }
  }

  const MissionSettings& mission = settings.mission;
  if (leader_index >= 0 || !mission.waypoints_m.empty()) {
    requirePolyline("mission.waypoints_m", mission.waypoints_m, leader_index >= 0 ? 2 : 0,
                    "for the leader's mission");
  }
  requirePositive("mission.cruise_speed_mps", mission.cruise_speed_mps);
  if (mission.cruise_speed_mps >= settings.constraints.max_speed_mps) {
    fail("mission.cruise_speed_mps", "expected a speed below constraints.max_speed_mps = " +
                                         numberText(settings.constraints.max_speed_mps) + ", got " +
                                         numberText(mission.cruise_speed_mps));
  }
  requireNonNegative("mission.max_reference_lead_m", mission.max_reference_lead_m);

  if (leader_index < 0) return;
  std::vector<int> ids;
  std::vector<std::vector<int>> in_neighbours;
  for (const AgentSettings& agent : agents) {
    ids.push_back(agent.id);
    in_neighbours.push_back(agent.in_neighbours);
  }
  const Topology topology(ids, in_neighbours);
  const int leader_id = agents[leader_index].id;
  const std::vector<int> hops = topology.hopsFrom(leader_id);
  for (std::size_t k = 0; k < agents.size(); ++k) {
    if (agents[k].role == AgentRole::kFollower && hops[k] < 0) {
      fail(indexed("agents", k) + ".in_neighbours",
           "follower " + std::to_string(agents[k].id) + " is unreachable from the leader " +
               std::to_string(leader_id) +
               ": no chain of in_neighbours brings the leader's plan to it, directly or "
               "through relays");
    }
  }
}

}  // namespace

void validateScenario(const ScenarioSettings& settings) {
  if (settings.name.empty()) fail("name", "expected a non-empty name (it names run directories)");
  requirePositive("duration_s", settings.duration_s);

  const HorizonSettings& horizon = settings.horizon;
  requirePositive("horizon.sample_time_s", horizon.sample_time_s);
  requireAtLeast("horizon.prediction_steps", horizon.prediction_steps, 1);
  requireAtLeast("horizon.control_steps", horizon.control_steps, 1);
  if (horizon.control_steps > horizon.prediction_steps) {
    fail("horizon.control_steps", "expected N_c <= N_p = horizon.prediction_steps = " +
                                      std::to_string(horizon.prediction_steps) + ", got " +
                                      std::to_string(horizon.control_steps));
  }

  const WeightSettings& weights = settings.weights;
  requireAllNonNegative("weights.state_weight_diag", weights.state_weight_diag);
  requireAllNonNegative("weights.input_weight_diag", weights.input_weight_diag);
  requireNonNegative("weights.neighbour_weight_scale", weights.neighbour_weight_scale);
  requireNonNegative("weights.leader_neighbour_weight_scale",
                     weights.leader_neighbour_weight_scale);
  if (!(weights.auxiliary_input_weight_scale >= 1.0) ||
      !std::isfinite(weights.auxiliary_input_weight_scale)) {
    fail("weights.auxiliary_input_weight_scale",
         "expected a finite number >= 1, got " +
             std::to_string(weights.auxiliary_input_weight_scale));
  }

  const ConstraintSettings& constraints = settings.constraints;
  requirePositive("constraints.max_thrust_n", constraints.max_thrust_n);
  requirePositive("constraints.max_yaw_rate_radps", constraints.max_yaw_rate_radps);
  requirePositive("constraints.max_speed_mps", constraints.max_speed_mps);

  const DelaySettings& delay = settings.delay;
  requireNonNegative("delay.min_delay_s", delay.min_delay_s);
  requireNonNegative("delay.max_delay_s", delay.max_delay_s);
  if (delay.max_delay_s < delay.min_delay_s) {
    fail("delay.max_delay_s",
         "expected max_delay_s >= delay.min_delay_s = " + numberText(delay.min_delay_s) + ", got " +
             numberText(delay.max_delay_s));
  }
  requirePositive("delay.loss_threshold_s", delay.loss_threshold_s);

  const CodecSettings& codec = settings.codec;
  requireAtLeast("codec.nn_hidden_neurons", codec.nn_hidden_neurons, 1);
  requireAtLeast("codec.nn_max_iterations", codec.nn_max_iterations, 1);
  requireAtLeast("codec.chebyshev_coefficients", codec.chebyshev_coefficients, 1);

  const CollisionSettings& collision = settings.collision;
  requirePositive("collision.safety_radius_m", collision.safety_radius_m);
  requireFinite("collision.design_margin", collision.design_margin);
  if (!(collision.design_margin > 1.0)) {
    fail("collision.design_margin",
         "expected b_bar > 1 (Corollary 1), got " + numberText(collision.design_margin));
  }
  requireFinite("collision.min_weight_ratio", collision.min_weight_ratio);
  if (!(collision.min_weight_ratio >= 1.0)) {
    fail("collision.min_weight_ratio", "expected a ratio lambda_max / lambda_min >= 1, got " +
                                           numberText(collision.min_weight_ratio));
  }
  requireFinite("collision.forgetting_factor", collision.forgetting_factor);
  if (!(collision.forgetting_factor > 0.0 && collision.forgetting_factor <= 1.0)) {
    fail("collision.forgetting_factor",
         "expected a factor in (0, 1], got " + numberText(collision.forgetting_factor));
  }
  requireNonNegative("collision.potential_cost_floor", collision.potential_cost_floor);
  requireNonNegative("collision.plan_age_margin_mps", collision.plan_age_margin_mps);
  requireNonNegative("collision.plan_age_margin_mps2", collision.plan_age_margin_mps2);
  requireNonNegative("collision.prediction_margin_mps", collision.prediction_margin_mps);
  requireNonNegative("collision.max_margin_m", collision.max_margin_m);
  requireNonNegative("collision.clearance_m", collision.clearance_m);
  requireNonNegative("collision.sensing_radius_m", collision.sensing_radius_m);
  if (collision.sensed_plan_correction && !(collision.sensing_radius_m > 0.0)) {
    fail("collision.sensed_plan_correction",
         "expected collision.sensing_radius_m > 0 with it (the correction uses sensed states), "
         "got sensing_radius_m " + numberText(collision.sensing_radius_m));
  }
  requireNonNegative("collision.activation_distance_m", collision.activation_distance_m);
  requirePositive("collision.constraint_penalty", collision.constraint_penalty);
  requireFinite("collision.constraint_penalty_ratio", collision.constraint_penalty_ratio);
  if (!(collision.constraint_penalty_ratio >= 1.0)) {
    fail("collision.constraint_penalty_ratio",
         "expected a ratio >= 1 (first prediction step over the last), got " +
             numberText(collision.constraint_penalty_ratio));
  }
  requireNonNegative("collision.passing_offset_m", collision.passing_offset_m);

  const SimulationSettings& simulation = settings.simulation;
  if (simulation.substeps < 1 || simulation.substeps > 1000) {
    fail("simulation.substeps",
         "expected a whole number in [1, 1000], got " + std::to_string(simulation.substeps));
  }
  requireAllFinite("simulation.wind_force_n", simulation.wind_force_n);
  requireNonNegative("simulation.gust_force_n", simulation.gust_force_n);
  requirePositive("simulation.gust_period_s", simulation.gust_period_s);
  requireNonNegative("simulation.position_noise_m", simulation.position_noise_m);
  requireNonNegative("simulation.velocity_noise_mps", simulation.velocity_noise_mps);
  requireNonNegative("simulation.heading_noise_rad", simulation.heading_noise_rad);
  requireNonNegative("simulation.yaw_rate_noise_radps", simulation.yaw_rate_noise_radps);
  requirePositive("simulation.mass_factor", simulation.mass_factor);
  requirePositive("simulation.damping_factor", simulation.damping_factor);
  requireNonNegative("simulation.thrust_limit_n", simulation.thrust_limit_n);
  const double gain = settings.estimation.disturbance_gain;
  requireFinite("estimation.disturbance_gain", gain);
  if (gain < 0.0 || gain > 1.0) {
    fail("estimation.disturbance_gain", "expected a gain in [0, 1], got " + numberText(gain));
  }

  validateAgents(settings);
}

}  // namespace dnmpc
