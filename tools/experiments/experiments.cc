#include "tools/experiments/experiments.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>

#include "common/codec/codec.h"
#include "common/settings/scenario_yaml.h"
#include "tools/bench/recorded_plans.h"

namespace dnmpc::experiments {
namespace {

std::string pairName(const RunMetrics& m) {
  return std::to_string(m.min_separation_pair[0]) + "-" + std::to_string(m.min_separation_pair[1]);
}

// Agents per step with a collision term active (or Phi > 0), by step time.
std::map<std::int64_t, int> repellingAgents(const RunData& data) {
  std::map<std::int64_t, int> count;
  for (const AgentStepReport& r : data.steps) {
    count[r.stamp_ns] += (r.collision_terms > 0 || r.potential > 0.0) ? 1 : 0;
  }
  return count;
}

std::int64_t bytesOnTheWire(const RunData& data) {
  std::int64_t bytes = 0;
  for (const PacketEvent& e : data.packets) {
    if (e.kind == PacketEventKind::kSent || e.kind == PacketEventKind::kRelayed) {
      bytes += e.wire_bytes;
    }
  }
  return bytes;
}

CodecSettings codecWithSize(const CodecSettings& base, CodecKind kind, int size) {
  CodecSettings codec = base;
  codec.kind = kind;
  if (kind == CodecKind::kNeuralNetwork && size > 0) codec.nn_hidden_neurons = size;
  if (kind == CodecKind::kChebyshev && size > 0) codec.chebyshev_coefficients = size;
  return codec;
}

std::string codecLabel(const CodecSettings& codec) {
  if (codec.kind == CodecKind::kNeuralNetwork) {
    return "nn H=" + std::to_string(codec.nn_hidden_neurons);
  }
  if (codec.kind == CodecKind::kChebyshev) {
    return "chebyshev K=" + std::to_string(codec.chebyshev_coefficients);
  }
  return settingName(codec.kind);
}

// When repulsion shows in the motion: the first step, from the first step with a collision term
// on, at which an agent that has had one is more than threshold_m from its own goal position.
struct Evasion {
  double time_s = NAN;
  double separation_m = NAN;  // that agent's distance to its nearest agent then
};

Evasion firstEvasion(const RunOutcome& run, double threshold_m) {
  const RunSeries& s = run.analysis.series;
  std::map<std::int64_t, std::vector<int>> repelling_ids;
  for (const AgentStepReport& r : run.data.steps) {
    if (r.collision_terms > 0 || r.potential > 0.0) repelling_ids[r.stamp_ns].push_back(r.agent_id);
  }
  std::vector<bool> has_repelled(s.agent_ids.size(), false);
  Evasion evasion;
  for (std::size_t t = 0; t < s.times_s.size(); ++t) {
    const auto stamp = static_cast<std::int64_t>(std::llround(s.times_s[t] * 1e9));
    const auto found = repelling_ids.find(stamp);
    if (found != repelling_ids.end()) {
      for (int id : found->second) {
        const auto index = std::find(s.agent_ids.begin(), s.agent_ids.end(), id);
        has_repelled[static_cast<std::size_t>(index - s.agent_ids.begin())] = true;
      }
    }
    for (std::size_t a = 0; a < s.agent_ids.size(); ++a) {
      const auto row = static_cast<Eigen::Index>(t);
      const auto col = static_cast<Eigen::Index>(a);
      if (has_repelled[a] && s.goal_position_error_m(row, col) > threshold_m) {
        evasion.time_s = s.times_s[t];
        evasion.separation_m = s.nearest_separation_m(row, col);
        return evasion;
      }
    }
  }
  return evasion;
}

double maxPotential(const RunData& data) {
  double phi = 0.0;
  for (const AgentStepReport& r : data.steps) phi = std::max(phi, r.potential);
  return phi;
}

}  // namespace

// --- filters -------------------------------------------------------------------------------

int runFiltersExperiment(const ExperimentContext& context, const FiltersOptions& options) {
  Table table;
  table.title =
      "Collision filters: spatial (Corollary 1) vs simple average vs time-based forgetting";
  table.columns = {"scenario",
                   "filter",
                   "duration_s",
                   "min_separation_m",
                   "pair",
                   "at_s",
                   "collisions",
                   "first_repulsion_s",
                   "separation_at_repulsion_m",
                   "evasion_s",
                   "separation_at_evasion_m",
                   "phi_max",
                   "repelling_agent_steps",
                   "formation_error_rms_m",
                   "fallbacks",
                   "wall_s"};
  std::ofstream series(context.out_directory + "/filters_series.csv", std::ios::trunc);
  series << "scenario,filter,t_s,min_separation_m,repelling_agents\n";
  const std::vector<std::pair<std::string, double>> scenarios = {
      {options.crossing_scenario, options.crossing_duration_s},
      {options.paper_scenario, options.paper_duration_s}};
  for (const auto& [path, duration_s] : scenarios) {
    const ScenarioSettings base = loadScenarioFile(scenarioPath(context, path));
    for (const std::optional<FilterKind>& kind : options.filters) {
      ScenarioSettings scenario = base;
      const std::string filter = kind ? settingName(*kind) : "off";
      if (kind) {
        scenario.collision.filter = *kind;
      } else {
        scenario.collision.enabled = false;
      }
      scenario.name = base.name + "_" + filter;
      progressLine(context, "filters: " + base.name + " with filter " + filter);
      const RunOutcome run =
          runAndAnalyse(context, scenario, "filters_" + scenario.name, duration_s);
      const RunMetrics& m = run.analysis.metrics;
      const Evasion evasion = firstEvasion(run, options.evasion_threshold_m);
      table.rows.push_back(
          {base.name, filter, cell(m.sim_duration_s), cell(m.min_separation_m), pairName(m),
           cell(m.min_separation_time_s), cell(static_cast<long long>(m.collisions)),
           cell(m.first_repulsion_time_s), cell(m.separation_at_first_repulsion_m),
           cell(evasion.time_s), cell(evasion.separation_m), cell(maxPotential(run.data)),
           cell(static_cast<long long>(m.collision_term_steps)), cell(m.formation_error_rms_m),
           cell(static_cast<long long>(m.solver_fallbacks)), cell(run.wall_time_s, 3)});
      const std::map<std::int64_t, int> repelling = repellingAgents(run.data);
      const RunSeries& s = run.analysis.series;
      for (std::size_t t = 0; t < s.times_s.size(); ++t) {
        const auto stamp = static_cast<std::int64_t>(std::llround(s.times_s[t] * 1e9));
        const auto found = repelling.find(stamp);
        series << base.name << ',' << filter << ',' << cell(s.times_s[t], 6) << ','
               << cell(s.min_separation_m(static_cast<Eigen::Index>(t)), 6) << ','
               << (found != repelling.end() ? found->second : 0) << '\n';
      }
    }
  }
  table.notes =
      "min_separation_m: closest approach of any pair (true positions, every step); collisions: "
      "runs of consecutive steps with a pair below R_min; first_repulsion_s: first step at which "
      "any agent's accepted plan has a collision term (an indicator 1(R_min - d_k > 0) is on) "
      "or Phi > 0, separation_at_repulsion_m: that agent's distance to its nearest agent then "
      "(the indicator does not depend on the filter, so these agree across filters); "
      "evasion_s: from then on, the first step at which an agent that has had a collision term "
      "is more than " +
      cell(options.evasion_threshold_m) +
      " m from its own goal position (its "
      "reference, or its formation goal, which also moves at corners), separation_at_evasion_m: "
      "its distance to its nearest agent then; phi_max: largest Phi of an accepted plan; "
      "repelling_agent_steps: agent-steps with a collision term; off: collision.enabled = false. "
      "Formation error: metrics window of run_metrics.h.";
  writeTable(context, "filters", table);
  plotExperiment(context, "filters");
  return 0;
}

// --- codecs --------------------------------------------------------------------------------

int runCodecsExperiment(const ExperimentContext& context, const CodecsOptions& options) {
  const ScenarioSettings base = loadScenarioFile(scenarioPath(context, options.scenario));
  std::string plans_directory = options.plans_directory;
  if (plans_directory.empty()) {
    progressLine(context, "codecs: recording every plan of " + base.name);
    plans_directory =
        runAndAnalyse(context, base, "codecs_recording", options.record_duration_s, 1).directory;
  }
  const std::vector<bench::PlanSequence> sequences =
      bench::readRecordedPlansFromRun(plans_directory, base.horizon.sample_time_s);
  int horizon_steps = base.horizon.prediction_steps;
  if (!sequences.empty() && !sequences.front().plans.empty()) {
    horizon_steps = static_cast<int>(sequences.front().plans.front().states.cols()) - 1;
  }

  std::vector<CodecSettings> configs;
  for (double h : options.nn_hidden) {
    configs.push_back(codecWithSize(base.codec, CodecKind::kNeuralNetwork, static_cast<int>(h)));
  }
  for (double k : options.chebyshev_coefficients) {
    configs.push_back(codecWithSize(base.codec, CodecKind::kChebyshev, static_cast<int>(k)));
  }
  configs.push_back(codecWithSize(base.codec, CodecKind::kRaw, 0));

  Table rd;
  rd.title = "Rate-distortion on recorded closed-loop plans (" + base.name + ")";
  rd.columns = {"codec",           "size",           "payload_floats",
                "overhead_floats", "floats",         "compression_factor",
                "wire_bytes",      "position_rms_m", "plan_max_error_p95_m",
                "max_error_m",     "fit_ms_p50",     "plans"};
  for (const CodecSettings& codec : configs) {
    progressLine(context, "codecs: re-encoding with " + codecLabel(codec));
    double squares = 0.0;
    int plans = 0, payload = 0, overhead = 0, wire = 0;
    std::vector<double> plan_max, fit_ms;
    for (const bench::PlanSequence& sequence : sequences) {
      // One encoder per agent, plans in order: its warm start works as in the closed loop.
      const std::unique_ptr<TrajectoryEncoder> encoder = makeEncoder(codec);
      const std::size_t count = std::min<std::size_t>(
          sequence.plans.size(), static_cast<std::size_t>(options.max_plans_per_agent));
      for (std::size_t k = 0; k < count; ++k) {
        EncodeStats stats;
        const EncodedTrajectory encoded = encoder->encode(sequence.plans[k], &stats);
        squares += stats.position_rms_m * stats.position_rms_m;
        plan_max.push_back(stats.max_position_error_m);
        fit_ms.push_back(stats.fit_time_s * 1e3);
        payload = stats.payload_floats;
        overhead = stats.overhead_floats;
        wire = wireBytes(encoded);
        ++plans;
      }
    }
    const std::string size =
        codec.kind == CodecKind::kNeuralNetwork ? std::to_string(codec.nn_hidden_neurons)
        : codec.kind == CodecKind::kChebyshev   ? std::to_string(codec.chebyshev_coefficients)
                                                : "-";
    rd.rows.push_back(
        {settingName(codec.kind), size, cell(static_cast<long long>(payload)),
         cell(static_cast<long long>(overhead)), cell(static_cast<long long>(payload + overhead)),
         cell(compressionFactor(payload, overhead, horizon_steps), 3),
         cell(static_cast<long long>(wire)), cell(plans > 0 ? std::sqrt(squares / plans) : NAN),
         cell(quantile(plan_max, 0.95)),
         cell(plan_max.empty() ? NAN : *std::max_element(plan_max.begin(), plan_max.end())),
         cell(quantile(fit_ms, 0.5), 3), cell(static_cast<long long>(plans))});
  }
  rd.notes = "Plans: " + plans_directory + "/plans.csv, up to " +
             std::to_string(options.max_plans_per_agent) +
             " consecutive plans per agent, each codec warm-started along the sequence as in the "
             "closed loop. Errors at the plan's samples (decoded float32 packet); size: H hidden "
             "neurons (nn) or K coefficients per state (chebyshev). compression_factor: the "
             "paper's 1 - (payload + overhead) / (n N_p).";
  writeTable(context, "codecs_rd", rd);

  Table loop;
  loop.title = "Closed-loop effect of the codec (" + base.name + ")";
  loop.columns = {"codec",
                  "floats",
                  "wire_bytes_mean",
                  "codec_position_rms_m",
                  "formation_error_rms_m",
                  "formation_error_rms_after_settle_m",
                  "min_separation_m",
                  "collisions",
                  "fallbacks",
                  "cpu_s_per_sim_s",
                  "duration_s"};
  for (const CodecKind kind : options.closed_loop_codecs) {
    ScenarioSettings scenario = base;
    scenario.codec.kind = kind;
    scenario.name = base.name + "_" + settingName(kind);
    progressLine(context, "codecs: closed loop with " + codecLabel(scenario.codec));
    const RunOutcome run =
        runAndAnalyse(context, scenario, "codecs_" + scenario.name, options.closed_loop_duration_s);
    const RunMetrics& m = run.analysis.metrics;
    loop.rows.push_back({codecLabel(scenario.codec),
                         cell(static_cast<long long>(m.payload_floats + m.overhead_floats)),
                         cell(m.wire_bytes_mean), cell(m.codec_position_rms_m),
                         cell(m.formation_error_rms_m), cell(m.formation_error_rms_after_settle_m),
                         cell(m.min_separation_m), cell(static_cast<long long>(m.collisions)),
                         cell(static_cast<long long>(m.solver_fallbacks)),
                         cell(m.cpu_s_per_sim_s, 3), cell(m.sim_duration_s)});
  }
  loop.notes = "Same scenario, seed and delays; only codec.kind changes (nn: H = " +
               std::to_string(base.codec.nn_hidden_neurons) +
               ", chebyshev: K = " + std::to_string(base.codec.chebyshev_coefficients) + ").";
  writeTable(context, "codecs_closed_loop", loop);
  plotExperiment(context, "codecs");
  return 0;
}

// --- delays --------------------------------------------------------------------------------

int runDelaysExperiment(const ExperimentContext& context, const DelaysOptions& options) {
  const ScenarioSettings base = loadScenarioFile(scenarioPath(context, options.scenario));
  const double sample_time_s = base.horizon.sample_time_s;
  Table table;
  table.title = "Maximum delay swept from 0 to 10 T (" + base.name + ")";
  table.columns = {"max_delay_T",
                   "max_delay_s",
                   "mean_delay_s",
                   "max_accepted_age_s",
                   "delivered",
                   "dropped",
                   "dropped_late",
                   "dropped_stale",
                   "formation_error_rms_m",
                   "formation_error_rms_after_settle_m",
                   "min_separation_m",
                   "collisions",
                   "fallbacks",
                   "synchronisation_s"};
  for (double steps : options.max_delay_steps) {
    if (!(steps >= 0.0)) throw std::invalid_argument("--max-delay-steps: expected values >= 0");
    ScenarioSettings scenario = base;
    const double max_delay_s = steps * sample_time_s;
    if (steps == 0.0) {
      scenario.delay.distribution = DelayDistribution::kNone;
      scenario.delay.min_delay_s = 0.0;
      scenario.delay.max_delay_s = 0.0;
    } else {
      scenario.delay.distribution = DelayDistribution::kUniform;
      scenario.delay.min_delay_s = std::min(sample_time_s, max_delay_s);
      scenario.delay.max_delay_s = max_delay_s;
    }
    if (options.loss_threshold_s >= 0.0) scenario.delay.loss_threshold_s = options.loss_threshold_s;
    scenario.name = base.name + "_delay" + cell(steps, 3) + "T";
    progressLine(context,
                 "delays: max delay " + cell(steps, 3) + " T = " + cell(max_delay_s) + " s");
    const RunOutcome run =
        runAndAnalyse(context, scenario, "delays_" + scenario.name, options.duration_s);
    const RunMetrics& m = run.analysis.metrics;
    const auto reason = [&m](const char* name) {
      const auto it = m.drop_reasons.find(name);
      return static_cast<long long>(it == m.drop_reasons.end() ? 0 : it->second);
    };
    table.rows.push_back({cell(steps, 3), cell(max_delay_s), cell(m.mean_delay_s),
                          cell(m.max_delay_s), cell(static_cast<long long>(m.packets_delivered)),
                          cell(static_cast<long long>(m.packets_dropped)), cell(reason("late")),
                          cell(reason("stale")), cell(m.formation_error_rms_m),
                          cell(m.formation_error_rms_after_settle_m), cell(m.min_separation_m),
                          cell(static_cast<long long>(m.collisions)),
                          cell(static_cast<long long>(m.solver_fallbacks)),
                          cell(m.synchronisation_time_s)});
  }
  table.notes =
      "Delays uniform in [min(T, max), max] per hop (0: none), loss threshold " +
      cell(options.loss_threshold_s >= 0.0 ? options.loss_threshold_s
                                           : base.delay.loss_threshold_s) +
      " s: older packets are dropped as late; stale: overtaken by a newer plan of the same "
      "origin. Ages are measured at the receiver's step, so they include up to one T of "
      "waiting for the next step.";
  writeTable(context, "delays", table);
  plotExperiment(context, "delays");
  return 0;
}

// --- disturbances --------------------------------------------------------------------------

int runDisturbancesExperiment(const ExperimentContext& context,
                              const DisturbancesOptions& options) {
  const ScenarioSettings base = loadScenarioFile(scenarioPath(context, options.scenario));
  struct Case {
    std::string label;
    double gust_n = 0.0;
    double mass_factor = 1.0;
    double noise_m = 0.0;
  };
  std::vector<Case> cases = {{"model (none)", 0.0, 1.0, 0.0}};
  for (double g : options.gust_force_n)
    cases.push_back({"gusts " + cell(g, 3) + " N", g, 1.0, 0.0});
  for (double m : options.mass_factor) cases.push_back({"mass x " + cell(m, 3), 0.0, m, 0.0});
  for (double p : options.position_noise_m) {
    cases.push_back({"position noise " + cell(p, 3) + " m", 0.0, 1.0, p});
  }
  cases.push_back({"gusts 0.5 N, mass x 1.2", 0.5, 1.2, 0.0});
  cases.push_back({"gusts 0.5 N, mass x 1.2, noise 0.05 m", 0.5, 1.2, 0.05});
  Table table;
  table.title =
      "The plant off the model (" + base.name + ", " + cell(options.duration_s, 3) + " s)";
  table.columns = {"case",
                   "disturbance_gain",
                   "gust_force_n",
                   "mass_factor",
                   "position_noise_m",
                   "formation_error_rms_m",
                   "formation_error_path_frame_rms_m",
                   "formation_error_rms_after_settle_m",
                   "min_separation_m",
                   "collisions",
                   "fallbacks",
                   "cpu_s_per_sim_s"};
  int index = 0;
  for (double gain : options.disturbance_gains) {
    if (!(gain >= 0.0 && gain <= 1.0)) {
      throw std::invalid_argument("disturbances: --disturbance-gains: expected values in [0, 1]");
    }
    for (const Case& c : cases) {
      if (!(c.gust_n >= 0.0) || !(c.mass_factor > 0.0) || !(c.noise_m >= 0.0)) {
        throw std::invalid_argument("disturbances: gusts and noise must be >= 0, mass factors > 0");
      }
      ScenarioSettings scenario = base;
      scenario.estimation.disturbance_gain = gain;
      scenario.simulation.gust_force_n = c.gust_n;
      scenario.simulation.gust_period_s = options.gust_period_s;
      scenario.simulation.mass_factor = c.mass_factor;
      scenario.simulation.position_noise_m = c.noise_m;
      scenario.simulation.velocity_noise_mps = 0.4 * c.noise_m;  // a filtered velocity estimate
      scenario.simulation.seed = options.seed;
      scenario.name = base.name + "_disturbance" + std::to_string(index++);
      progressLine(context, "disturbances: " + c.label + ", estimation gain " + cell(gain, 3));
      const RunOutcome run =
          runAndAnalyse(context, scenario, "disturbances_" + scenario.name, options.duration_s);
      const RunMetrics& m = run.analysis.metrics;
      table.rows.push_back(
          {c.label, cell(gain, 3), cell(c.gust_n, 3), cell(c.mass_factor, 3), cell(c.noise_m, 3),
           cell(m.formation_error_rms_m), cell(m.formation_error_path_frame_rms_m),
           cell(m.formation_error_rms_after_settle_m), cell(m.min_separation_m),
           cell(static_cast<long long>(m.collisions)),
           cell(static_cast<long long>(m.solver_fallbacks)), cell(m.cpu_s_per_sim_s)});
    }
  }
  table.notes =
      "In-process closed loops of the same mission; the controllers keep the nominal model "
      "(disturbance_gain > 0: with offset-free MPC's estimate, estimation.disturbance_gain). "
      "Gusts: a force on each vehicle, each component N(0, sigma^2), drawn per vehicle every " +
      cell(options.gust_period_s, 3) +
      " s. Mass x f: the plant's mass and yaw inertia (the model's unchanged). Noise: the "
      "controller measures x, y with that std. dev. and vx, vy with 0.4 of it. Formation error "
      "RMS over followers on the settled straight segments (common/analysis/run_metrics.h).";
  writeTable(context, "disturbances", table);
  plotExperiment(context, "disturbances");
  return 0;
}

// --- wire ----------------------------------------------------------------------------------

int runWireExperiment(const ExperimentContext& context, const WireOptions& options) {
  const ScenarioSettings base = loadScenarioFile(scenarioPath(context, options.scenario));
  Table loop;
  loop.title = "Bytes on the wire per packet, closed loop (" + base.name + ")";
  loop.columns = {"codec",
                  "payload_floats",
                  "overhead_floats",
                  "wire_bytes_per_packet",
                  "vs_raw",
                  "compression_factor",
                  "packets_sent_and_relayed",
                  "bytes_per_sim_s",
                  "codec_position_rms_m"};
  std::string plans_directory;
  std::vector<RunMetrics> measured;
  std::vector<std::pair<std::int64_t, std::int64_t>> traffic;  // packets, bytes
  for (const CodecKind kind : options.codecs) {
    ScenarioSettings scenario = base;
    scenario.codec.kind = kind;
    scenario.name = base.name + "_" + settingName(kind);
    progressLine(context, "wire: closed loop with " + codecLabel(scenario.codec));
    const RunOutcome run =
        runAndAnalyse(context, scenario, "wire_" + scenario.name, options.duration_s, 10);
    if (plans_directory.empty()) plans_directory = run.directory;
    measured.push_back(run.analysis.metrics);
    std::int64_t packets = 0;
    for (const PacketEvent& e : run.data.packets) {
      packets += e.kind == PacketEventKind::kSent || e.kind == PacketEventKind::kRelayed;
    }
    traffic.emplace_back(packets, bytesOnTheWire(run.data));
  }
  double raw_bytes = measured.empty() ? 0.0 : measured.front().raw_wire_bytes;
  for (std::size_t k = 0; k < measured.size(); ++k) {
    if (options.codecs[k] == CodecKind::kRaw) raw_bytes = measured[k].wire_bytes_mean;
  }
  for (std::size_t k = 0; k < measured.size(); ++k) {
    const RunMetrics& m = measured[k];
    loop.rows.push_back({codecLabel(codecWithSize(base.codec, options.codecs[k], 0)),
                         cell(static_cast<long long>(m.payload_floats)),
                         cell(static_cast<long long>(m.overhead_floats)), cell(m.wire_bytes_mean),
                         cell(m.wire_bytes_mean / raw_bytes, 3), cell(m.compression_factor, 3),
                         cell(static_cast<long long>(traffic[k].first)),
                         cell(static_cast<double>(traffic[k].second) / m.sim_duration_s),
                         cell(m.codec_position_rms_m)});
  }
  loop.notes = "wire_bytes: the " + std::to_string(kPacketHeaderBytes) +
               "-byte packet header (ids, hop, sequence, stamp, sample time, horizon, codec id, "
               "error bound, two length prefixes) plus 4 bytes per float; RTPS/UDP headers and CDR "
               "padding are not included (codec_size.h). bytes_per_sim_s: every sent and relayed "
               "copy.";
  writeTable(context, "wire", loop);

  // Every codec size on one recorded plan: the sizes do not depend on the plan.
  Table sizes;
  sizes.title = "Packet size of every codec configuration (N_p = " +
                std::to_string(base.horizon.prediction_steps) + ")";
  sizes.columns = {"codec",      "payload_floats", "overhead_floats",
                   "wire_bytes", "vs_raw",         "compression_factor"};
  const std::vector<bench::PlanSequence> sequences =
      bench::readRecordedPlansFromRun(plans_directory, base.horizon.sample_time_s);
  if (sequences.empty() || sequences.front().plans.empty()) {
    throw std::runtime_error(plans_directory + "/plans.csv has no plans");
  }
  const PlannedTrajectory& plan = sequences.front().plans.front();
  std::vector<CodecSettings> configs;
  for (double h : options.nn_hidden) {
    configs.push_back(codecWithSize(base.codec, CodecKind::kNeuralNetwork, static_cast<int>(h)));
  }
  for (double k : options.chebyshev_coefficients) {
    configs.push_back(codecWithSize(base.codec, CodecKind::kChebyshev, static_cast<int>(k)));
  }
  configs.push_back(codecWithSize(base.codec, CodecKind::kRaw, 0));
  const int raw_wire =
      wireBytes(makeEncoder(codecWithSize(base.codec, CodecKind::kRaw, 0))->encode(plan));
  for (const CodecSettings& codec : configs) {
    const EncodedTrajectory encoded = makeEncoder(codec)->encode(plan);
    sizes.rows.push_back({codecLabel(codec), cell(static_cast<long long>(encoded.payload.size())),
                          cell(static_cast<long long>(encoded.normalisation.size())),
                          cell(static_cast<long long>(wireBytes(encoded))),
                          cell(static_cast<double>(wireBytes(encoded)) / raw_wire, 3),
                          cell(compressionFactor(encoded), 3)});
  }
  sizes.notes = "The paper's budget: 84 network parameters against 6 x 50 = 300 floats (72 %).";
  writeTable(context, "wire_sizes", sizes);
  plotExperiment(context, "wire");
  return 0;
}

}  // namespace dnmpc::experiments
