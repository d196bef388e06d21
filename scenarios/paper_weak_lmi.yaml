# The paper's section V set-up (El-Ferik, Siddiqui, Lewis), weakly connected network, with the
# terminal weight and set of the paper's Problem 2 (the log-det LMI, Algorithm 1 line 2) instead
# of paper_weak.yaml's Lyapunov-equation design; everything else is paper_weak.yaml's (docs/
# reproducing-the-paper.md, "Terminal design: LQR against the LMI").
# Keys are the field names of common/settings/scenario_settings.h; a missing key keeps its
# default. Units are in the key names (_m, _mps, _s, ...). State order everywhere:
# (x_m, vx_mps, y_m, vy_mps, theta_rad, omega_radps).
name: paper_weak_lmi
description: >-
  Five hovercraft in the paper's triangle formation, weak topology of Fig. 1: A4 and A5 hear
  only A2 and A3 and so get the leader's plan through them, two hops of delay. The leader
  flies a square with right-angle left turns; A2 and A4 are on the inside of the turns. The
  terminal ingredients come from Problem 2 (the log-det LMI).
duration_s: 80.0          # simulated time; the leader flies 240 m of the 270 m path

# --- Agents -----------------------------------------------------------------------------------
# formation_offset_m: desired position in the leader's body frame (x forward, y left): the
# leader at the apex of a 30 m equilateral triangle pointing forward, A2/A3 at the midpoints of
# its sides (15 m from the apex), A4/A5 at the base vertices, A2/A4 on the left
# (triangleFormationOffsets in common/graph/formation.h).
# in_neighbours: the agents whose planned trajectories this agent receives (edges j -> i).
# initial_state: a few metres off the formation, all heading east at the cruise speed, so the
# synchronisation is visible.
agents:
  - id: 1
    role: leader
    initial_state: [-3.0, 3.0, 2.0, 0.0, 0.0, 0.0]
    formation_offset_m: [0.0, 0.0]
    in_neighbours: [2, 3]
    # Per-agent vehicle parameters (optional; these are the defaults, see vehicle_model.h).
    vehicle:
      mass_kg: 1.0
      yaw_inertia_kgm2: 0.05
      linear_damping_nspm: 0.3
      yaw_damping_nmsprad: 0.2
      thruster_arm_m: 0.1
  - id: 2
    role: follower
    initial_state: [-16.0, 3.0, 10.0, 0.0, 0.0, 0.0]
    formation_offset_m: [-12.990381056766580, 7.5]
    in_neighbours: [1, 3]
  - id: 3
    role: follower
    initial_state: [-10.0, 3.0, -11.0, 0.0, 0.0, 0.0]
    formation_offset_m: [-12.990381056766580, -7.5]
    in_neighbours: [1, 2]
  - id: 4
    role: follower
    initial_state: [-30.0, 3.0, 12.0, 0.0, 0.0, 0.0]
    formation_offset_m: [-25.980762113533160, 15.0]
    in_neighbours: [2]       # directed link from A2 only
  - id: 5
    role: follower
    initial_state: [-22.0, 3.0, -19.0, 0.0, 0.0, 0.0]
    formation_offset_m: [-25.980762113533160, -15.0]
    in_neighbours: [3]       # directed link from A3 only

# --- Mission ------------------------------------------------------------------------------------
# The leader's reference: the polyline flown at cruise speed from the first waypoint at t = 0,
# sharp right-angle left turns at (90, 0) (t = 30 s) and (90, 90) (t = 60 s).
mission:
  waypoints_m: [[0.0, 0.0], [90.0, 0.0], [90.0, 90.0], [0.0, 90.0]]
  cruise_speed_mps: 3.0

# --- Horizon ------------------------------------------------------------------------------------
horizon:
  sample_time_s: 0.1       # T
  prediction_steps: 50     # N_p
  control_steps: 15        # N_c

# --- Cost weights (section V) ------------------------------------------------------------------
# Q = 0.1 diag(1, 1, 10, 1, 10, 1), R = 0.01 diag(1, 1), S^ij = 0.25 Q, S^1j = 0.2 S^ij.
weights:
  state_weight_diag: [0.1, 0.1, 1.0, 0.1, 1.0, 0.1]
  input_weight_diag: [0.01, 0.01]
  neighbour_weight_scale: 0.25
  leader_neighbour_weight_scale: 0.2
  terminal_method: lmi     # Problem 2: the largest-volume terminal set under Q_f <= kappa P
  auxiliary_input_weight_scale: 10000.0  # k_f designed with R_aux = 1e4 R (gentle tail)

# --- Constraints --------------------------------------------------------------------------------
constraints:
  max_thrust_n: 6.0        # |u_R|, |u_L| <= 6
  max_yaw_rate_radps: 1.0  # |theta_dot| <= 1 rad/s
  max_speed_mps: 40.0      # v_max

# --- Network delay ------------------------------------------------------------------------------
# Uniform in [T, 6T] per hop: A4 and A5 get the leader's plan with two draws of delay.
delay:
  distribution: uniform
  min_delay_s: 0.1
  max_delay_s: 0.6
  per_hop: true
  loss_threshold_s: 1.5    # two hops of the largest delay, not the paper's R_min / v_max
  seed: 1

# --- Trajectory compression ---------------------------------------------------------------------
codec:
  kind: nn                 # the paper's network: 6 inputs, H_L = 6, 6 outputs, 84 parameters
  nn_hidden_neurons: 6
  nn_max_iterations: 30
  chebyshev_coefficients: 14

# --- Collision potential ------------------------------------------------------------------------
collision:
  enabled: true
  safety_radius_m: 5.0     # R_min
  filter: spatial          # weights decreasing with distance (Corollary 1)
  design_margin: 2.0       # b_bar > 1
  min_weight_ratio: 10.0
  forgetting_factor: 0.95
  # J_0 in (J + J_0)(1 + Phi) (docs/design/model-and-errata.md). At the sharp corners the formation
  # turns about
  # the leader, a follower's goal jumps by ~20 m and its J reaches ~1.4e4 while a neighbour
  # comes close. J (1 + Phi), Phi ~ R_min / d_bar <= ~1, can at most double that J: the pull to
  # the goal wins (J_0 = 0: 4.12 m at the 60 s corner, 3.99 m with delay seed 2). J_0 well
  # above the corner cost makes the added J_0 Phi, a repulsion independent of the tracking
  # error, dominate (J_0 = 1e5: 5.99 m; seeds 2 and 3: 5.35 m, 5.81 m). It changes nothing
  # while no neighbour is on collision course (straight segments).
  potential_cost_floor: 100000.0
