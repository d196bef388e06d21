# Four independent agents on exactly symmetric collision courses, kept apart by separation
# constraints (collision.mode constraints). crossing_potential.yaml is the paper's potential on
# the same crossing, which needs 1 m offsets to break the symmetry.
# Keys are the field names of common/settings/scenario_settings.h; a missing key keeps its
# default. State order: (x_m, vx_mps, y_m, vy_mps, theta_rad, omega_radps).
name: crossing
description: >-
  Four independent hovercraft start on a circle of radius 30 m at (30, 0), (-30, 0), (0, 30)
  and (0, -30) and each flies through the origin to the antipodal point at 3 m/s. Without
  collision avoidance all four reach the centre at t = 10 s together. The crossing is exactly
  symmetric: every agent keeps R_min plus its margins from every other by half-planes, and the
  pass-on-the-right rule (collision.passing_offset_m) tells them all to give way to their
  right, so they circle the centre like a roundabout instead of braking into a deadlock.
duration_s: 25.0          # 20 s to the antipode, then straight on along the last segment

# --- Agents -----------------------------------------------------------------------------------
# role independent: each tracks its own waypoints_m (start, antipode) at mission.cruise_speed_mps;
# neighbours matter only for collision avoidance. All-to-all topology: everybody hears everybody.
# initial_state: on the start point, already moving at 3 m/s towards the origin.
agents:
  - id: 1
    role: independent
    initial_state: [30.0, -3.0, 0.0, 0.0, 3.141592653589793, 0.0]    # heading west
    in_neighbours: [2, 3, 4]
    waypoints_m: [[30.0, 0.0], [-30.0, 0.0]]
  - id: 2
    role: independent
    initial_state: [-30.0, 3.0, 0.0, 0.0, 0.0, 0.0]                  # heading east
    in_neighbours: [1, 3, 4]
    waypoints_m: [[-30.0, 0.0], [30.0, 0.0]]
  - id: 3
    role: independent
    initial_state: [0.0, 0.0, 30.0, -3.0, -1.5707963267948966, 0.0]  # heading south
    in_neighbours: [1, 2, 4]
    waypoints_m: [[0.0, 30.0], [0.0, -30.0]]
  - id: 4
    role: independent
    initial_state: [0.0, 0.0, -30.0, 3.0, 1.5707963267948966, 0.0]   # heading north
    in_neighbours: [1, 2, 3]
    waypoints_m: [[0.0, -30.0], [0.0, 30.0]]

# --- Mission ------------------------------------------------------------------------------------
# No leader, so no mission path; the cruise speed is the independent agents' reference speed.
mission:
  waypoints_m: []
  cruise_speed_mps: 3.0
  # 0: the reference runs on the clock, as in the paper. > 0 makes it wait for a vehicle held
  # up by others (no sprint afterwards), but then an exactly symmetric crowd can settle into a
  # standoff (docs/design/separation-constraints.md).
  max_reference_lead_m: 0.0

# --- Horizon, weights, constraints: the paper's section V values, but for Q ---------------------
horizon:
  sample_time_s: 0.1       # T
  prediction_steps: 50     # N_p
  control_steps: 15        # N_c
weights:
  # In the reference's frame (weights.cost_frame: reference): along-track x, cross-track y. The
  # paper's Q weighs cross-track 10 times along-track; a crossing crowd then resists swerving and
  # brakes into its constraints. Cross-track = along-track = 0.1 (docs/measurements/
  # 2026-12-16-collision-benchmark.md): 24 of 30 unseen crossings (seeds 11-20, N = 4, 8, 12)
  # against 20 of 30.
  state_weight_diag: [0.1, 0.1, 0.1, 0.1, 1.0, 0.1]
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

# --- Collision avoidance: the point of this scenario -------------------------------------------
collision:
  enabled: true
  safety_radius_m: 5.0     # R_min
  mode: constraints        # ||p_i(k) - p_j(k)|| >= R_min + margin_j(k) as half-planes, every step
  plan_age_margin_mps: 1.0    # margin per second of a plan's age (the neighbour re-plans meanwhile)
  prediction_margin_mps: 0.5  # margin per second ahead of a sensed agent's constant-velocity guess
  max_margin_m: 2.5           # cap on those two parts of a margin (the codec's bound adds to it)
  # Added to every margin: the rows keep R_min + 0.5 m, so a jam whose rows cannot all hold (the
  # slack carries them) still stays outside R_min itself. Chosen on N = 12, seeds 11-30 (18 of 20
  # against 17), checked on 80 unseen crossings (docs/benchmarks.md, "Collision success rate").
  clearance_m: 0.5
  sensing_radius_m: 40.0      # agents this near count with or without a link
  activation_distance_m: 10.0 # constraint rows once the warm start comes this near R_min + margin
  constraint_penalty: 10000.0 # exact penalty per metre of slack and row, at k = N_p
  # ... falling from 10 x that at k = 1: a violation soon costs more than one far ahead (docs/
  # measurements/2026-12-16-collision-benchmark.md: N = 12, 17 of 20 unseen crossings against 13 of
  # 20).
  constraint_penalty_ratio: 10.0
  passing_offset_m: 2.0       # pass on the right
  # The potential's settings of crossing_potential.yaml, used when mode is potential (the
  # benchmark's other mode on the same crossings); ignored by the constraints.
  filter: spatial
  design_margin: 2.0
  potential_cost_floor: 10000.0
  min_weight_ratio: 100.0
