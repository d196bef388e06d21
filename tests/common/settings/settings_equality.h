// Field-by-field equality of scenario settings for the settings tests, with a message naming
// the field that differs.
#pragma once

#include <gtest/gtest.h>

#include "common/settings/scenario_settings.h"

namespace dnmpc::testing {

inline void expectVehicleEqual(const VehicleParameters& actual, const VehicleParameters& expected,
                               const std::string& where) {
  EXPECT_EQ(actual.mass_kg, expected.mass_kg) << where;
  EXPECT_EQ(actual.yaw_inertia_kgm2, expected.yaw_inertia_kgm2) << where;
  EXPECT_EQ(actual.linear_damping_nspm, expected.linear_damping_nspm) << where;
  EXPECT_EQ(actual.yaw_damping_nmsprad, expected.yaw_damping_nmsprad) << where;
  EXPECT_EQ(actual.thruster_arm_m, expected.thruster_arm_m) << where;
}

inline void expectSettingsEqual(const ScenarioSettings& actual, const ScenarioSettings& expected) {
  EXPECT_EQ(actual.name, expected.name);
  EXPECT_EQ(actual.description, expected.description);
  EXPECT_EQ(actual.duration_s, expected.duration_s);
  ASSERT_EQ(actual.agents.size(), expected.agents.size());
  for (std::size_t k = 0; k < actual.agents.size(); ++k) {
    const AgentSettings& a = actual.agents[k];
    const AgentSettings& e = expected.agents[k];
    const std::string where = "agents[" + std::to_string(k) + "]";
    EXPECT_EQ(a.id, e.id) << where;
    EXPECT_EQ(a.role, e.role) << where;
    EXPECT_EQ(a.initial_state, e.initial_state) << where;
    expectVehicleEqual(a.vehicle, e.vehicle, where + ".vehicle");
    EXPECT_EQ(a.formation_offset_m, e.formation_offset_m) << where;
    EXPECT_EQ(a.in_neighbours, e.in_neighbours) << where;
    EXPECT_EQ(a.waypoints_m, e.waypoints_m) << where;
  }
  EXPECT_EQ(actual.mission.waypoints_m, expected.mission.waypoints_m);
  EXPECT_EQ(actual.mission.cruise_speed_mps, expected.mission.cruise_speed_mps);
  EXPECT_EQ(actual.mission.max_reference_lead_m, expected.mission.max_reference_lead_m);
  EXPECT_EQ(actual.horizon.sample_time_s, expected.horizon.sample_time_s);
  EXPECT_EQ(actual.horizon.prediction_steps, expected.horizon.prediction_steps);
  EXPECT_EQ(actual.horizon.control_steps, expected.horizon.control_steps);
  EXPECT_EQ(actual.weights.state_weight_diag, expected.weights.state_weight_diag);
  EXPECT_EQ(actual.weights.input_weight_diag, expected.weights.input_weight_diag);
  EXPECT_EQ(actual.weights.neighbour_weight_scale, expected.weights.neighbour_weight_scale);
  EXPECT_EQ(actual.weights.leader_neighbour_weight_scale,
            expected.weights.leader_neighbour_weight_scale);
  EXPECT_EQ(actual.weights.auxiliary_input_weight_scale,
            expected.weights.auxiliary_input_weight_scale);
  EXPECT_EQ(actual.weights.terminal_method, expected.weights.terminal_method);
  EXPECT_EQ(actual.weights.cost_frame, expected.weights.cost_frame);
  EXPECT_EQ(actual.constraints.max_thrust_n, expected.constraints.max_thrust_n);
  EXPECT_EQ(actual.constraints.max_yaw_rate_radps, expected.constraints.max_yaw_rate_radps);
  EXPECT_EQ(actual.constraints.max_speed_mps, expected.constraints.max_speed_mps);
  EXPECT_EQ(actual.delay.distribution, expected.delay.distribution);
  EXPECT_EQ(actual.delay.min_delay_s, expected.delay.min_delay_s);
  EXPECT_EQ(actual.delay.max_delay_s, expected.delay.max_delay_s);
  EXPECT_EQ(actual.delay.per_hop, expected.delay.per_hop);
  EXPECT_EQ(actual.delay.loss_threshold_s, expected.delay.loss_threshold_s);
  EXPECT_EQ(actual.delay.seed, expected.delay.seed);
  EXPECT_EQ(actual.codec.kind, expected.codec.kind);
  EXPECT_EQ(actual.codec.nn_hidden_neurons, expected.codec.nn_hidden_neurons);
  EXPECT_EQ(actual.codec.nn_max_iterations, expected.codec.nn_max_iterations);
  EXPECT_EQ(actual.codec.chebyshev_coefficients, expected.codec.chebyshev_coefficients);
  EXPECT_EQ(actual.collision.enabled, expected.collision.enabled);
  EXPECT_EQ(actual.collision.safety_radius_m, expected.collision.safety_radius_m);
  EXPECT_EQ(actual.collision.filter, expected.collision.filter);
  EXPECT_EQ(actual.collision.design_margin, expected.collision.design_margin);
  EXPECT_EQ(actual.collision.min_weight_ratio, expected.collision.min_weight_ratio);
  EXPECT_EQ(actual.collision.forgetting_factor, expected.collision.forgetting_factor);
  EXPECT_EQ(actual.collision.potential_cost_floor, expected.collision.potential_cost_floor);
  EXPECT_EQ(actual.collision.mode, expected.collision.mode);
  EXPECT_EQ(actual.collision.plan_age_margin_mps, expected.collision.plan_age_margin_mps);
  EXPECT_EQ(actual.collision.plan_age_margin_mps2, expected.collision.plan_age_margin_mps2);
  EXPECT_EQ(actual.collision.prediction_margin_mps, expected.collision.prediction_margin_mps);
  EXPECT_EQ(actual.collision.max_margin_m, expected.collision.max_margin_m);
  EXPECT_EQ(actual.collision.clearance_m, expected.collision.clearance_m);
  EXPECT_EQ(actual.collision.sensed_plan_correction, expected.collision.sensed_plan_correction);
  EXPECT_EQ(actual.collision.sensing_radius_m, expected.collision.sensing_radius_m);
  EXPECT_EQ(actual.collision.constraint_form, expected.collision.constraint_form);
  EXPECT_EQ(actual.collision.activation_distance_m, expected.collision.activation_distance_m);
  EXPECT_EQ(actual.collision.constraint_penalty, expected.collision.constraint_penalty);
  EXPECT_EQ(actual.collision.constraint_penalty_ratio, expected.collision.constraint_penalty_ratio);
  EXPECT_EQ(actual.collision.passing_offset_m, expected.collision.passing_offset_m);
  EXPECT_EQ(actual.simulation.substeps, expected.simulation.substeps);
  EXPECT_EQ(actual.simulation.wind_force_n, expected.simulation.wind_force_n);
  EXPECT_EQ(actual.simulation.gust_force_n, expected.simulation.gust_force_n);
  EXPECT_EQ(actual.simulation.gust_period_s, expected.simulation.gust_period_s);
  EXPECT_EQ(actual.simulation.position_noise_m, expected.simulation.position_noise_m);
  EXPECT_EQ(actual.simulation.velocity_noise_mps, expected.simulation.velocity_noise_mps);
  EXPECT_EQ(actual.simulation.heading_noise_rad, expected.simulation.heading_noise_rad);
  EXPECT_EQ(actual.simulation.yaw_rate_noise_radps, expected.simulation.yaw_rate_noise_radps);
  EXPECT_EQ(actual.simulation.mass_factor, expected.simulation.mass_factor);
  EXPECT_EQ(actual.simulation.damping_factor, expected.simulation.damping_factor);
  EXPECT_EQ(actual.simulation.thrust_limit_n, expected.simulation.thrust_limit_n);
  EXPECT_EQ(actual.simulation.seed, expected.simulation.seed);
  EXPECT_EQ(actual.estimation.disturbance_gain, expected.estimation.disturbance_gain);
}

}  // namespace dnmpc::testing
