#include "tools/report/report.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/analysis/run_data.h"
#include "common/settings/scenario_graph.h"
#include "common/settings/scenario_validation.h"
#include "common/settings/scenario_yaml.h"
#include "common/settings/setting_names.h"
#include "tools/launch/child_process.h"

#ifndef DNMPC_SOURCE_DIR
#define DNMPC_SOURCE_DIR ""
#endif

namespace dnmpc::report {
namespace {

namespace fs = std::filesystem;

Json idPair(int a, int b) {
  Json pair = Json::array();
  pair.push_back(a);
  pair.push_back(b);
  return pair;
}

template <typename Map>
Json countsObject(const Map& counts) {
  Json object = Json::object();
  for (const auto& [key, count] : counts) object[key] = count;
  return object;
}

}  // namespace

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << text;
  if (!out) throw std::runtime_error("error while writing '" + path + "'");
}

namespace {

std::string format(double value, const char* spec = "%.4g") {
  if (!std::isfinite(value)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, spec, value);
  return buffer;
}

// "n/a" without a unit when there is no value.
std::string withUnit(double value, const std::string& unit) {
  return std::isfinite(value) ? format(value) + " " + unit : "n/a";
}

std::string cycleIds(const SmallGainCycle& cycle) {
  std::string ids;
  for (int id : cycle.agents) ids += (ids.empty() ? "" : "-") + std::to_string(id);
  return ids;
}

void putCsv(std::ostream& out, double value) {
  if (!std::isfinite(value)) return;  // empty field: no value
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  out << buffer;
}

}  // namespace

void writeSeriesCsv(const std::string& path, const RunSeries& s) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << "t_s,agent,formation_error_m,formation_window,own_error_norm,nearest_separation_m,"
         "min_separation_m,small_gain_value,small_gain_max_gain,small_gain_block_gain\n";
  for (std::size_t t = 0; t < s.times_s.size(); ++t) {
    const auto row = static_cast<Eigen::Index>(t);
    for (std::size_t a = 0; a < s.agent_ids.size(); ++a) {
      const auto col = static_cast<Eigen::Index>(a);
      putCsv(out, s.times_s[t]);
      out << ',' << s.agent_ids[a] << ',';
      putCsv(out, s.formation_error_m(row, col));
      out << ',' << (s.formation_window[t] ? 1 : 0) << ',';
      putCsv(out, s.own_error_norm(row, col));
      out << ',';
      putCsv(out, s.nearest_separation_m(row, col));
      out << ',';
      putCsv(out, s.min_separation_m(row));
      out << ',';
      putCsv(out, s.small_gain_value(row, col));
      out << ',';
      putCsv(out, s.small_gain_max_gain(row, col));
      out << ',';
      putCsv(out, s.small_gain_block_gain(row, col));
      out << '\n';
    }
  }
  if (!out) throw std::runtime_error("error while writing '" + path + "'");
}

void writeCycleCurvesCsv(const std::string& path, const RunAnalysis& analysis, int samples,
                         std::size_t max_cycles) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << "gains,cycle,r,composed\n";
  // The cycles drawn: those with the largest offsets under Remark 1's gains (the nearest to
  // failing there), the same cycles for both gain sets.
  std::vector<const SmallGainCycle*> ranked;
  for (const SmallGainCycle& cycle : analysis.metrics.small_gain_cycles.cycles) {
    ranked.push_back(&cycle);
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const SmallGainCycle* a, const SmallGainCycle* b) {
                     return a->offset > b->offset;
                   });
  if (ranked.size() > max_cycles) ranked.resize(max_cycles);
  std::set<std::vector<int>> drawn;
  for (const SmallGainCycle* cycle : ranked) drawn.insert(cycle->agents);
  const std::pair<const SmallGainCycleCheck*, const SmallGainNetwork*> checks[] = {
      {&analysis.metrics.small_gain_cycles, &analysis.small_gain},
      {&analysis.metrics.small_gain_cycles_corrected, &analysis.small_gain_corrected}};
  for (const auto& [check, network] : checks) {
    if (!(check->upper > 0.0) || samples < 2) continue;
    // From a decade below the smallest offset (or six below R) up to R.
    double lowest = 1e-6 * check->upper;
    for (const SmallGainCycle& cycle : check->cycles) {
      if (cycle.offset > 0.0) lowest = std::min(lowest, 0.1 * cycle.offset);
    }
    for (const SmallGainCycle& cycle : check->cycles) {
      if (drawn.count(cycle.agents) == 0) continue;
      std::vector<int> indices;
      for (int id : cycle.agents) {
        for (std::size_t k = 0; k < network->agents.size(); ++k) {
          if (network->agents[k].id == id) indices.push_back(static_cast<int>(k));
        }
      }
      for (int n = 0; n < samples; ++n) {
        const double r = lowest * std::pow(check->upper / lowest, n / (samples - 1.0));
        out << toString(network->gains) << ',' << cycleIds(cycle) << ',';
        putCsv(out, r);
        out << ',';
        putCsv(out, composeCycle(*network, indices, r));
        out << '\n';
      }
    }
  }
  if (!out) throw std::runtime_error("error while writing '" + path + "'");
}

namespace {

Json vectorJson(const Vector2& v) {
  Json a = Json::array();
  a.push_back(v.x());
  a.push_back(v.y());
  return a;
}

Json plotInfo(const ScenarioSettings& scenario, const RunMetrics& m) {
  Json info = Json::object();
  info["scenario"] = scenario.name;
  info["sample_time_s"] = scenario.horizon.sample_time_s;
  info["safety_radius_m"] = scenario.collision.safety_radius_m;
  info["max_thrust_n"] = scenario.constraints.max_thrust_n;
  info["max_yaw_rate_radps"] = scenario.constraints.max_yaw_rate_radps;
  info["leader"] = leaderId(scenario);
  info["small_gain_k"] = m.small_gain_k;
  info["strongly_connected"] = m.strongly_connected;
  Json agents = Json::array();
  Json edges = Json::array();
  for (const AgentSettings& a : scenario.agents) {
    Json agent = Json::object();
    agent["id"] = a.id;
    agent["role"] = settingName(a.role);
    agent["formation_offset_m"] = vectorJson(a.formation_offset_m);
    Json waypoints = Json::array();
    for (const Vector2& w : a.waypoints_m) waypoints.push_back(vectorJson(w));
    agent["waypoints_m"] = waypoints;
    agents.push_back(agent);
    for (int j : a.in_neighbours) edges.push_back(idPair(j, a.id));  // j -> i: i receives j
  }
  info["agents"] = agents;
  info["edges"] = edges;
  Json waypoints = Json::array();
  for (const Vector2& w : scenario.mission.waypoints_m) waypoints.push_back(vectorJson(w));
  info["mission_waypoints_m"] = waypoints;
  info["corner_times_s"] = Json(m.corner_times_s);
  Json blocks = Json::array();
  for (const auto& block : m.blocks) blocks.push_back(Json(block));
  info["blocks"] = blocks;
  return info;
}

// One report row's text for a cycle check.
std::string cycleSummary(const SmallGainCycleCheck& c) {
  if (c.cycles.empty()) return "no cycle (no block of two or more)";
  std::string cycles;
  for (const SmallGainCycle& cycle : c.cycles) {
    cycles += (cycles.empty() ? "" : ", ") + cycleIds(cycle) +
              (cycle.holds ? " holds above " : " fails, r* ") + format(cycle.offset) + " (slope " +
              format(cycle.linear_product) + ")";
  }
  return (c.all_hold() ? "every cycle holds: " : "a cycle fails: ") + cycles +
         (c.truncated ? " (list truncated)" : "");
}

void gainTable(std::ostream& md, const SmallGainNetwork& network) {
  md << "| agent | j | in block | a | b |\n|---|---|---|---|---|\n";
  for (const SmallGainAgent& agent : network.agents) {
    for (const SmallGainEdge& e : agent.edges) {
      md << "| " << agent.id << " | " << e.neighbour_id << " | " << (e.same_block ? "yes" : "no")
         << " | " << format(e.gain.sqrt_coefficient) << " | " << format(e.gain.linear_coefficient)
         << " |\n";
    }
  }
}

std::string reportMarkdown(const ScenarioSettings& scenario, const RunAnalysis& analysis,
                           const ReportResult& result) {
  const RunMetrics& m = analysis.metrics;
  const SmallGainNetwork& network = analysis.small_gain;
  std::ostringstream md;
  md << "# Run report: " << scenario.name << "\n\n";
  if (!scenario.description.empty()) md << scenario.description << "\n\n";
  md << "Simulated " << format(m.sim_duration_s) << " s (" << m.steps
     << " steps of T = " << format(m.sample_time_s) << " s), " << m.agent_count
     << " agents, codec `" << m.codec << "`, collision filter `"
     << settingName(scenario.collision.filter) << "`"
     << (scenario.collision.enabled ? "" : " (collision potential disabled)") << ", delays "
     << settingName(scenario.delay.distribution) << " in [" << format(scenario.delay.min_delay_s)
     << ", " << format(scenario.delay.max_delay_s) << "] s per hop. Definitions of every number: "
     << "`common/analysis/run_metrics.h`; all of them are in `metrics.json`.\n\n";

  md << "## Summary\n\n| metric | value |\n|---|---|\n";
  const auto row = [&md](const std::string& name, const std::string& value) {
    md << "| " << name << " | " << value << " |\n";
  };
  row("minimum separation", format(m.min_separation_m) + " m (agents " +
                                std::to_string(m.min_separation_pair[0]) + "-" +
                                std::to_string(m.min_separation_pair[1]) +
                                " at t = " + format(m.min_separation_time_s) + " s)");
  row("collisions (runs of steps with a pair < R_min = " + format(m.safety_radius_m) + " m)",
      std::to_string(m.collisions) + " in " + std::to_string(m.collision_pairs) + " pairs, " +
          std::to_string(m.collision_samples) + " pair-steps");
  row("first repulsion (collision term or Phi > 0)",
      std::isfinite(m.first_repulsion_time_s)
          ? "t = " + format(m.first_repulsion_time_s) + " s, agent " +
                std::to_string(m.first_repulsion_agent) + " at " +
                format(m.separation_at_first_repulsion_m) + " m from its nearest agent"
          : "never");
  row("formation error RMS (settled, straight)",
      withUnit(m.formation_error_rms_m, "m") + " over " +
          std::to_string(m.formation_error_samples) +
          " follower-steps (t >= " + format(m.settle_time_s) + " s, excluding [t_c - " +
          format(m.corner_lead_s) + ", t_c + " + format(m.corner_settle_s) + "] s at corners)");
  row("formation error max in that window", withUnit(m.formation_error_max_m, "m"));
  row("formation error RMS in that window, slots turned by the leader's path heading",
      withUnit(m.formation_error_path_frame_rms_m, "m"));
  row("formation error RMS after settling, corners included",
      withUnit(m.formation_error_rms_after_settle_m, "m"));
  row("synchronisation time (all followers within the sync threshold)",
      withUnit(m.synchronisation_time_s, "s"));
  row("max input violation", format(m.max_input_violation_n) + " N");
  row("max yaw-rate violation", format(m.max_yaw_rate_violation_radps) + " rad/s");
  row("packets sent / relayed / delivered / dropped",
      std::to_string(m.packets_sent) + " / " + std::to_string(m.packets_relayed) + " / " +
          std::to_string(m.packets_delivered) + " / " + std::to_string(m.packets_dropped));
  std::string reasons;
  for (const auto& [reason, count] : m.drop_reasons) {
    reasons += (reasons.empty() ? "" : ", ") + reason + " " + std::to_string(count);
  }
  row("drop reasons", reasons.empty() ? "none" : reasons);
  row("delay of accepted packets (mean / p95 / max)", format(m.mean_delay_s) + " / " +
                                                          format(m.delay_p95_s) + " / " +
                                                          format(m.max_delay_s) + " s");
  row("payload floats (+ overhead) vs raw n N_p", std::to_string(m.payload_floats) + " (+" +
                                                      std::to_string(m.overhead_floats) + ") vs " +
                                                      std::to_string(m.raw_floats));
  row("compression factor (overhead included / payload only)",
      format(100.0 * m.compression_factor, "%.1f") + " % / " +
          format(100.0 * m.compression_factor_payload_only, "%.1f") + " %");
  row("wire bytes per packet (raw codec)",
      format(m.wire_bytes_mean) + " (" + std::to_string(m.raw_wire_bytes) + ")");
  row("codec position error RMS / max",
      format(m.codec_position_rms_m) + " / " + format(m.codec_max_error_m) + " m");
  row("solve time p50 / p99 / max", format(m.solve_ms_p50) + " / " + format(m.solve_ms_p99) +
                                        " / " + format(m.solve_ms_max) + " ms");
  row("solver fallbacks",
      std::to_string(m.solver_fallbacks) + " of " + std::to_string(m.agent_steps) + " agent-steps");
  row("solves repeated with MUMPS after the LDL^T failed", std::to_string(m.solver_retries));
  row("terminal-set slack max (agent-steps > 0)",
      format(m.plan_slack_max) + " (" + std::to_string(m.plan_slack_steps) + ")");
  row("separation slack max (agent-steps > 0)",
      format(m.separation_slack_max_m) + " m (" + std::to_string(m.separation_slack_steps) + ")");
  row("Theorem 3's filter weight-ratio condition met (Corollary 1)",
      std::to_string(m.filter_bound_met_steps) + " of " + std::to_string(m.agent_steps) +
          " agent-steps; at the others collision.min_weight_ratio = " +
          format(scenario.collision.min_weight_ratio) +
          " was used (README, errata: Corollary 1's bound)");
  std::string statuses;
  for (const auto& [status, count] : m.solver_status_counts) {
    statuses += (statuses.empty() ? "" : ", ") + status + " " + std::to_string(count);
  }
  row("solver status", statuses);
  row("CPU seconds per simulated second", format(m.cpu_s_per_sim_s));
  // The three checks of the small-gain condition, each named for what it is
  // (docs/design/theory.md).
  row("small gain, cycle condition with Remark 1's gains (k = " + format(m.small_gain_k) +
          "), on (r*, max V = " + format(m.small_gain_cycles.upper) + "]",
      cycleSummary(m.small_gain_cycles));
  row("small gain, cycle condition with the gains in the correct orientation (k = " +
          format(analysis.small_gain_corrected.k) + ")",
      cycleSummary(m.small_gain_cycles_corrected));
  row("small gain pointwise, eq. SGC_expanded within blocks (Lemma 2, agent-steps)",
      format(100.0 * m.small_gain_pointwise_lemma2_fraction, "%.1f") +
          " % (k = " + format(m.small_gain_k) + ")");
  row("small gain pointwise over all in-neighbours (eq. SGC_expanded)",
      format(100.0 * m.small_gain_pointwise_all_fraction, "%.1f") + " %");
  row("the same with w_max^i(t) the current largest neighbour error (Lemma 2 / all neighbours)",
      format(100.0 * m.small_gain_pointwise_local_lemma2_fraction, "%.1f") + " % / " +
          format(100.0 * m.small_gain_pointwise_local_all_fraction, "%.1f") + " %");
  row("small gain pointwise: steps at which every block holds",
      format(100.0 * m.small_gain_pointwise_network_fraction, "%.1f") + " %");
  row("small gain pointwise above the offset V_i > c_i (Lemma 2 / all neighbours)",
      format(100.0 * m.small_gain_pointwise_above_offset_lemma2_fraction, "%.1f") + " % / " +
          format(100.0 * m.small_gain_pointwise_above_offset_all_fraction, "%.1f") + " % of " +
          std::to_string(m.small_gain_above_offset_steps) + " agent-steps");
  const auto decrease = [&](const SmallGainDecreaseTest& test) {
    const auto part = [](int count, double share, const char* where) {
      return count == 0 ? std::string("no eligible agent-step ") + where
                        : format(100.0 * share, "%.1f") + " % of " + std::to_string(count) +
                              " agent-steps " + where;
    };
    return part(test.steps, test.fraction, "away from corners") + "; " +
           part(test.corner_steps, test.corner_fraction, "near corners (reference jumps)");
  };
  row("decrease test along the trajectory: V_i fell at the next step where V_i > c_i and "
      "V_i > max_j gamma_ij(V_j) (Remark 1's gains)",
      decrease(m.small_gain_decrease));
  row("the same decrease test with the corrected gains", decrease(m.small_gain_corrected_decrease));

  md << "\n## Per agent\n\n| agent | role | block | formation RMS m | min sep m (with) | "
        "solve p50/p99 ms | fallbacks | CPU s | codec RMS m | first repulsion s (sep m) | "
        "w_max | pointwise small gain % (all nbrs %) | offset c_i | above c_i: steps, holds % |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const AgentMetrics& a : m.agents) {
    md << "| " << a.id << " | " << a.role << " | " << a.block << " | "
       << format(a.formation_error_rms_m) << " | " << format(a.min_separation_m) << " ("
       << a.nearest_agent << ") | " << format(a.solve_ms_p50) << " / " << format(a.solve_ms_p99)
       << " | " << a.solver_fallbacks << " | " << format(a.cpu_s) << " | "
       << format(a.codec_position_rms_m) << " | " << format(a.first_repulsion_time_s) << " ("
       << format(a.separation_at_first_repulsion_m) << ") | " << format(a.neighbour_bound_w_max)
       << " | " << format(100.0 * a.small_gain_pointwise_lemma2_fraction, "%.1f") << " ("
       << format(100.0 * a.small_gain_pointwise_all_fraction, "%.1f") << ") | "
       << format(a.small_gain_offset) << " | " << a.small_gain_above_offset_steps << ", "
       << format(100.0 * a.small_gain_pointwise_above_offset_lemma2_fraction, "%.1f") << " |\n";
  }

  md << "\n## Small-gain condition\n\nTheorem 4 (T:SGC) of the paper, checked three ways "
        "(docs/design/theory.md): pointwise (eq. SGC_expanded at each step's costs), as the "
        "cycle condition of the theorem it quotes, and by a decrease test along the trajectory. "
        "Gains gamma_ij(r) = a sqrt(r) + b r for each in-neighbour j.\n\n"
     << "Blocks (Lemma 2, in order; information flows from later blocks to earlier ones): ";
  for (std::size_t b = 0; b < network.blocks.size(); ++b) {
    md << (b > 0 ? ", " : "") << "{";
    for (std::size_t k = 0; k < network.blocks[b].size(); ++k) {
      md << (k > 0 ? ", " : "") << network.blocks[b][k];
    }
    md << "}";
  }
  md << (network.strongly_connected ? " (strongly connected)" : " (not strongly connected)")
     << ".\n\nRemark 1's gains, k = " << format(network.k) << ":\n\n";
  gainTable(md, network);
  md << "\nGains in the correct orientation, decrease margin k = "
     << format(analysis.small_gain_corrected.k) << " (the smallest they get):\n\n";
  gainTable(md, analysis.small_gain_corrected);
  md << "\nThe offset c_i is ours: the value of V below which the pointwise condition cannot hold "
        "even with V_j = V_i (a fixed point of the gains), not Theorem 1's c, a radius in state "
        "space.\n";

  md << "\n## Figures\n\n";
  if (!result.plots_made) {
    md << "No figures: " << result.plot_note << "\n";
  } else {
    const std::vector<std::pair<std::string, std::string>> captions = {
        {"fig1_trajectories.png",
         "Fig. 1: trajectories (markers every 5 s), the leader's waypoints, topology inset"},
        {"fig2_states.png", "Fig. 2: synchronisation of the states"},
        {"fig3_small_gain.png", "Fig. 3: small-gain condition per agent (pointwise)"},
        {"fig3_small_gain_cycles.png",
         "Fig. 3, cycles: each cycle's composed gain against the identity, both gain sets"},
        {"separation.png", "separation and formation error over time"},
        {"delays.png", "delays of accepted packets"},
        {"codec_error.png", "codec position error over time"},
        {"solve_times.png", "solve times"},
        {"replay.gif",
         "replay (discs of R_min / 2 overlap when a pair is inside R_min; red: such "
         "pairs; faint: own plans; dotted: neighbours' plans as received; grey: packets "
         "delivered)"}};
    for (const auto& [file, caption] : captions) {
      bool made = false;
      for (const std::string& f : result.figures) made = made || f == file;
      if (made) md << "### " << caption << "\n\n![" << caption << "](figures/" << file << ")\n\n";
    }
  }
  return md.str();
}

}  // namespace

namespace {

Json cyclesJson(const SmallGainCycleCheck& check, const SmallGainNetwork& network,
                const char* description) {
  Json cycles = Json::object();
  cycles["check"] = description;
  cycles["gains"] = toString(network.gains);
  cycles["k"] = network.k;
  cycles["upper"] = check.upper;
  cycles["all_hold"] = check.all_hold();
  cycles["truncated"] = check.truncated;
  cycles["cycles"] = Json::array();
  for (const SmallGainCycle& c : check.cycles) {
    cycles["cycles"].push_back({{"agents", c.agents},
                                {"holds", c.holds},
                                {"offset", c.offset},
                                {"linear_product", c.linear_product}});
  }
  return cycles;
}

// PREFIX_steps, PREFIX_fraction, PREFIX_corner_steps, PREFIX_corner_fraction.
void putDecreaseTest(Json* j, const std::string& prefix, const SmallGainDecreaseTest& test) {
  (*j)[prefix + "_steps"] = test.steps;
  (*j)[prefix + "_fraction"] = test.fraction;
  (*j)[prefix + "_corner_steps"] = test.corner_steps;
  (*j)[prefix + "_corner_fraction"] = test.corner_fraction;
}

Json edgesJson(const SmallGainNetwork& network) {
  Json gains = Json::array();
  for (const SmallGainAgent& agent : network.agents) {
    for (const SmallGainEdge& e : agent.edges) {
      Json edge = Json::object();
      edge["agent"] = agent.id;
      edge["neighbour"] = e.neighbour_id;
      edge["same_block"] = e.same_block;
      edge["sqrt_coefficient"] = e.gain.sqrt_coefficient;
      edge["linear_coefficient"] = e.gain.linear_coefficient;
      gains.push_back(edge);
    }
  }
  return gains;
}

}  // namespace

Json realTimeTimingJson(const RealTimeTiming& timing) {
  Json j = Json::object();
  j["after_s"] = timing.after_s;
  j["agent_steps"] = timing.agent_steps;
  j["overruns"] = timing.overruns;
  j["overrun_rate"] = timing.overrun_rate;
  j["deadline_misses"] = timing.deadline_misses;
  j["deadline_miss_rate"] = timing.deadline_miss_rate;
  j["skipped_steps"] = timing.skipped_steps;
  j["mean_command_delay_ms"] = timing.mean_command_delay_ms;
  j["max_command_delay_ms"] = timing.max_command_delay_ms;
  j["mean_predicted_ms"] = timing.mean_predicted_ms;
  j["cpu_agents"] = timing.cpu_agents;
  j["cpu_s_per_sim_s_per_agent"] = timing.cpu_s_per_sim_s_per_agent;
  j["definition"] =
      "real-time agent-steps (daemon.csv) from t = after_s: overrun = longer than T, deadline "
      "miss = ended after its tick + T, skipped = late steps skipped just before them; CPU = "
      "the agent processes' CPU (all threads, process_cpu_s) between each agent's first and "
      "last record from after_s, over the simulated time between them, summed over the "
      "cpu_agents agents with such records (not those restarted in the window)";
  return j;
}

Json metricsToJson(const RunAnalysis& analysis) {
  const RunMetrics& m = analysis.metrics;
  Json j = Json::object();
  j["scenario"] = m.scenario;
  j["sim_duration_s"] = m.sim_duration_s;
  j["sample_time_s"] = m.sample_time_s;
  j["steps"] = m.steps;
  j["agent_count"] = m.agent_count;
  j["safety_radius_m"] = m.safety_radius_m;
  j["min_separation_m"] = m.min_separation_m;
  j["min_separation_pair"] = idPair(m.min_separation_pair[0], m.min_separation_pair[1]);
  j["min_separation_time_s"] = m.min_separation_time_s;
  j["collisions"] = m.collisions;
  j["collisions_definition"] =
      "maximal runs of consecutive steps during which one pair's separation is < "
      "safety_radius_m, summed over pairs";
  j["collision_pairs"] = m.collision_pairs;
  j["collision_samples"] = m.collision_samples;
  Json events = Json::array();
  for (const CollisionEvent& e : m.collision_events) {
    Json event = Json::object();
    event["pair"] = idPair(e.agent_a, e.agent_b);
    event["start_s"] = e.start_s;
    event["end_s"] = e.end_s;
    event["min_separation_m"] = e.min_separation_m;
    events.push_back(event);
  }
  j["collision_events"] = events;
  j["max_input_violation_n"] = m.max_input_violation_n;
  j["max_yaw_rate_violation_radps"] = m.max_yaw_rate_violation_radps;
  j["input_violation_samples"] = m.input_violation_samples;
  j["yaw_rate_violation_samples"] = m.yaw_rate_violation_samples;
  j["formation_error_rms_m"] = m.formation_error_rms_m;
  j["formation_error_max_m"] = m.formation_error_max_m;
  j["formation_error_samples"] = m.formation_error_samples;
  j["formation_error_rms_after_settle_m"] = m.formation_error_rms_after_settle_m;
  j["formation_error_path_frame_rms_m"] = m.formation_error_path_frame_rms_m;
  Json window = Json::object();
  window["settle_time_s"] = m.settle_time_s;
  window["corner_lead_s"] = m.corner_lead_s;
  window["corner_settle_s"] = m.corner_settle_s;
  window["corner_times_s"] = Json(m.corner_times_s);
  window["definition"] =
      "followers' position error against the formation goal from the leader's true "
      "state; steps with t >= settle_time_s outside [t_c - corner_lead_s, t_c + "
      "corner_settle_s] for every corner time t_c of the mission path";
  j["formation_error_window"] = window;
  j["synchronisation_time_s"] = m.synchronisation_time_s;
  j["packets_sent"] = m.packets_sent;
  j["packets_relayed"] = m.packets_relayed;
  j["packets_delivered"] = m.packets_delivered;
  j["packets_dropped"] = m.packets_dropped;
  j["drop_reasons"] = countsObject(m.drop_reasons);
  j["mean_delay_s"] = m.mean_delay_s;
  j["max_delay_s"] = m.max_delay_s;
  j["delay_p50_s"] = m.delay_p50_s;
  j["delay_p95_s"] = m.delay_p95_s;
  Json by_hop = Json::object();
  for (const auto& [hop, delay] : m.mean_delay_by_hop_s) by_hop[std::to_string(hop)] = delay;
  j["mean_delay_by_hop_s"] = by_hop;
  j["codec"] = m.codec;
  j["payload_floats"] = m.payload_floats;
  j["overhead_floats"] = m.overhead_floats;
  j["raw_floats"] = m.raw_floats;
  j["compression_factor"] = m.compression_factor;
  j["compression_factor_payload_only"] = m.compression_factor_payload_only;
  j["wire_bytes_mean"] = m.wire_bytes_mean;
  j["raw_wire_bytes"] = m.raw_wire_bytes;
  j["codec_position_rms_m"] = m.codec_position_rms_m;
  j["codec_max_error_m"] = m.codec_max_error_m;
  j["codec_fit_ms_p50"] = m.codec_fit_ms_p50;
  j["solve_ms_p50"] = m.solve_ms_p50;
  j["solve_ms_p99"] = m.solve_ms_p99;
  j["solve_ms_max"] = m.solve_ms_max;
  j["iterations_mean"] = m.iterations_mean;
  j["solver_fallbacks"] = m.solver_fallbacks;
  j["solver_retries"] = m.solver_retries;
  j["plan_slack_max"] = m.plan_slack_max;
  j["plan_slack_steps"] = m.plan_slack_steps;
  j["filter_bound_met_steps"] = m.filter_bound_met_steps;
  j["agent_steps"] = m.agent_steps;
  j["separation_slack_max_m"] = m.separation_slack_max_m;
  j["separation_slack_steps"] = m.separation_slack_steps;
  j["solver_status_counts"] = countsObject(m.solver_status_counts);
  j["fallback_reason_counts"] = countsObject(m.fallback_reason_counts);
  j["fallback_plan_counts"] = countsObject(m.fallback_plan_counts);
  j["cpu_s_per_sim_s"] = m.cpu_s_per_sim_s;
  j["first_repulsion_time_s"] = m.first_repulsion_time_s;
  j["separation_at_first_repulsion_m"] = m.separation_at_first_repulsion_m;
  j["first_repulsion_agent"] = m.first_repulsion_agent;
  j["collision_term_steps"] = m.collision_term_steps;
  j["small_gain_k"] = m.small_gain_k;
  j["small_gain_pointwise_lemma2_fraction"] = m.small_gain_pointwise_lemma2_fraction;
  j["small_gain_pointwise_all_fraction"] = m.small_gain_pointwise_all_fraction;
  j["small_gain_pointwise_network_fraction"] = m.small_gain_pointwise_network_fraction;
  j["small_gain_pointwise_local_lemma2_fraction"] = m.small_gain_pointwise_local_lemma2_fraction;
  j["small_gain_pointwise_local_all_fraction"] = m.small_gain_pointwise_local_all_fraction;
  j["small_gain_above_offset_steps"] = m.small_gain_above_offset_steps;
  j["small_gain_pointwise_above_offset_lemma2_fraction"] =
      m.small_gain_pointwise_above_offset_lemma2_fraction;
  j["small_gain_pointwise_above_offset_all_fraction"] =
      m.small_gain_pointwise_above_offset_all_fraction;
  putDecreaseTest(&j, "small_gain_decrease", m.small_gain_decrease);
  putDecreaseTest(&j, "small_gain_corrected_decrease", m.small_gain_corrected_decrease);
  j["strongly_connected"] = m.strongly_connected;
  j["small_gain_cycles"] =
      cyclesJson(m.small_gain_cycles, analysis.small_gain,
                 "cycle condition (max aggregator) with the Remark 1 gains: every simple cycle's "
                 "composed gain below the identity on (offset, upper]");
  j["small_gain_cycles_corrected"] =
      cyclesJson(m.small_gain_cycles_corrected, analysis.small_gain_corrected,
                 "the same cycle condition with the gains in the correct orientation "
                 "(docs/design/theory.md) at decrease margin k");
  Json blocks = Json::array();
  for (const auto& block : m.blocks) blocks.push_back(Json(block));
  j["blocks"] = blocks;
  j["small_gain_edges"] = edgesJson(analysis.small_gain);
  j["small_gain_edges_corrected"] = edgesJson(analysis.small_gain_corrected);
  Json agents = Json::array();
  for (const AgentMetrics& a : m.agents) {
    Json agent = Json::object();
    agent["id"] = a.id;
    agent["role"] = a.role;
    agent["block"] = a.block;
    agent["formation_error_rms_m"] = a.formation_error_rms_m;
    agent["formation_error_max_m"] = a.formation_error_max_m;
    agent["min_separation_m"] = a.min_separation_m;
    agent["nearest_agent"] = a.nearest_agent;
    agent["solve_ms_p50"] = a.solve_ms_p50;
    agent["solve_ms_p99"] = a.solve_ms_p99;
    agent["solver_fallbacks"] = a.solver_fallbacks;
    agent["cpu_s"] = a.cpu_s;
    agent["codec_position_rms_m"] = a.codec_position_rms_m;
    agent["collision_term_steps"] = a.collision_term_steps;
    agent["first_repulsion_time_s"] = a.first_repulsion_time_s;
    agent["separation_at_first_repulsion_m"] = a.separation_at_first_repulsion_m;
    agent["packets_accepted"] = a.packets_accepted;
    agent["packets_dropped"] = a.packets_dropped;
    agent["mean_delay_s"] = a.mean_delay_s;
    agent["neighbour_bound_w_max"] = a.neighbour_bound_w_max;
    agent["lambda_s_max"] = a.lambda_s_max;
    agent["small_gain_pointwise_lemma2_fraction"] = a.small_gain_pointwise_lemma2_fraction;
    agent["small_gain_pointwise_all_fraction"] = a.small_gain_pointwise_all_fraction;
    agent["small_gain_offset"] = a.small_gain_offset;
    agent["small_gain_above_offset_steps"] = a.small_gain_above_offset_steps;
    agent["small_gain_pointwise_above_offset_lemma2_fraction"] =
        a.small_gain_pointwise_above_offset_lemma2_fraction;
    agents.push_back(agent);
  }
  j["agents"] = agents;
  return j;
}

std::string findPlotScript(const std::string& executable_path) {
  std::vector<fs::path> candidates;
  const std::string configured = DNMPC_SOURCE_DIR;
  if (!configured.empty()) candidates.push_back(fs::path(configured) / "tools/report/plot_run.py");
  if (!executable_path.empty()) {
    std::error_code error;
    const fs::path exe = fs::weakly_canonical(fs::path(executable_path), error);
    if (!error) {
      candidates.push_back(exe.parent_path() / "../../tools/report/plot_run.py");
      candidates.push_back(exe.parent_path() / "../share/dnmpc/plot_run.py");
    }
  }
  if (const char* env = std::getenv("DNMPC_SOURCE_DIR")) {
    candidates.push_back(fs::path(env) / "tools/report/plot_run.py");
  }
  for (const fs::path& candidate : candidates) {
    std::error_code error;
    if (fs::is_regular_file(candidate, error)) return fs::weakly_canonical(candidate).string();
  }
  return "";
}

// Runs the plotting script to its end like runToCompletion, and shows its progress on `log`
// while it draws: how many figure files are written so far, when one was written and at least
// every 9 s (the replay animation is one file that takes most of the time).
int runPlotScript(const std::vector<std::string>& argv, const std::string& figures_dir,
                  std::ostream& log, std::string* output) {
  const std::string path = (fs::temp_directory_path() /
                            ("dnmpc_report_plot_" + std::to_string(::getpid()) + ".log"))
                               .string();
  const auto start = std::chrono::steady_clock::now();
  int code = -1;
  {
    ChildProcess child(ChildSpec{"plot_run.py", argv, path, false, {}});
    std::size_t shown = 0;
    int quiet_rounds = 0;
    while (!child.waitFor(std::chrono::seconds(3))) {
      std::error_code error;
      std::size_t written = 0;
      for (fs::directory_iterator it(figures_dir, error), end; !error && it != end;
           it.increment(error)) {
        ++written;
      }
      if (written != shown || ++quiet_rounds == 3) {
        shown = written;
        quiet_rounds = 0;
        const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(
                                 std::chrono::steady_clock::now() - start)
                                 .count();
        log << "dnmpc-report: drawing: " << written << " figure files written after " << seconds
            << " s" << std::endl;
      }
    }
    code = child.exitCode().value_or(-1);
  }
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  output->append(text.str());
  std::error_code ignored;
  fs::remove(path, ignored);
  return code;
}

bool pythonHasMatplotlib(const std::string& python) {
  std::string output;
  return runToCompletion({python, "-c", "import matplotlib, numpy"}, &output) == 0;
}

LoadedRun loadRun(const std::string& dir, const std::string& scenario_file) {
  std::error_code error;
  if (!fs::is_directory(dir, error)) {
    throw RunDataError(dir + ": not a directory; expected a run directory (dnmpc-launch --out)");
  }
  const std::string scenario_path = scenario_file.empty() ? dir + "/scenario.yaml" : scenario_file;
  if (!fs::is_regular_file(scenario_path, error)) {
    throw RunDataError(scenario_path + ": missing; expected a run directory (dnmpc-launch --out)");
  }
  LoadedRun loaded;
  loaded.scenario = loadScenarioFile(scenario_path);
  validateScenario(loaded.scenario);
  loaded.data = readRunDirectory(dir);
  if (loaded.data.steps.empty()) {
    throw RunDataError(dir + "/trajectories.csv: no steps; expected at least one row");
  }
  return loaded;
}

ReportResult writeReport(const ReportOptions& options, std::ostream& log) {
  const std::string dir = options.run_directory;
  std::error_code error;
  const LoadedRun loaded = loadRun(dir, options.scenario_path);
  const ScenarioSettings& scenario = loaded.scenario;
  const RunData& run = loaded.data;

  ReportResult result;
  result.analysis = analyseRun(scenario, run, options.metrics);
  const RunMetrics& m = result.analysis.metrics;
  Json metrics = metricsToJson(result.analysis);
  // Multi-process real-time runs: their timing from t = 5 s (daemon.csv).
  // A daemon.csv that cannot be read costs this block only, said on the log.
  if (fs::is_regular_file(dir + "/daemon.csv", error)) {
    try {
      const RealTimeTiming timing = realTimeTiming(readDaemonFile(dir), kRealTimeSettledAfterS);
      if (timing.agent_steps > 0) metrics["real_time_after_5s"] = realTimeTimingJson(timing);
    } catch (const RunDataError& e) {
      log << "dnmpc-report: no real-time timing in metrics.json: " << e.what() << "\n";
    }
  }
  writeText(dir + "/metrics.json", metrics.dump(2));
  fs::create_directories(dir + "/report_data", error);
  if (error)
    throw std::runtime_error("cannot create '" + dir + "/report_data': " + error.message());
  writeSeriesCsv(dir + "/report_data/series.csv", result.analysis.series);
  writeCycleCurvesCsv(dir + "/report_data/small_gain_cycles.csv", result.analysis);
  writeText(dir + "/report_data/plot_info.json", plotInfo(scenario, m).dump(2));
  log << "dnmpc-report: wrote " << dir << "/metrics.json\n";

  if (!options.plots) {
    result.plot_note = "figures were not requested (--no-plots).";
  } else {
    const std::string script =
        options.plot_script.empty() ? findPlotScript(options.executable_path) : options.plot_script;
    if (script.empty() || !fs::is_regular_file(script, error)) {
      result.plot_note =
          "the plotting script tools/report/plot_run.py was not found (give "
          "--plot-script).";
    } else if (!pythonHasMatplotlib(options.python)) {
      result.plot_note = options.python +
                         " cannot import matplotlib and numpy (Debian: apt-get install "
                         "python3-matplotlib); metrics.json is complete without them.";
    } else {
      std::string output;
      std::vector<std::string> argv{options.python, script, dir};
      if (!options.replay) argv.push_back("--no-replay");
      log << "dnmpc-report: drawing the figures" << (options.replay ? " and the replay" : "")
          << " with " << options.python << std::endl;
      const int status = runPlotScript(argv, dir + "/figures", log, &output);
      if (status != 0) {
        result.plot_note =
            "the plotting script failed (exit " + std::to_string(status) + "): " + output;
        result.exit_code = 1;
      } else {
        result.plots_made = true;
        for (const auto& entry : fs::directory_iterator(dir + "/figures")) {
          const auto extension = entry.path().extension();
          if (extension == ".png" || extension == ".gif" || extension == ".mp4") {
            result.figures.push_back(entry.path().filename().string());
          }
        }
      }
      if (!output.empty()) log << output;
    }
    if (!result.plots_made)
      log << "dnmpc-report: warning: no figures: " << result.plot_note << "\n";
  }
  writeText(dir + "/report.md", reportMarkdown(scenario, result.analysis, result));
  log << "dnmpc-report: wrote " << dir << "/report.md";
  if (result.plots_made)
    log << " and " << result.figures.size() << " figures in " << dir << "/figures";
  log << "\n";
  return result;
}

}  // namespace dnmpc::report
