// Scenario settings: plain structs with defaults and a unit in every name. The YAML loader
// (scenario_yaml.h) maps a file onto them key for key: a YAML key is the field name, and
// an unknown key, a wrong type or an impossible value is an error naming the key's path.
// Defaults are the paper's section V set-up unless a comment says otherwise. A new field gets
// its key, with its unit, range and meaning (KeyDoc), in the loader's field table
// (scenario_yaml.cc); docs/scenario-format.md is generated from that table.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/codec/encoded_trajectory.h"
#include "common/core/types.h"
#include "common/core/vehicle_model.h"

namespace dnmpc {

// What an agent steers to. YAML `role: leader | follower | independent`.
enum class AgentRole {
  kLeader,       // tracks mission.waypoints_m; exactly one when there are followers
  kFollower,     // tracks the leader's decoded plan plus its formation offset
  kIndependent,  // tracks its own waypoints_m; neighbours matter only for collisions
};

// The enum settings below are written in YAML by their names (setting_names.h): the names are
// those after each enumerator.
enum class TerminalMethod { kLqr, kLmi };                  // lqr | lmi
enum class CostFrame { kReference, kWorld };               // reference | world
enum class DelayDistribution { kUniform, kFixed, kNone };  // uniform | fixed | none
enum class CollisionMode { kPotential, kConstraints };     // potential | constraints
enum class ConstraintForm { kHalfPlanes, kDistance };      // half_planes | distance
// The collision potential's filter weights (common/potential/filter_weights.h).
enum class FilterKind {
  kSpatial,     // spatial: lambda strictly decreasing in d_k, the paper's filter (Corollary 1)
  kAverage,     // average: lambda = 1, plain average distance (ablation)
  kForgetting,  // forgetting: lambda_k = f^k, a time-based forgetting factor (ablation)
};
// codec.kind is the packets' CodecKind (common/codec/encoded_trajectory.h): nn | chebyshev | raw

// One vehicle.
struct AgentSettings {
  int id = 0;                          // unique agent id (>= 0); the paper numbers A1..A5
  AgentRole role = AgentRole::kFollower;
  State initial_state = State::Zero(); // (x_m, vx_mps, y_m, vy_mps, theta_rad, omega_radps)
  VehicleParameters vehicle;           // per-agent physical parameters
  // Desired position in the leader's body frame (x forward, y to the left); the leader's
  // own offset is (0, 0). Heading and speed offsets are zero: same speed and heading.
  Vector2 formation_offset_m = Vector2::Zero();
  std::vector<int> in_neighbours;      // ids whose planned trajectories this agent receives
  std::vector<Vector2> waypoints_m;    // own path, for role independent only (>= 2 points)
};

// The leader's mission: a polyline of waypoints flown at a cruise speed. The leader
// publishes it (with the formation geometry) to the followers.
struct MissionSettings {
  std::vector<Vector2> waypoints_m;    // at least two, consecutive ones distinct
  double cruise_speed_mps = 3.0;       // reference speed along the path (> 0, < v_max)
  // > 0: the reference of an agent that tracks waypoints (leader, independent) stays at most
  // this far ahead of the point of its path nearest to the vehicle, and never moves back, so
  // a vehicle held up (in a crowd) resumes at cruise speed instead of sprinting after a
  // reference that ran away. 0: the reference runs on the clock alone (the paper).
  double max_reference_lead_m = 0.0;
};

struct HorizonSettings {
  double sample_time_s = 0.1;          // T
  int prediction_steps = 50;           // N_p
  int control_steps = 15;              // N_c (1 <= N_c <= N_p); later inputs from k_f
};

// Cost weights of section V: Q = 0.1 diag(1,1,10,1,10,1), R = 0.01 diag(1,1),
// S^ij = 0.25 Q for follower neighbours, S^1j = 0.2 S^ij for the leader as neighbour.
struct WeightSettings {
  Eigen::Matrix<double, kStateSize, 1> state_weight_diag =
      (Eigen::Matrix<double, kStateSize, 1>() << 0.1, 0.1, 1.0, 0.1, 1.0, 0.1).finished();
  Eigen::Matrix<double, kInputSize, 1> input_weight_diag =
      (Eigen::Matrix<double, kInputSize, 1>() << 0.01, 0.01).finished();
  double neighbour_weight_scale = 0.25;        // S^ij = scale * Q
  double leader_neighbour_weight_scale = 0.2;  // S^1j = scale * S^ij
  // lqr (Lyapunov equation) | lmi (Problem 2)
  TerminalMethod terminal_method = TerminalMethod::kLqr;
  // Frame of Q and S_ij: reference weighs the error along and across the reference's heading
  // (the controller is the same in every direction; at heading 0 it is the paper's Q), world
  // weighs world x and y (the paper as printed).
  CostFrame cost_frame = CostFrame::kReference;
  // The auxiliary law k_f and Q_f are designed with R_aux = scale * R (>= 1). Q_f then still
  // satisfies the Lyapunov inequality with R itself, and a gentler K keeps the law's tail well
  // behaved far from cruise: with scale 1 the solver often hit its iteration limit.
  double auxiliary_input_weight_scale = 1e4;
};

struct ConstraintSettings {
  double max_thrust_n = 6.0;           // |u_R|, |u_L| <= max_thrust_n
  double max_yaw_rate_radps = 1.0;     // |theta_dot| <= max_yaw_rate_radps
  double max_speed_mps = 40.0;         // v_max, used by the collision filter design
};

// Simulated network delay (the kernel here has no netem; the delay is the application's).
struct DelaySettings {
  // uniform in [min, max] | fixed (= max) | none
  DelayDistribution distribution = DelayDistribution::kUniform;
  double min_delay_s = 0.1;              // T
  double max_delay_s = 0.6;              // 6T
  bool per_hop = true;                   // relayed packets draw one delay per hop
  // A packet older than this on arrival is dropped as lost. The paper's R_min / v_max =
  // 0.125 s would drop almost every packet of its own U[T, 6T] delays; the default keeps
  // two hops of the largest delay (1.2 s) and drops anything older.
  double loss_threshold_s = 1.5;
  std::uint64_t seed = 1;                // keys the counter-based delay RNG
};

// Trajectory compression (codec.h).
struct CodecSettings {
  CodecKind kind = CodecKind::kNeuralNetwork;  // nn (the paper's network) | chebyshev | raw
  int nn_hidden_neurons = 6;           // H_L; 6 gives the paper's 84 weights and biases
  int nn_max_iterations = 30;          // Levenberg-Marquardt iterations per warm-started fit
  int chebyshev_coefficients = 14;     // per state; 6 x 14 = 84 floats, the paper's budget
};

// Collision potential Phi (eq. colav_pot) and its filter weights lambda.
struct CollisionSettings {
  bool enabled = true;                 // false: no potential (ablation)
  double safety_radius_m = 5.0;        // R_min
  // spatial (weights decreasing with distance, Corollary 1), average (lambda = 1) or
  // forgetting (weights decreasing with the time index): the latter two for ablations.
  FilterKind filter = FilterKind::kSpatial;
  double design_margin = 2.0;          // b_bar > 1 of Corollary 1
  double min_weight_ratio = 10.0;      // lambda_max / lambda_min used when a_t gives less
  double forgetting_factor = 0.95;     // per step, for filter forgetting
  // J_0 in (J + J_0)(1 + Phi): the paper's J (1 + Phi) has J_0 = 0, so an agent exactly on its
  // reference (J = 0) feels no repulsion; a constant J_0 leaves the optimum unchanged when no
  // neighbour is on collision course.
  double potential_cost_floor = 0.0;

  // How separation is kept. potential: the paper's (J + J_0)(1 + Phi) above, a soft penalty.
  // constraints: for every nearby agent, ||p_i(k) - p_j(k)|| >= R_min + margin_j(k) over the
  // horizon as half-planes re-linearised at each step's warm start, with an exact-penalty slack
  // (common/nmpc/local_problem.h); the potential is then off.
  CollisionMode mode = CollisionMode::kPotential;
  // Constraint mode. The margin of neighbour j at prediction step k is the codec's error
  // bound (carried by the packet) + plan_age_margin_mps * a + plan_age_margin_mps2 * a^2 / 2
  // for a decoded plan of age a (the neighbour has re-planned meanwhile: the drift of a plan
  // from the flown path grows about quadratically with its age,
  // docs/design/separation-constraints.md), or
  // prediction_margin_mps * (time since j's sensed state) for a constant-velocity prediction of
  // an agent without a plan.
  double plan_age_margin_mps = 1.0;
  double plan_age_margin_mps2 = 0.0;
  double prediction_margin_mps = 0.5;
  double max_margin_m = 2.5;             // cap on the age/prediction part of a margin
  // A constant added to every margin (plans and sensed agents alike): the constraints keep
  // R_min + clearance_m + the margins above, so a row the slack must relax (a jam in which not
  // all rows can hold) still leaves room before R_min itself.
  double clearance_m = 0.0;
  // A neighbour's decoded plan is shifted by where it was off at the newest sensed state of
  // that neighbour stamped after the plan began (the neighbour's re-planning and the codec's
  // error since, seen directly); the margin above is kept. Needs sensing_radius_m > 0.
  bool sensed_plan_correction = false;
  // Agents within this distance are sensed (position and velocity, one step old) whether or
  // not a communication link exists; 0: only agents with a plan count.
  double sensing_radius_m = 40.0;
  // half_planes: linear rows n_k . (p_k - q_k) >= R_min + margin_k, normals from the warm
  // start (with the passing offset below); distance: the exact nonconvex row
  // |p_k - q_k| >= R_min + margin_k with its exact Hessian (no side chosen in advance; the
  // passing offset is then unused).
  ConstraintForm constraint_form = ConstraintForm::kHalfPlanes;
  // A neighbour gets constraint rows when the warm start comes within R_min + margin + this.
  double activation_distance_m = 10.0;
  // Exact penalty per metre of slack (one slack per neighbour and prediction step).
  double constraint_penalty = 1e4;
  // The penalty at the first prediction step over the one at the last (linear in between,
  // >= 1): a violation soon costs more than one far ahead, which later steps re-plan.
  double constraint_penalty_ratio = 1.0;
  // Pass on the right: the relative position from which each half-plane's normal is taken is
  // shifted by this distance to the right of the relative velocity, so two vehicles that meet
  // head on (or a whole symmetric crowd) both give way to their right, a rule as at sea, and
  // a warm start that passes through the neighbour still gives consistent half-planes.
  double passing_offset_m = 2.0;
};

// The plant behind each controller (agent/vehicle_simulator.h): what the true vehicles do,
// which the controllers' model only approximates. The defaults are the controllers' own model
// exactly (the paper's set-up). Random terms are drawn from a counter-based generator keyed
// by (seed, agent, step), so runs are reproducible in and across processes.
struct SimulationSettings {
  int substeps = 1;                          // RK4 steps of the plant per sample time T
  Vector2 wind_force_n = Vector2::Zero();    // constant force on every vehicle, world frame [N]
  double gust_force_n = 0.0;                 // std. dev. of each gust force component [N]
  double gust_period_s = 1.0;                // a gust holds this long, then the next is drawn
  double position_noise_m = 0.0;             // std. dev. of the measured x and y
  double velocity_noise_mps = 0.0;           // of vx and vy
  double heading_noise_rad = 0.0;            // of theta
  double yaw_rate_noise_radps = 0.0;         // of omega
  double mass_factor = 1.0;                  // plant mass and yaw inertia = factor x the model's
  double damping_factor = 1.0;               // plant dampings = factor x the model's
  double thrust_limit_n = 0.0;               // > 0: each thruster saturates here; 0: no limit
  std::uint64_t seed = 1;
};

// What the controller estimates beyond the measured state (common/nmpc/local_controller.h).
struct EstimationSettings {
  // Offset-free MPC: the one-step prediction error x_n - F(x_{n-1}, u_{n-1}) of the model,
  // smoothed with this gain (an exponential filter, in [0, 1]), is added to every predicted
  // step of the next solve, so a steady disturbance (wind) is compensated instead of leaving
  // an offset. 0: off (the paper's controller).
  double disturbance_gain = 0.0;
};

struct ScenarioSettings {
  std::string name = "unnamed";        // used in run directories and reports
  std::string description;             // free text
  double duration_s = 60.0;            // simulated time
  std::vector<AgentSettings> agents;   // at least one, exactly one leader
  MissionSettings mission;
  HorizonSettings horizon;
  WeightSettings weights;
  ConstraintSettings constraints;
  DelaySettings delay;
  CodecSettings codec;
  CollisionSettings collision;
  SimulationSettings simulation;
  EstimationSettings estimation;
};

}  // namespace dnmpc
