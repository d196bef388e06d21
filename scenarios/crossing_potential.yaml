# Four independent agents on collision courses, kept apart by the paper's potential alone
# (collision.mode potential; crossing.yaml is the same crossing in constraint mode, without the
# 1 m offsets).
# Keys are the field names of common/settings/scenario_settings.h; a missing key keeps its
# default. State order: (x_m, vx_mps, y_m, vy_mps, theta_rad, omega_radps).
name: crossing_potential
description: >-
  Four independent hovercraft start near a circle of radius 30 m at (30, 1), (-30, -1),
  (-1, 30) and (1, -30) and each flies past the origin to the antipodal point at 3 m/s, its
  path 1 m to the right of the centre. Without the collision potential all four reach the
  centre at t = 10 s together and pass within 2 m of each other. The 1 m offsets break the
  exact symmetry (with paths through the origin every lateral push cancels and the agents can
  only brake into a deadlock), as any real crossing does.
duration_s: 25.0          # 20 s to the antipode, then straight on along the last segment

# --- Agents -----------------------------------------------------------------------------------
# role independent: each tracks its own waypoints_m (start, antipode) at mission.cruise_speed_mps;
# neighbours matter only for collision avoidance. All-to-all topology: everybody hears everybody.
# initial_state: on the start point, already moving at 3 m/s towards the origin.
agents:
  - id: 1
    role: independent
    initial_state: [30.0, -3.0, 1.0, 0.0, 3.141592653589793, 0.0]    # heading west
    in_neighbours: [2, 3, 4]
    waypoints_m: [[30.0, 1.0], [-30.0, 1.0]]
  - id: 2
    role: independent
    initial_state: [-30.0, 3.0, -1.0, 0.0, 0.0, 0.0]                  # heading east
    in_neighbours: [1, 3, 4]
    waypoints_m: [[-30.0, -1.0], [30.0, -1.0]]
  - id: 3
    role: independent
    initial_state: [-1.0, 0.0, 30.0, -3.0, -1.5707963267948966, 0.0]  # heading south
    in_neighbours: [1, 2, 4]
    waypoints_m: [[-1.0, 30.0], [-1.0, -30.0]]
  - id: 4
    role: independent
    initial_state: [1.0, 0.0, -30.0, 3.0, 1.5707963267948966, 0.0]   # heading north
    in_neighbours: [1, 2, 3]
    waypoints_m: [[1.0, -30.0], [1.0, 30.0]]

# --- Mission ------------------------------------------------------------------------------------
# No leader, so no mission path; the cruise speed is the independent agents' reference speed.
mission:
  waypoints_m: []
  cruise_speed_mps: 3.0

# --- Horizon, weights, constraints: the paper's section V values -------------------------------
horizon:
  sample_time_s: 0.1       # T
  prediction_steps: 50     # N_p
  control_steps: 15        # N_c
weights:
  state_weight_diag: [0.1, 0.1, 1.0, 0.1, 1.0, 0.1]   # Q = 0.1 diag(1, 1, 10, 1, 10, 1)
  input_weight_diag: [0.01, 0.01]                     # R = 0.01 diag(1, 1)
  neighbour_weight_scale: 0.25
  leader_neighbour_weight_scale: 0.2
  terminal_method: lqr
  auxiliary_input_weight_scale: 10000.0  # k_f designed with R_aux = 1e4 R (gentle tail)
constraints:
  max_thrust_n: 6.0
  max_yaw_rate_radps: 1.0
  max_speed_mps: 40.0

# --- Network delay: uniform in [T, 6T] as in the paper -------------------------------------------
delay:
  distribution: uniform
  min_delay_s: 0.1
  max_delay_s: 0.6
  per_hop: true
  loss_threshold_s: 1.5
  seed: 1

# --- Trajectory compression ---------------------------------------------------------------------
codec:
  kind: nn

# --- Collision potential: the point of this scenario -------------------------------------------
collision:
  enabled: true
  safety_radius_m: 5.0     # R_min
  filter: spatial
  design_margin: 2.0
  # The paper's J (1 + Phi) has no repulsion when J = 0, and these agents start exactly on their
  # references: J_0 in (J + J_0)(1 + Phi) gives the potential its strength
  # (docs/design/model-and-errata.md).
  potential_cost_floor: 10000.0
  min_weight_ratio: 100.0  # lambda_max / lambda_min when Corollary 1's bound cannot be met
