// The numbers of one run (DESIGN.md "What a run produces"), computed from its step reports and
// packet log with the scenario it ran. Every metric is defined here, precisely, in one place:
//
// Time grid: the distinct step stamps; sim_duration_s = steps x T.
// Separation: Euclidean distance of the true positions (trajectories.csv) of every pair at every
//   step both have a sample. A collision is a maximal run of consecutive steps during which one
//   pair's separation is < R_min (collision.safety_radius_m); `collisions` counts these runs over
//   all pairs, collision_pairs the pairs with at least one, collision_samples the (pair, step)
//   samples below R_min.
// Constraint violations: max over steps of |u_R|, |u_L| - max_thrust_n and |omega| -
//   max_yaw_rate_radps, floored at 0 (the applied input and the true yaw rate).
// Formation error: for each follower, the distance of its true position from the formation goal
//   built from the LEADER'S TRUE state and the offsets (formationGoalState), at every step.
//   formation_error_rms_m is the RMS over followers and the steps that are "settled and
//   straight": t >= settle_time_s and t outside [t_c - corner_lead_s, t_c + corner_settle_s] for
//   each corner time t_c of the mission path (arrival of the reference at an interior waypoint).
//   corner_lead_s defaults to the prediction horizon N_p T: the leader's plan sees the corner that
//   early and starts to turn. formation_error_path_frame_rms_m: the same window, the offsets
//   turned by the leader's reference heading (the direction of its mission path there) instead
//   of its true heading: the slots the followers are asked to fly, without the leader's yaw
//   corrections (a hovercraft yaws to counter a lateral push) swinging them about it, which at
//   offsets of 15-30 m dominates the error above under gusts. synchronisation_time_s: the first
//   step at which every follower is within sync_threshold_m of its goal.
// Packets: counts of the packet log's events; delays are age_s (now - plan stamp, relays
//   included) of accepted packets.
// Codec: payload and overhead floats of the own packets (the most frequent size), the paper's
//   compression factor 1 - (q + overhead) / (n N_p), raw_floats = n N_p; codec_position_rms_m
//   is the RMS over all encoded samples (the root mean of the per-plan mean squares).
// Solver: percentiles over agent-steps (linear interpolation between order statistics);
//   cpu_s_per_sim_s = sum of step CPU time over agents / sim_duration_s.
// Repulsion: the first step at which an agent's accepted plan has a collision term
//   (collision_terms > 0) or Phi > 0, and that agent's distance to its nearest agent then.
// Small gain: small_gain.h, with w_max^i the largest error norm |x_j - g_j| of i's in-neighbours
//   over the run (g_j: the follower's formation goal from the leader's true state, or the
//   leader's and independent agents' own reference; heading wrapped). The *_local_* fractions
//   repeat the pointwise check with a local bound instead: w_max^i(t) = the largest error norm
//   of i's in-neighbours at that step, so the gains shrink where the neighbours are on track.
// Decrease test (trajectory level): an agent-step t is eligible when V_i is known at t and at
//   the next step, V_i(t) > c_i (above the offset) and V_i(t) > max_j gamma_ij(V_j(t)) over
//   the in-neighbours with a value (the pointwise condition holds there); it decreased when
//   V_i(t+1) < V_i(t). The dissipation the small-gain argument relies on says every eligible
//   step decreases. Steps with t in [t_c - corner_lead_s, t_c + corner_settle_s] of a corner
//   t_c (the reference jumps, which no decrease condition covers) are counted apart.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "common/analysis/run_data.h"
#include "common/analysis/small_gain.h"
#include "common/analysis/small_gain_cycles.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc {

struct MetricsOptions {
  double settle_time_s = 10.0;    // formation error ignores the initial transient before this
  double corner_lead_s = -1.0;    // excluded before each corner; < 0: N_p T
  double corner_settle_s = 10.0;  // excluded after each corner
  double sync_threshold_m = 1.0;  // formation error below which a follower is synchronised
  double small_gain_k = kPaperSmallGainK;
};

inline constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();

struct CollisionEvent {
  int agent_a = 0;  // smaller id
  int agent_b = 0;
  double start_s = 0.0;  // first step below R_min
  double end_s = 0.0;    // last step below R_min
  double min_separation_m = 0.0;
};

// The decrease test (above): eligible agent-steps and the fraction of them at which V_i
// decreased, away from corners and near them.
struct SmallGainDecreaseTest {
  int steps = 0;
  double fraction = kUndefined;
  int corner_steps = 0;
  double corner_fraction = kUndefined;
};

struct AgentMetrics {
  int id = 0;
  std::string role;
  int block = 0;                              // strongly connected block (small_gain.h)
  double formation_error_rms_m = kUndefined;  // followers only, same window as the run's
  double formation_error_max_m = kUndefined;  // in the window
  double min_separation_m = kUndefined;       // to any other agent
  int nearest_agent = -1;                     // at that moment
  double solve_ms_p50 = 0.0;
  double solve_ms_p99 = 0.0;
  int solver_fallbacks = 0;
  double cpu_s = 0.0;  // sum of step CPU time
  double codec_position_rms_m = 0.0;
  int collision_term_steps = 0;  // steps with a collision term active
  double first_repulsion_time_s = kUndefined;
  double separation_at_first_repulsion_m = kUndefined;
  std::int64_t packets_accepted = 0;  // at this agent
  std::int64_t packets_dropped = 0;
  double mean_delay_s = kUndefined;    // of the packets it accepted
  double neighbour_bound_w_max = 0.0;  // small gain w_max^i
  double lambda_s_max = 0.0;
  double small_gain_pointwise_lemma2_fraction = kUndefined;  // Lemma 2 (in-block)
  double small_gain_pointwise_all_fraction = kUndefined;     // eq. SGC_expanded over all neighbours
  double small_gain_offset = 0.0;                            // c_i of small_gain.h
  int small_gain_above_offset_steps = 0;                     // steps with V_i > c_i
  double small_gain_pointwise_above_offset_lemma2_fraction =
      kUndefined;  // Lemma 2 holds, among those steps
};

struct RunMetrics {
  std::string scenario;
  double sim_duration_s = 0.0;
  double sample_time_s = 0.0;
  int steps = 0;
  int agent_count = 0;
  double safety_radius_m = 0.0;

  double min_separation_m = kUndefined;
  int min_separation_pair[2] = {-1, -1};
  double min_separation_time_s = kUndefined;
  int collisions = 0;
  int collision_pairs = 0;
  int collision_samples = 0;
  std::vector<CollisionEvent> collision_events;

  double max_input_violation_n = 0.0;
  double max_yaw_rate_violation_radps = 0.0;
  int input_violation_samples = 0;
  int yaw_rate_violation_samples = 0;

  double formation_error_rms_m = kUndefined;
  double formation_error_max_m = kUndefined;
  int formation_error_samples = 0;                         // (follower, step) samples in the window
  double formation_error_rms_after_settle_m = kUndefined;  // t >= settle, corners included
  double formation_error_path_frame_rms_m = kUndefined;    // the window, the path's heading
  double synchronisation_time_s = kUndefined;
  double settle_time_s = 0.0;  // the window actually used
  double corner_lead_s = 0.0;
  double corner_settle_s = 0.0;
  std::vector<double> corner_times_s;

  std::int64_t packets_sent = 0;  // own packets (one per agent and step)
  std::int64_t packets_relayed = 0;
  std::int64_t packets_delivered = 0;                // accepted receptions
  std::int64_t packets_dropped = 0;                  // dropped receptions
  std::map<std::string, std::int64_t> drop_reasons;  // reason up to the first ':'
  double mean_delay_s = kUndefined;
  double max_delay_s = kUndefined;
  double delay_p50_s = kUndefined;
  double delay_p95_s = kUndefined;
  std::map<int, double> mean_delay_by_hop_s;  // hop count of the accepted copy

  std::string codec;  // scenario codec.kind
  int payload_floats = 0;
  int overhead_floats = 0;
  int raw_floats = 0;                      // n N_p, the paper's uncompressed count
  double compression_factor = kUndefined;  // overhead included
  double compression_factor_payload_only = kUndefined;
  double wire_bytes_mean = 0.0;
  int raw_wire_bytes = 0;  // a raw-codec packet of the same horizon
  double codec_position_rms_m = 0.0;
  double codec_max_error_m = 0.0;
  double codec_fit_ms_p50 = 0.0;

  double solve_ms_p50 = 0.0;
  double solve_ms_p99 = 0.0;
  double solve_ms_max = 0.0;
  double iterations_mean = 0.0;
  int solver_fallbacks = 0;
  int solver_retries = 0;  // solves repeated with MUMPS after the LDL^T one failed
  // Soft constraints: the terminal-set slack sigma and (constraint mode) the separation slack.
  double plan_slack_max = 0.0;
  int plan_slack_steps = 0;  // agent-steps with sigma > 1e-6
  double separation_slack_max_m = 0.0;
  int separation_slack_steps = 0;  // agent-steps with a separation slack > 1e-6 m
  // Theorem 3's weight-ratio condition (eq. colav_weight_condition, Corollary 1's design): the
  // agent-steps at which the ratio in use was below the bound a_bar_t; at the others
  // collision.min_weight_ratio stood in (common/potential/spatial_filter_design.h).
  int filter_bound_met_steps = 0;
  int agent_steps = 0;  // step reports in the run (the denominator of the counts above)
  std::map<std::string, int> solver_status_counts;
  std::map<std::string, int> fallback_reason_counts;  // by cause (FallbackReason)
  std::map<std::string, int> fallback_plan_counts;    // by the plan applied instead
  double cpu_s_per_sim_s = 0.0;

  double first_repulsion_time_s = kUndefined;
  double separation_at_first_repulsion_m = kUndefined;
  int first_repulsion_agent = -1;
  int collision_term_steps = 0;  // agent-steps with a collision term

  double small_gain_k = 0.0;
  double small_gain_pointwise_lemma2_fraction = kUndefined;   // agent-steps, Lemma 2 (in-block)
  double small_gain_pointwise_all_fraction = kUndefined;      // agent-steps, all in-neighbours
  double small_gain_pointwise_network_fraction = kUndefined;  // steps at which every block holds
  double small_gain_pointwise_local_lemma2_fraction = kUndefined;  // Lemma 2, w_max^i(t) local
  double small_gain_pointwise_local_all_fraction =
      kUndefined;  // all in-neighbours, w_max^i(t) local
  // Above the offset (V_i > c_i, small_gain.h), where the practical condition can hold at all:
  int small_gain_above_offset_steps = 0;                                  // agent-steps
  double small_gain_pointwise_above_offset_lemma2_fraction = kUndefined;  // of them, Lemma 2 holds
  double small_gain_pointwise_above_offset_all_fraction =
      kUndefined;  // of them, all neighbours hold
  // Decrease test above with Remark 1's gains, and with the corrected gains chi_ij (and their
  // offsets c_i): how often the premise holds at all, and whether V_i fell there.
  SmallGainDecreaseTest small_gain_decrease;
  SmallGainDecreaseTest small_gain_corrected_decrease;
  bool strongly_connected = false;
  std::vector<std::vector<int>> blocks;
  // The cycle condition with the same (Remark 1) gains, small_gain_cycles.h, on (0, R] with R
  // the largest V_i of the run: every simple cycle within a block and its offset r*.
  SmallGainCycleCheck small_gain_cycles;
  // The same cycle condition with the gains in the correct orientation (small_gain.h,
  // docs/design/theory.md) at the decrease margin k = kCorrectedSmallGainK, on the same (0, R].
  SmallGainCycleCheck small_gain_cycles_corrected;

  std::vector<AgentMetrics> agents;  // scenario order
};

// Time series behind the figures: rows are the grid's steps, columns the scenario's agents;
// NaN where a value does not exist (no sample, not a follower, no neighbour).
struct RunSeries {
  std::vector<double> times_s;
  std::vector<int> agent_ids;
  Eigen::MatrixXd formation_error_m;      // followers' position error against the formation goal
  std::vector<bool> formation_window;     // the step counts in formation_error_rms_m
  Eigen::MatrixXd own_error_norm;         // |x_i - g_i| (full state, heading wrapped)
  Eigen::MatrixXd goal_position_error_m;  // |p_i - p(g_i)|: distance from the own goal position
  Eigen::MatrixXd nearest_separation_m;   // distance to the nearest other agent
  Eigen::VectorXd min_separation_m;       // over all pairs
  Eigen::MatrixXd small_gain_value;       // V_i (the cost J)
  Eigen::MatrixXd small_gain_max_gain;    // max_j gamma_ij(V_j) over in-neighbours
  Eigen::MatrixXd small_gain_block_gain;  // the same over in-block in-neighbours
};

struct RunAnalysis {
  RunMetrics metrics;
  RunSeries series;
  SmallGainNetwork small_gain;            // Remark 1's gains, k = MetricsOptions::small_gain_k
  SmallGainNetwork small_gain_corrected;  // the corrected gains, the same w_max^i
};

// Throws RunDataError when the run does not fit the scenario (unknown agents, duplicate rows)
// and std::invalid_argument for options out of range.
RunAnalysis analyseRun(const ScenarioSettings& scenario, const RunData& run,
                       const MetricsOptions& options = {});

// q in [0, 1] by linear interpolation between order statistics; NaN for no values.
double quantile(std::vector<double> values, double q);

}  // namespace dnmpc
