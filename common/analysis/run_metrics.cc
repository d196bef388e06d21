#include "common/analysis/run_metrics.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>

#include "common/analysis/run_grid.h"
#include "common/codec/codec_size.h"
#include "common/core/angles.h"
#include "common/graph/formation.h"
#include "common/graph/waypoint_path.h"
#include "common/nmpc/local_controller.h"
#include "common/nmpc/nonlinear_program.h"
#include "common/settings/scenario_graph.h"
#include "common/settings/setting_names.h"

namespace dnmpc {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

Vector2 position(const State& state) { return Vector2(state(kX), state(kY)); }

// Times at which the reference reaches each interior waypoint.
std::vector<double> cornerTimes(const ScenarioSettings& scenario) {
  std::vector<double> times;
  const std::vector<Vector2>& waypoints = scenario.mission.waypoints_m;
  double length_m = 0.0;
  for (std::size_t k = 1; k + 1 < waypoints.size(); ++k) {
    length_m += (waypoints[k] - waypoints[k - 1]).norm();
    times.push_back(length_m / scenario.mission.cruise_speed_mps);
  }
  return times;
}

double rootMeanSquare(double sum_of_squares, int count) {
  return count > 0 ? std::sqrt(sum_of_squares / count) : kNan;
}

double meanOf(const std::vector<double>& values) {
  if (values.empty()) return kNan;
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

void validateOptions(const MetricsOptions& options) {
  const auto check = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("metrics options: " + what);
  };
  check(std::isfinite(options.settle_time_s) && options.settle_time_s >= 0.0,
        "settle_time_s must be finite and >= 0");
  check(std::isfinite(options.corner_lead_s), "corner_lead_s must be finite (< 0: N_p T)");
  check(std::isfinite(options.corner_settle_s) && options.corner_settle_s >= 0.0,
        "corner_settle_s must be finite and >= 0");
  check(std::isfinite(options.sync_threshold_m) && options.sync_threshold_m > 0.0,
        "sync_threshold_m must be finite and > 0");
  check(std::isfinite(options.small_gain_k) && options.small_gain_k > 0.0,
        "small_gain_k must be finite and > 0");
}

// The decrease test of run_metrics.h: `gains` holds max_j gamma_ij(V_j) per step and agent (NaN:
// no neighbour with a value), the offsets c_i from `network`.
SmallGainDecreaseTest decreaseTest(const RunGrid& grid, const RunMetrics& m,
                                   const Eigen::MatrixXd& values, const Eigen::MatrixXd& gains,
                                   const SmallGainNetwork& network) {
  SmallGainDecreaseTest test;
  int decreased = 0, corner_decreased = 0;
  for (Eigen::Index t = 0; t + 1 < values.rows(); ++t) {
    const double time_s = grid.time_s(static_cast<int>(t));
    bool near_corner = false;
    for (double corner : m.corner_times_s) {
      near_corner = near_corner ||
                    (time_s >= corner - m.corner_lead_s && time_s <= corner + m.corner_settle_s);
    }
    for (Eigen::Index a = 0; a < values.cols(); ++a) {
      const double v = values(t, a);
      const double next = values(t + 1, a);
      const double gain = gains(t, a);
      if (!std::isfinite(v) || !std::isfinite(next)) continue;
      if (!(v > network.agents[static_cast<std::size_t>(a)].offset) ||
          (!std::isnan(gain) && !(v > gain))) {
        continue;
      }
      const bool down = next < v;
      if (near_corner) {
        ++test.corner_steps;
        corner_decreased += down ? 1 : 0;
      } else {
        ++test.steps;
        decreased += down ? 1 : 0;
      }
    }
  }
  if (test.steps > 0) test.fraction = static_cast<double>(decreased) / test.steps;
  if (test.corner_steps > 0) {
    test.corner_fraction = static_cast<double>(corner_decreased) / test.corner_steps;
  }
  return test;
}

// Separation from the true positions at every step: nearest and minimum distances, collisions
// as maximal runs of steps with a pair inside R_min.
void separationMetrics(const ScenarioSettings& scenario, const RunGrid& grid, RunMetrics& m,
                       RunSeries& s) {
  const int times = grid.timeCount();
  const int agents = grid.agentCount();
  const double safety_radius_m = scenario.collision.safety_radius_m;
  // open_event[a * agents + b]: index into collision_events of the pair's ongoing event, or -1.
  std::vector<int> open_event(static_cast<std::size_t>(agents * agents), -1);
  std::vector<bool> pair_collided(static_cast<std::size_t>(agents * agents), false);
  for (int t = 0; t < times; ++t) {
    for (int a = 0; a < agents; ++a) {
      const AgentStepReport* ra = grid.at(t, a);
      for (int b = a + 1; b < agents; ++b) {
        const AgentStepReport* rb = grid.at(t, b);
        int& event = open_event[a * agents + b];
        if (ra == nullptr || rb == nullptr) {
          event = -1;
          continue;
        }
        const double d = (position(ra->state) - position(rb->state)).norm();
        for (int k : {a, b}) {
          double& nearest = s.nearest_separation_m(t, k);
          if (std::isnan(nearest) || d < nearest) nearest = d;
        }
        if (std::isnan(s.min_separation_m(t)) || d < s.min_separation_m(t)) {
          s.min_separation_m(t) = d;
        }
        if (std::isnan(m.min_separation_m) || d < m.min_separation_m) {
          m.min_separation_m = d;
          m.min_separation_pair[0] = grid.agentIds()[a];
          m.min_separation_pair[1] = grid.agentIds()[b];
          m.min_separation_time_s = grid.time_s(t);
        }
        for (int k : {a, b}) {
          AgentMetrics& am = m.agents[k];
          if (std::isnan(am.min_separation_m) || d < am.min_separation_m) {
            am.min_separation_m = d;
            am.nearest_agent = grid.agentIds()[k == a ? b : a];
          }
        }
        if (d < safety_radius_m) {
          ++m.collision_samples;
          pair_collided[a * agents + b] = true;
          if (event < 0) {
            CollisionEvent e;
            e.agent_a = std::min(grid.agentIds()[a], grid.agentIds()[b]);
            e.agent_b = std::max(grid.agentIds()[a], grid.agentIds()[b]);
            e.start_s = grid.time_s(t);
            e.min_separation_m = d;
            event = static_cast<int>(m.collision_events.size());
            m.collision_events.push_back(e);
          }
          CollisionEvent& e = m.collision_events[event];
          e.end_s = grid.time_s(t);
          e.min_separation_m = std::min(e.min_separation_m, d);
        } else {
          event = -1;
        }
      }
    }
  }
  m.collisions = static_cast<int>(m.collision_events.size());
  m.collision_pairs =
      static_cast<int>(std::count(pair_collided.begin(), pair_collided.end(), true));
}

// Inputs and yaw rates against their bounds.
void constraintMetrics(const ScenarioSettings& scenario, const RunData& run, RunMetrics& m) {
  for (const AgentStepReport& r : run.steps) {
    const double thrust_excess = r.input.cwiseAbs().maxCoeff() - scenario.constraints.max_thrust_n;
    const double yaw_excess = std::abs(r.state(kOmega)) - scenario.constraints.max_yaw_rate_radps;
    if (thrust_excess > 0.0) ++m.input_violation_samples;
    if (yaw_excess > 0.0) ++m.yaw_rate_violation_samples;
    m.max_input_violation_n = std::max(m.max_input_violation_n, thrust_excess);
    m.max_yaw_rate_violation_radps = std::max(m.max_yaw_rate_violation_radps, yaw_excess);
  }
}

// The followers' formation error against the goal from the leader's true state, every agent's
// own error against its goal, synchronisation, the settled and corner windows.
void goalMetrics(const ScenarioSettings& scenario, const MetricsOptions& options,
                 const RunGrid& grid, RunMetrics& m, RunSeries& s) {
  const int times = grid.timeCount();
  const int agents = grid.agentCount();
  const double sample_time_s = scenario.horizon.sample_time_s;
  const int leader_id = leaderId(scenario);
  const int leader = leader_id >= 0 ? grid.agentIndex(leader_id) : -1;
  std::vector<std::optional<WaypointPath>> paths(static_cast<std::size_t>(agents));
  for (int a = 0; a < agents; ++a) {
    const AgentSettings& settings = scenario.agents[a];
    if (settings.role == AgentRole::kIndependent ||
        (settings.role == AgentRole::kLeader && scenario.mission.waypoints_m.size() >= 2)) {
      paths[a].emplace(referencePath(scenario, settings.id));
    }
  }
  m.settle_time_s = options.settle_time_s;
  m.corner_lead_s = options.corner_lead_s >= 0.0
                        ? options.corner_lead_s
                        : scenario.horizon.prediction_steps * sample_time_s;
  m.corner_settle_s = options.corner_settle_s;
  if (leader >= 0) m.corner_times_s = cornerTimes(scenario);
  double window_sum = 0.0, settled_sum = 0.0, path_frame_sum = 0.0;
  int settled_count = 0, path_frame_count = 0;
  std::vector<double> agent_sum(static_cast<std::size_t>(agents), 0.0);
  std::vector<int> agent_count(static_cast<std::size_t>(agents), 0);
  bool any_follower = false;
  for (int t = 0; t < times; ++t) {
    const double time_s = grid.time_s(t);
    bool in_window = time_s >= options.settle_time_s - 1e-9;
    for (double corner : m.corner_times_s) {
      if (time_s >= corner - m.corner_lead_s && time_s <= corner + m.corner_settle_s) {
        in_window = false;
      }
    }
    s.formation_window[t] = in_window;
    const AgentStepReport* leader_report = leader >= 0 ? grid.at(t, leader) : nullptr;
    bool all_synchronised = true;
    bool followers_seen = false;
    for (int a = 0; a < agents; ++a) {
      const AgentStepReport* r = grid.at(t, a);
      const AgentSettings& settings = scenario.agents[a];
      if (r == nullptr) continue;
      std::optional<State> goal;
      if (paths[a]) goal = paths[a]->referenceAt(time_s);
      if (settings.role == AgentRole::kFollower && leader_report != nullptr) {
        goal = formationGoalState(
            leader_report->state,
            settings.formation_offset_m - scenario.agents[leader].formation_offset_m);
        const double error_m = (position(r->state) - position(*goal)).norm();
        s.formation_error_m(t, a) = error_m;
        any_follower = followers_seen = true;
        if (error_m >= options.sync_threshold_m) all_synchronised = false;
        if (time_s >= options.settle_time_s - 1e-9) {
          settled_sum += error_m * error_m;
          ++settled_count;
        }
        if (in_window && paths[leader]) {
          State path_aligned = leader_report->state;
          path_aligned(kTheta) = paths[leader]->referenceAt(time_s)(kTheta);
          const double path_error_m =
              (position(r->state) -
               position(formationGoalState(
                   path_aligned,
                   settings.formation_offset_m - scenario.agents[leader].formation_offset_m)))
                  .norm();
          path_frame_sum += path_error_m * path_error_m;
          ++path_frame_count;
        }
        if (in_window) {
          window_sum += error_m * error_m;
          ++m.formation_error_samples;
          agent_sum[a] += error_m * error_m;
          ++agent_count[a];
          m.formation_error_max_m = std::isnan(m.formation_error_max_m)
                                        ? error_m
                                        : std::max(m.formation_error_max_m, error_m);
          AgentMetrics& am = m.agents[a];
          am.formation_error_max_m = std::isnan(am.formation_error_max_m)
                                         ? error_m
                                         : std::max(am.formation_error_max_m, error_m);
        }
      }
      if (goal) {
        State error = r->state - *goal;
        error(kTheta) = wrapAngle(error(kTheta));
        s.own_error_norm(t, a) = error.norm();
        s.goal_position_error_m(t, a) = std::hypot(error(kX), error(kY));
      }
    }
    if (followers_seen && all_synchronised && std::isnan(m.synchronisation_time_s)) {
      m.synchronisation_time_s = time_s;
    }
  }
  if (any_follower) {
    m.formation_error_rms_m = rootMeanSquare(window_sum, m.formation_error_samples);
    m.formation_error_rms_after_settle_m = rootMeanSquare(settled_sum, settled_count);
    m.formation_error_path_frame_rms_m = rootMeanSquare(path_frame_sum, path_frame_count);
    for (int a = 0; a < agents; ++a) {
      if (scenario.agents[a].role == AgentRole::kFollower) {
        m.agents[a].formation_error_rms_m = rootMeanSquare(agent_sum[a], agent_count[a]);
      }
    }
  }
}

// The three small-gain checks (small_gain.h, small_gain_cycles.h, docs/design/theory.md):
// pointwise, cycle condition, decrease test, with Remark 1's and the corrected gains.
void smallGainMetrics(const ScenarioSettings& scenario, const MetricsOptions& options,
                      const RunGrid& grid, RunAnalysis& analysis) {
  const int times = grid.timeCount();
  const int agents = grid.agentCount();
  RunMetrics& m = analysis.metrics;
  RunSeries& s = analysis.series;
  std::map<int, double> neighbour_bounds;
  for (int a = 0; a < agents; ++a) {
    double bound = 0.0;
    for (int j : scenario.agents[a].in_neighbours) {
      const int ja = grid.agentIndex(j);
      for (int t = 0; t < times; ++t) {
        const double e = s.own_error_norm(t, ja);
        if (!std::isnan(e)) bound = std::max(bound, e);
      }
    }
    neighbour_bounds[grid.agentIds()[a]] = bound;
  }
  analysis.small_gain = designSmallGainNetwork(scenario, neighbour_bounds, options.small_gain_k);
  analysis.small_gain_corrected = designSmallGainNetwork(
      scenario, neighbour_bounds, kCorrectedSmallGainK, SmallGainGains::kCorrected);
  const SmallGainNetwork& network = analysis.small_gain;
  m.small_gain_k = network.k;
  m.strongly_connected = network.strongly_connected;
  m.blocks = network.blocks;
  Eigen::VectorXd values(agents);
  SmallGainStepCheck check, corrected_check;
  // max_j chi_ij(V_j) with the corrected gains, for their decrease test.
  Eigen::MatrixXd corrected_max_gain = Eigen::MatrixXd::Constant(times, agents, kNan);
  int checked = 0, satisfied = 0, full_satisfied = 0, network_steps = 0, network_satisfied = 0;
  std::vector<int> agent_checked(static_cast<std::size_t>(agents), 0);
  std::vector<int> agent_satisfied(static_cast<std::size_t>(agents), 0);
  std::vector<int> agent_full(static_cast<std::size_t>(agents), 0);
  std::vector<int> agent_outside(static_cast<std::size_t>(agents), 0);
  std::vector<int> agent_outside_satisfied(static_cast<std::size_t>(agents), 0);
  int outside_full_satisfied = 0;
  int local_checked = 0, local_full = 0, local_block = 0;
  for (int t = 0; t < times; ++t) {
    for (int a = 0; a < agents; ++a) {
      const AgentStepReport* r = grid.at(t, a);
      values(a) = r != nullptr && std::isfinite(r->cost) ? r->cost : kNan;
    }
    // The same check with a local bound: w_max^i(t) the largest current error of i's
    // in-neighbours instead of the run's worst (run_metrics.h).
    std::map<int, double> local_bounds;
    for (int a = 0; a < agents; ++a) {
      double bound = 0.0;
      for (int j : scenario.agents[a].in_neighbours) {
        const double e = s.own_error_norm(t, grid.agentIndex(j));
        if (!std::isnan(e)) bound = std::max(bound, e);
      }
      local_bounds[grid.agentIds()[a]] = bound;
    }
    checkSmallGain(designSmallGainNetwork(scenario, local_bounds, options.small_gain_k), values,
                   &check);
    for (int a = 0; a < agents; ++a) {
      const SmallGainAgentCheck& c = check.agents[a];
      if (!c.has_value) continue;
      ++local_checked;
      local_full += c.satisfied ? 1 : 0;
      local_block += c.block_satisfied ? 1 : 0;
    }
    checkSmallGain(analysis.small_gain_corrected, values, &corrected_check);
    for (int a = 0; a < agents; ++a) {
      const SmallGainAgentCheck& c = corrected_check.agents[a];
      if (c.has_value && c.max_gain_neighbour >= 0) corrected_max_gain(t, a) = c.max_gain;
    }
    checkSmallGain(network, values, &check);
    bool any = false;
    for (int a = 0; a < agents; ++a) {
      const SmallGainAgentCheck& c = check.agents[a];
      if (!c.has_value) continue;
      any = true;
      s.small_gain_value(t, a) = c.value;
      if (c.max_gain_neighbour >= 0) s.small_gain_max_gain(t, a) = c.max_gain;
      if (c.max_block_neighbour >= 0) s.small_gain_block_gain(t, a) = c.max_block_gain;
      ++checked;
      ++agent_checked[a];
      if (c.block_satisfied) {
        ++satisfied;
        ++agent_satisfied[a];
      }
      if (c.satisfied) {
        ++full_satisfied;
        ++agent_full[a];
      }
      if (c.above_offset) {
        ++agent_outside[a];
        if (c.block_satisfied) ++agent_outside_satisfied[a];
        if (c.satisfied) ++outside_full_satisfied;
      }
    }
    if (any) {
      ++network_steps;
      if (check.network_satisfied) ++network_satisfied;
    }
  }
  if (local_checked > 0) {
    m.small_gain_pointwise_local_all_fraction = static_cast<double>(local_full) / local_checked;
    m.small_gain_pointwise_local_lemma2_fraction = static_cast<double>(local_block) / local_checked;
  }
  if (checked > 0) {
    m.small_gain_pointwise_lemma2_fraction = static_cast<double>(satisfied) / checked;
    m.small_gain_pointwise_all_fraction = static_cast<double>(full_satisfied) / checked;
    m.small_gain_pointwise_network_fraction =
        static_cast<double>(network_satisfied) / network_steps;
  }
  int outside = 0, outside_satisfied = 0;
  for (int a = 0; a < agents; ++a) {
    outside += agent_outside[a];
    outside_satisfied += agent_outside_satisfied[a];
  }
  // The cycle condition up to the largest cost of the run (nothing to check without a cost).
  double largest_value = 0.0;
  for (int t = 0; t < times; ++t) {
    for (int a = 0; a < agents; ++a) {
      const double v = s.small_gain_value(t, a);
      if (std::isfinite(v)) largest_value = std::max(largest_value, v);
    }
  }
  if (largest_value > 0.0) {
    m.small_gain_cycles = checkSmallGainCycles(network, largest_value);
    m.small_gain_cycles_corrected =
        checkSmallGainCycles(analysis.small_gain_corrected, largest_value);
  }
  // The decrease test (run_metrics.h), corners counted apart, with either gain set.
  m.small_gain_decrease = decreaseTest(grid, m, s.small_gain_value, s.small_gain_max_gain, network);
  m.small_gain_corrected_decrease =
      decreaseTest(grid, m, s.small_gain_value, corrected_max_gain, analysis.small_gain_corrected);
  m.small_gain_above_offset_steps = outside;
  if (outside > 0) {
    m.small_gain_pointwise_above_offset_lemma2_fraction =
        static_cast<double>(outside_satisfied) / outside;
    m.small_gain_pointwise_above_offset_all_fraction =
        static_cast<double>(outside_full_satisfied) / outside;
  }
  for (int a = 0; a < agents; ++a) {
    AgentMetrics& am = m.agents[a];
    am.small_gain_offset = network.agents[a].offset;
    am.small_gain_above_offset_steps = agent_outside[a];
    if (agent_outside[a] > 0) {
      am.small_gain_pointwise_above_offset_lemma2_fraction =
          static_cast<double>(agent_outside_satisfied[a]) / agent_outside[a];
    }
    am.block = network.agents[a].block;
    am.neighbour_bound_w_max = network.agents[a].parameters.neighbour_bound;
    am.lambda_s_max = network.agents[a].parameters.lambda_s_max;
    if (agent_checked[a] > 0) {
      am.small_gain_pointwise_lemma2_fraction =
          static_cast<double>(agent_satisfied[a]) / agent_checked[a];
      am.small_gain_pointwise_all_fraction = static_cast<double>(agent_full[a]) / agent_checked[a];
    }
  }
}

// Solver statuses, fallbacks and retries, soft-constraint slacks, solve-time percentiles, CPU,
// codec error and sizes, the first repulsion.
void solverAndCodecMetrics(const ScenarioSettings& scenario, const RunData& run,
                           const RunGrid& grid, RunMetrics& m, RunSeries& s) {
  const int agents = grid.agentCount();
  std::vector<double> solve_ms, fit_ms;
  std::vector<std::vector<double>> agent_solve_ms(static_cast<std::size_t>(agents));
  std::vector<double> agent_codec_sum(static_cast<std::size_t>(agents), 0.0);
  std::vector<int> agent_codec_count(static_cast<std::size_t>(agents), 0);
  std::map<std::pair<int, int>, int> packet_sizes;
  double codec_sum = 0.0, wire_sum = 0.0, iterations_sum = 0.0, cpu_s = 0.0;
  for (const AgentStepReport& r : run.steps) {
    const int a = grid.agentIndex(r.agent_id);
    AgentMetrics& am = m.agents[a];
    solve_ms.push_back(r.solve_time_s * 1e3);
    agent_solve_ms[a].push_back(r.solve_time_s * 1e3);
    fit_ms.push_back(r.codec_fit_time_s * 1e3);
    iterations_sum += r.iterations;
    m.solver_retries += r.solver_retries;
    if (r.fallback) {
      ++m.solver_fallbacks;
      ++am.solver_fallbacks;
      ++m.fallback_reason_counts[toString(static_cast<FallbackReason>(r.fallback_reason))];
      ++m.fallback_plan_counts[toString(static_cast<FallbackPlan>(r.fallback_plan))];
    }
    ++m.solver_status_counts[toString(static_cast<SolveStatus>(r.solver_status))];
    m.plan_slack_max = std::max(m.plan_slack_max, r.plan_slack);
    m.plan_slack_steps += r.plan_slack > 1e-6 ? 1 : 0;
    m.separation_slack_max_m = std::max(m.separation_slack_max_m, r.separation_slack_m);
    m.separation_slack_steps += r.separation_slack_m > 1e-6 ? 1 : 0;
    m.filter_bound_met_steps += r.filter_bound_met ? 1 : 0;
    cpu_s += r.step_cpu_time_s;
    am.cpu_s += r.step_cpu_time_s;
    codec_sum += r.codec_rms_m * r.codec_rms_m;
    agent_codec_sum[a] += r.codec_rms_m * r.codec_rms_m;
    ++agent_codec_count[a];
    m.codec_max_error_m = std::max(m.codec_max_error_m, r.codec_max_error_m);
    wire_sum += r.wire_bytes;
    ++packet_sizes[{r.payload_floats, r.overhead_floats}];
    if (r.collision_terms > 0 || r.potential > 0.0) {
      ++m.collision_term_steps;
      ++am.collision_term_steps;
      const double time_s = static_cast<double>(r.stamp_ns) * 1e-9;
      const int t = static_cast<int>(
          std::lower_bound(grid.stamps_ns().begin(), grid.stamps_ns().end(), r.stamp_ns) -
          grid.stamps_ns().begin());
      const double separation = s.nearest_separation_m(t, a);
      if (std::isnan(am.first_repulsion_time_s)) {
        am.first_repulsion_time_s = time_s;
        am.separation_at_first_repulsion_m = separation;
      }
      if (std::isnan(m.first_repulsion_time_s) || time_s < m.first_repulsion_time_s ||
          (time_s == m.first_repulsion_time_s && separation < m.separation_at_first_repulsion_m)) {
        m.first_repulsion_time_s = time_s;
        m.separation_at_first_repulsion_m = separation;
        m.first_repulsion_agent = r.agent_id;
      }
    }
  }
  m.agent_steps = static_cast<int>(run.steps.size());
  const double step_count = static_cast<double>(run.steps.size());
  if (!run.steps.empty()) {
    m.solve_ms_p50 = quantile(solve_ms, 0.5);
    m.solve_ms_p99 = quantile(solve_ms, 0.99);
    m.solve_ms_max = *std::max_element(solve_ms.begin(), solve_ms.end());
    m.codec_fit_ms_p50 = quantile(fit_ms, 0.5);
    m.iterations_mean = iterations_sum / step_count;
    m.codec_position_rms_m = std::sqrt(codec_sum / step_count);
    m.wire_bytes_mean = wire_sum / step_count;
  }
  m.cpu_s_per_sim_s = m.sim_duration_s > 0.0 ? cpu_s / m.sim_duration_s : 0.0;
  for (int a = 0; a < agents; ++a) {
    m.agents[a].solve_ms_p50 = quantile(agent_solve_ms[a], 0.5);
    m.agents[a].solve_ms_p99 = quantile(agent_solve_ms[a], 0.99);
    m.agents[a].codec_position_rms_m =
        agent_codec_count[a] > 0 ? std::sqrt(agent_codec_sum[a] / agent_codec_count[a]) : kNan;
  }

  m.codec = settingName(scenario.codec.kind);
  m.raw_floats = kStateSize * scenario.horizon.prediction_steps;
  m.raw_wire_bytes = wireBytes(kStateSize * (scenario.horizon.prediction_steps + 1), 0);
  if (!packet_sizes.empty()) {
    const auto most =
        std::max_element(packet_sizes.begin(), packet_sizes.end(),
                         [](const auto& x, const auto& y) { return x.second < y.second; });
    m.payload_floats = most->first.first;
    m.overhead_floats = most->first.second;
    m.compression_factor =
        compressionFactor(m.payload_floats, m.overhead_floats, scenario.horizon.prediction_steps);
    m.compression_factor_payload_only =
        compressionFactor(m.payload_floats, 0, scenario.horizon.prediction_steps);
  }
}

// Packets sent, relayed, accepted and dropped, and the delays of the accepted ones.
void packetMetrics(const RunData& run, const RunGrid& grid, RunMetrics& m) {
  const int agents = grid.agentCount();
  std::vector<double> delays;
  std::map<int, std::vector<double>> delays_by_hop;
  std::vector<std::vector<double>> agent_delays(static_cast<std::size_t>(agents));
  for (const PacketEvent& e : run.packets) {
    const int a = grid.agentIndex(e.agent_id);
    switch (e.kind) {
      case PacketEventKind::kSent:
        ++m.packets_sent;
        break;
      case PacketEventKind::kRelayed:
        ++m.packets_relayed;
        break;
      case PacketEventKind::kAccepted:
        ++m.packets_delivered;
        delays.push_back(e.age_s);
        delays_by_hop[e.hop_count].push_back(e.age_s);
        if (a >= 0) {
          ++m.agents[a].packets_accepted;
          agent_delays[a].push_back(e.age_s);
        }
        break;
      case PacketEventKind::kDropped: {
        ++m.packets_dropped;
        if (a >= 0) ++m.agents[a].packets_dropped;
        const std::size_t colon = e.reason.find(':');
        ++m.drop_reasons[e.reason.substr(0, colon)];
        break;
      }
    }
  }
  if (!delays.empty()) {
    m.mean_delay_s = meanOf(delays);
    m.max_delay_s = *std::max_element(delays.begin(), delays.end());
    m.delay_p50_s = quantile(delays, 0.5);
    m.delay_p95_s = quantile(delays, 0.95);
  }
  for (const auto& [hop, values_s] : delays_by_hop) m.mean_delay_by_hop_s[hop] = meanOf(values_s);
  for (int a = 0; a < agents; ++a) m.agents[a].mean_delay_s = meanOf(agent_delays[a]);
}

}  // namespace

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return kNan;
  std::sort(values.begin(), values.end());
  const double position = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const std::size_t lower = static_cast<std::size_t>(std::floor(position));
  const std::size_t upper = std::min(lower + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(lower);
  return values[lower] + fraction * (values[upper] - values[lower]);
}

RunAnalysis analyseRun(const ScenarioSettings& scenario, const RunData& run,
                       const MetricsOptions& options) {
  validateOptions(options);
  const RunGrid grid(scenario, run.steps);
  const int times = grid.timeCount();
  const int agents = grid.agentCount();
  const double sample_time_s = scenario.horizon.sample_time_s;
  const double safety_radius_m = scenario.collision.safety_radius_m;

  RunAnalysis analysis;
  RunMetrics& m = analysis.metrics;
  RunSeries& s = analysis.series;
  m.scenario = scenario.name;
  m.sample_time_s = sample_time_s;
  m.steps = times;
  m.agent_count = agents;
  m.sim_duration_s = times * sample_time_s;
  m.safety_radius_m = safety_radius_m;
  m.agents.resize(static_cast<std::size_t>(agents));
  for (int a = 0; a < agents; ++a) {
    m.agents[a].id = grid.agentIds()[a];
    m.agents[a].role = settingName(scenario.agents[a].role);
  }

  s.agent_ids = grid.agentIds();
  s.times_s.resize(static_cast<std::size_t>(times));
  for (int t = 0; t < times; ++t) s.times_s[t] = grid.time_s(t);
  s.formation_error_m = Eigen::MatrixXd::Constant(times, agents, kNan);
  s.formation_window.assign(static_cast<std::size_t>(times), false);
  s.own_error_norm = Eigen::MatrixXd::Constant(times, agents, kNan);
  s.goal_position_error_m = Eigen::MatrixXd::Constant(times, agents, kNan);
  s.nearest_separation_m = Eigen::MatrixXd::Constant(times, agents, kNan);
  s.min_separation_m = Eigen::VectorXd::Constant(times, kNan);
  s.small_gain_value = Eigen::MatrixXd::Constant(times, agents, kNan);
  s.small_gain_max_gain = Eigen::MatrixXd::Constant(times, agents, kNan);
  s.small_gain_block_gain = Eigen::MatrixXd::Constant(times, agents, kNan);

  separationMetrics(scenario, grid, analysis.metrics, analysis.series);
  constraintMetrics(scenario, run, analysis.metrics);
  goalMetrics(scenario, options, grid, analysis.metrics, analysis.series);
  smallGainMetrics(scenario, options, grid, analysis);
  solverAndCodecMetrics(scenario, run, grid, analysis.metrics, analysis.series);
  packetMetrics(run, grid, analysis.metrics);
  return analysis;
}

}  // namespace dnmpc
