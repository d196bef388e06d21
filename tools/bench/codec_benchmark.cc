#include "tools/bench/codec_benchmark.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "common/analysis/run_metrics.h"  // quantile: the one percentile of the project
#include "common/codec/codec.h"
#include "common/core/cpu_time.h"
#include "common/settings/setting_names.h"
#include "tools/bench/bench_json.h"
#include "tools/bench/recorded_plans.h"
#include "tools/bench/synthetic_plans.h"

namespace dnmpc::bench {

namespace {

// The codec kinds (setting_names.h) and nn-cold, the network without warm starts.
std::vector<std::string> codecBenchmarkNames() {
  std::vector<std::string> names = settingNames<CodecKind>();
  names.push_back("nn-cold");
  return names;
}

using Clock = std::chrono::steady_clock;

// One encode of one plan.
struct PlanResult {
  double fit_time_s = 0.0;
  double fit_cpu_time_s = 0.0;         // thread CPU time: robust to other load on the machine
  double midpoint_max_error_m = -1.0;  // max position error halfway between samples; < 0: n/a
  double position_rms_m = 0.0;
  double max_position_error_m = 0.0;
  double compression_factor = 0.0;
  int payload_floats = 0;
  int overhead_floats = 0;
  int iterations = 0;
  bool fallback = false;
  bool decode_failed = false;
};

struct Summary {
  int plans = 0;
  double payload_floats = 0.0;  // means over plans (constant unless horizons differ)
  double overhead_floats = 0.0;
  double wire_bytes = 0.0;
  double compression_factor = 0.0;
  double fit_time_median_ms = 0.0;
  double fit_time_p95_ms = 0.0;
  double fit_cpu_median_ms = 0.0;
  double midpoint_error_median_m = -1.0;  // per-plan max between samples; < 0: no truth
  double midpoint_error_max_m = -1.0;
  double rms_median_m = 0.0;
  double rms_p95_m = 0.0;
  double rms_max_m = 0.0;
  double max_error_m = 0.0;
  double iterations_mean = 0.0;
  int fallbacks = 0;
  int decode_failures = 0;
};

Summary summarise(const std::vector<PlanResult>& results) {
  Summary summary;
  summary.plans = static_cast<int>(results.size());
  if (results.empty()) return summary;
  std::vector<double> fit_ms, cpu_ms, rms, midpoint;
  for (const PlanResult& r : results) {
    fit_ms.push_back(r.fit_time_s * 1e3);
    cpu_ms.push_back(r.fit_cpu_time_s * 1e3);
    if (r.midpoint_max_error_m >= 0.0) midpoint.push_back(r.midpoint_max_error_m);
    rms.push_back(r.position_rms_m);
    summary.payload_floats += r.payload_floats;
    summary.overhead_floats += r.overhead_floats;
    summary.wire_bytes += wireBytes(r.payload_floats, r.overhead_floats);
    summary.compression_factor += r.compression_factor;
    summary.iterations_mean += r.iterations;
    summary.max_error_m = std::max(summary.max_error_m, r.max_position_error_m);
    summary.fallbacks += r.fallback ? 1 : 0;
    summary.decode_failures += r.decode_failed ? 1 : 0;
  }
  const double n = static_cast<double>(results.size());
  summary.payload_floats /= n;
  summary.overhead_floats /= n;
  summary.wire_bytes /= n;
  summary.compression_factor /= n;
  summary.iterations_mean /= n;
  summary.fit_time_median_ms = quantile(fit_ms, 0.5);
  summary.fit_time_p95_ms = quantile(fit_ms, 0.95);
  summary.fit_cpu_median_ms = quantile(cpu_ms, 0.5);
  if (!midpoint.empty()) {
    summary.midpoint_error_median_m = quantile(midpoint, 0.5);
    summary.midpoint_error_max_m = *std::max_element(midpoint.begin(), midpoint.end());
  }
  summary.rms_median_m = quantile(rms, 0.5);
  summary.rms_p95_m = quantile(rms, 0.95);
  summary.rms_max_m = *std::max_element(rms.begin(), rms.end());
  return summary;
}

std::unique_ptr<TrajectoryEncoder> makeBenchmarkEncoder(const std::string& codec,
                                                        const CodecSettings& base) {
  if (codec == "nn-cold") {
    NeuralNetworkEncoderOptions options;
    options.hidden_neurons = base.nn_hidden_neurons;
    options.max_iterations = base.nn_max_iterations;
    options.fallback_iterations = 4 * base.nn_max_iterations;
    options.warm_start = false;
    return std::make_unique<NeuralNetworkEncoder>(options);
  }
  CodecSettings settings = base;
  settings.kind = requireSettingName<CodecKind>("--codecs", codec);
  return makeEncoder(settings);
}

BenchJson summaryJson(const Summary& s) {
  BenchJson j;
  j["plans"] = s.plans;
  j["payload_floats"] = jsonNumber(s.payload_floats);
  j["overhead_floats"] = jsonNumber(s.overhead_floats);
  j["wire_bytes"] = jsonNumber(s.wire_bytes);
  j["compression_factor"] = jsonNumber(s.compression_factor);
  j["fit_time_median_ms"] = jsonNumber(s.fit_time_median_ms);
  j["fit_time_p95_ms"] = jsonNumber(s.fit_time_p95_ms);
  j["fit_cpu_time_median_ms"] = jsonNumber(s.fit_cpu_median_ms);
  j["position_rms_median_m"] = jsonNumber(s.rms_median_m);
  j["position_rms_p95_m"] = jsonNumber(s.rms_p95_m);
  j["position_rms_max_m"] = jsonNumber(s.rms_max_m);
  j["max_position_error_m"] = jsonNumber(s.max_error_m);
  // < 0: not measured (no midpoints for this family).
  j["midpoint_error_median_m"] =
      s.midpoint_error_median_m < 0 ? BenchJson(nullptr) : jsonNumber(s.midpoint_error_median_m);
  j["midpoint_error_max_m"] =
      s.midpoint_error_max_m < 0 ? BenchJson(nullptr) : jsonNumber(s.midpoint_error_max_m);
  j["iterations_mean"] = jsonNumber(s.iterations_mean);
  j["fallbacks"] = s.fallbacks;
  j["decode_failures"] = s.decode_failures;
  return j;
}

// Max position error halfway between the samples, where receivers with other sample times or
// delays also sample and no error bound is reported.
double midpointError(const DecodedTrajectory& trajectory, const PlannedTrajectory& plan,
                     const StateSamples& midpoints) {
  double worst_m = 0.0;
  for (Eigen::Index k = 0; k < midpoints.cols(); ++k) {
    const State state =
        trajectory.sample(trajectory.startTime_s() + (k + 0.5) * plan.sample_time_s);
    worst_m =
        std::max(worst_m, std::hypot(state(kX) - midpoints(kX, k), state(kY) - midpoints(kY, k)));
  }
  return worst_m;
}

struct Target {
  std::string codec;
  std::string metric;
  double limit;
  double value;
};

}  // namespace

CLI::App* addCodecBenchmarkCommand(CLI::App* app, CodecBenchmarkOptions* options) {
  CLI::App* command = app->add_subcommand(
      "codec",
      "Run every trajectory codec over synthetic and recorded plans; print a table and "
      "a JSON object (sizes, compression factor, fit time, position error)");
  command->add_option("--count", options->count, "Plans per synthetic family")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  command->add_option("--seed", options->seed, "Seed of the synthetic plans")
      ->capture_default_str();
  command->add_option("--json", options->json_path, "Also write the JSON object to FILE")
      ->type_name("FILE");
  command
      ->add_option("--plans", options->plans_directory,
                   "Add the closed-loop plans of RUN_DIR/plans.csv (family \"recorded\")")
      ->type_name("RUN_DIR");
  command
      ->add_option("--sample-time-s", options->sample_time_s,
                   "Sample time of the recorded plans [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_flag("!--no-synthetic", options->synthetic,
                    "Skip the synthetic families (recorded plans only)");
  command
      ->add_option("--codecs", options->codecs,
                   "Codecs to run: nn, chebyshev, raw, nn-cold (no warm start)")
      ->delimiter(',')
      ->check(CLI::IsMember(codecBenchmarkNames()))
      ->capture_default_str();
  command
      ->add_option("--nn-hidden-neurons", options->codec.nn_hidden_neurons,
                   "Hidden neurons of the network (6: the paper's 84 weights)")
      ->capture_default_str();
  command
      ->add_option("--nn-max-iterations", options->codec.nn_max_iterations,
                   "Levenberg-Marquardt iterations of a warm-started fit")
      ->capture_default_str();
  command
      ->add_option("--chebyshev-coefficients", options->codec.chebyshev_coefficients,
                   "Chebyshev coefficients per state (14: 84 floats)")
      ->capture_default_str();
  return command;
}

int runCodecBenchmark(const CodecBenchmarkOptions& options, std::ostream& out, std::ostream& err) {
  constexpr int kHorizonSteps = 50;
  constexpr double kSyntheticSampleTime_s = 0.1;
  std::vector<PlanSequence> sequences;
  try {
    if (options.synthetic) {
      for (const std::string& family : syntheticFamilies()) {
        std::vector<PlanSequence> made = makeSyntheticSequences(
            family, options.count, options.seed, kHorizonSteps, kSyntheticSampleTime_s);
        sequences.insert(sequences.end(), made.begin(), made.end());
      }
    }
    if (!options.plans_directory.empty()) {
      std::vector<PlanSequence> recorded =
          readRecordedPlansFromRun(options.plans_directory, options.sample_time_s);
      sequences.insert(sequences.end(), recorded.begin(), recorded.end());
    }
    for (const std::string& codec : options.codecs) makeBenchmarkEncoder(codec, options.codec);
  } catch (const std::invalid_argument& error) {
    err << "dnmpc-bench codec: " << error.what() << "\n";
    return 1;
  }
  std::vector<std::string> families;
  std::size_t total_plans = 0;
  for (const PlanSequence& sequence : sequences) {
    total_plans += sequence.plans.size();
    if (std::find(families.begin(), families.end(), sequence.family) == families.end()) {
      families.push_back(sequence.family);
    }
  }
  if (total_plans == 0) {
    err << "dnmpc-bench codec: no plans to run (--count 0 and no --plans)\n";
    return 1;
  }

  // results[codec][family]
  std::map<std::string, std::map<std::string, std::vector<PlanResult>>> results;
  const Clock::time_point started = Clock::now();
  Clock::time_point last_report = started;
  bool reported = false;
  const std::size_t total_work = total_plans * options.codecs.size();
  std::size_t done = 0;
  for (const std::string& codec : options.codecs) {
    for (const PlanSequence& sequence : sequences) {
      // One encoder per agent, as in a run: warm starts carry over between its plans only.
      const std::unique_ptr<TrajectoryEncoder> encoder = makeBenchmarkEncoder(codec, options.codec);
      for (std::size_t p = 0; p < sequence.plans.size(); ++p) {
        const PlannedTrajectory& plan = sequence.plans[p];
        PlanResult result;
        EncodeStats stats;
        try {
          const double cpu_start_s = threadCpuTime_s();
          const EncodedTrajectory encoded = encoder->encode(plan, &stats);
          result.fit_cpu_time_s = threadCpuTime_s() - cpu_start_s;
          const DecodeResult decoded = decodeTrajectory(encoded);
          result.decode_failed = !decoded.trajectory.has_value();
          result.compression_factor = compressionFactor(encoded);
          if (decoded.trajectory && p < sequence.midpoints.size()) {
            result.midpoint_max_error_m =
                midpointError(*decoded.trajectory, plan, sequence.midpoints[p]);
          }
        } catch (const std::invalid_argument& error) {
          err << "dnmpc-bench codec: " << codec << " cannot encode a plan of " << sequence.label
              << ": " << error.what() << "\n";
          return 1;
        }
        result.fit_time_s = stats.fit_time_s;
        result.position_rms_m = stats.position_rms_m;
        result.max_position_error_m = stats.max_position_error_m;
        result.payload_floats = stats.payload_floats;
        result.overhead_floats = stats.overhead_floats;
        result.iterations = stats.iterations;
        result.fallback = stats.used_fallback;
        results[codec][sequence.family].push_back(result);
        results[codec]["all"].push_back(result);
        ++done;
        const Clock::time_point now = Clock::now();
        if (now - started > std::chrono::seconds(2) &&
            now - last_report > std::chrono::seconds(1)) {
          last_report = now;
          reported = true;
          err << "dnmpc-bench codec: " << done << "/" << total_work << " encodes (" << codec << ", "
              << sequence.family << ")\n";
        }
      }
    }
  }
  if (reported) {
    err << "dnmpc-bench codec: done in "
        << std::chrono::duration<double>(Clock::now() - started).count() << " s\n";
  }

  families.push_back("all");
  std::map<std::string, std::map<std::string, Summary>> summaries;
  for (const std::string& codec : options.codecs) {
    for (const std::string& family : families) {
      summaries[codec][family] = summarise(results[codec][family]);
    }
  }

  // Table.
  char line[512];
  std::snprintf(line, sizeof(line),
                "%-9s %-12s %5s %7s %8s %5s %6s %7s %7s %7s %9s %9s %9s %9s %9s %9s %5s %5s\n",
                "codec", "family", "plans", "payload", "overhead", "bytes", "factor", "fit_med",
                "fit_p95", "cpu_med", "rms_med", "rms_p95", "rms_max", "max_err", "mid_med",
                "mid_max", "iter", "fallb");
  out << line;
  std::snprintf(line, sizeof(line),
                "%-9s %-12s %5s %7s %8s %5s %6s %7s %7s %7s %9s %9s %9s %9s %9s %9s %5s %5s\n", "",
                "", "", "[float]", "[float]", "[B]", "", "[ms]", "[ms]", "[ms]", "[m]", "[m]",
                "[m]", "[m]", "[m]", "[m]", "[avg]", "");
  out << line;
  for (const std::string& codec : options.codecs) {
    for (const std::string& family : families) {
      const Summary& s = summaries[codec][family];
      if (s.plans == 0) continue;
      char midpoint_median[16] = "n/a";
      char midpoint_max[16] = "n/a";
      if (s.midpoint_error_median_m >= 0.0) {
        std::snprintf(midpoint_median, sizeof(midpoint_median), "%.2e", s.midpoint_error_median_m);
        std::snprintf(midpoint_max, sizeof(midpoint_max), "%.2e", s.midpoint_error_max_m);
      }
      std::snprintf(line, sizeof(line),
                    "%-9s %-12s %5d %7.0f %8.0f %5.0f %6.3f %7.3f %7.3f %7.3f %9.2e %9.2e %9.2e "
                    "%9.2e %9s %9s %5.1f %5d\n",
                    codec.c_str(), family.c_str(), s.plans, s.payload_floats, s.overhead_floats,
                    s.wire_bytes, s.compression_factor, s.fit_time_median_ms, s.fit_time_p95_ms,
                    s.fit_cpu_median_ms, s.rms_median_m, s.rms_p95_m, s.rms_max_m, s.max_error_m,
                    midpoint_median, midpoint_max, s.iterations_mean, s.fallbacks);
      out << line;
    }
  }

  // Targets of the task, over all plans.
  std::vector<Target> targets;
  for (const std::string& codec : options.codecs) {
    const Summary& all = summaries[codec]["all"];
    if (codec == "nn") {
      targets.push_back({codec, "position_rms_median_m", 0.05, all.rms_median_m});
      targets.push_back({codec, "fit_time_median_ms", 5.0, all.fit_time_median_ms});
    } else if (codec == "chebyshev") {
      targets.push_back({codec, "position_rms_median_m", 0.002, all.rms_median_m});
    }
  }
  for (const Target& t : targets) {
    std::snprintf(line, sizeof(line), "target %-9s %-22s %.4g <= %.4g: %s\n", t.codec.c_str(),
                  t.metric.c_str(), t.value, t.limit, t.value <= t.limit ? "met" : "MISSED");
    out << line;
  }

  BenchJson json;
  json["benchmark"] = "codec";
  json["seed"] = options.seed;
  json["count_per_family"] = options.count;
  json["synthetic_horizon_steps"] = kHorizonSteps;
  json["synthetic_sample_time_s"] = jsonNumber(kSyntheticSampleTime_s);
  json["packet_header_bytes"] = kPacketHeaderBytes;
  json["nn_hidden_neurons"] = options.codec.nn_hidden_neurons;
  json["nn_max_iterations"] = options.codec.nn_max_iterations;
  json["chebyshev_coefficients"] = options.codec.chebyshev_coefficients;
  json["codecs"] = BenchJson::object();
  for (const std::string& codec : options.codecs) {
    BenchJson& by_family = json["codecs"][codec];
    by_family = BenchJson::object();
    for (const std::string& family : families) {
      const Summary& s = summaries[codec][family];
      if (s.plans > 0) by_family[family] = summaryJson(s);
    }
  }
  json["targets"] = BenchJson::array();
  for (const Target& t : targets) {
    json["targets"].push_back({{"codec", t.codec},
                               {"metric", t.metric},
                               {"limit", jsonNumber(t.limit)},
                               {"value", jsonNumber(t.value)},
                               {"met", t.value <= t.limit}});
  }
  const std::string text = json.dump() + "\n";
  out << text;
  if (!options.json_path.empty()) {
    std::ofstream file(options.json_path);
    file << text;
    if (!file) {
      err << "dnmpc-bench codec: cannot write " << options.json_path << "\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace dnmpc::bench
