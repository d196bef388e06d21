#include "tools/bench/frame_benchmark.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "common/core/angles.h"
#include "common/settings/scenario_validation.h"
#include "common/settings/scenario_yaml.h"
#include "common/settings/setting_names.h"

namespace dnmpc::bench {
namespace {

using Key = std::pair<std::int64_t, int>;  // (stamp, agent id)

std::map<Key, State> statesOf(const ClosedLoopResult& result) {
  std::map<Key, State> out;
  for (const AgentStepReport& r : result.reports) out[{r.stamp_ns, r.agent_id}] = r.state;
  return out;
}

}  // namespace

std::ostream& operator<<(std::ostream& out, const TransformedRunDifference& d) {
  out << "largest difference " << d.position_m << " m, " << d.heading_rad << " rad over "
      << d.compared << " agent steps; ";
  if (d.first_parting_s < 0.0) return out << "never apart by more than the parting distance";
  return out << "first apart at " << d.first_parting_s << " s (agent " << d.first_parting_agent
             << ")";
}

TransformedRunDifference compareTransformedRuns(const ClosedLoopResult& original,
                                                const ClosedLoopResult& transformed,
                                                const scenario::TransformOptions& transform,
                                                double until_s, double parting_m) {
  const std::map<Key, State> moved = statesOf(transformed);
  TransformedRunDifference d;
  for (const auto& [key, state] : statesOf(original)) {
    const double stamp_s = static_cast<double>(key.first) * 1e-9;
    if (until_s >= 0.0 && stamp_s > until_s + 1e-9) continue;
    const auto other = moved.find(key);
    if (other == moved.end()) continue;
    const State expected = scenario::transformState(state, transform);
    const double distance_m =
        std::hypot(expected(kX) - other->second(kX), expected(kY) - other->second(kY));
    if (distance_m > parting_m && d.first_parting_s < 0.0) {
      d.first_parting_s = stamp_s;
      d.first_parting_agent = key.second;
    }
    d.position_m = std::max(d.position_m, distance_m);
    d.heading_rad = std::max(
        d.heading_rad,
        std::abs(std::remainder(expected(kTheta) - other->second(kTheta), 2.0 * kPi)));
    ++d.compared;
  }
  return d;
}

CLI::App* addFrameBenchmarkCommand(CLI::App* app, FrameBenchmarkOptions* options) {
  CLI::App* command = app->add_subcommand(
      "frame",
      "direction dependence: a scenario and its rotated/mirrored copy in process, the largest "
      "difference of the transformed run from the original run transformed, against time");
  command->add_option("--scenario", options->scenario_path, "scenario file")->capture_default_str();
  command->add_option("--rotate-deg", options->rotate_deg,
                      "counter-clockwise rotation about the origin, degrees")
      ->capture_default_str();
  command->add_flag("--mirror", options->mirror, "mirror y -> -y before rotating");
  command->add_option("--perturb-m", options->perturb_m,
                      "move agent 1's initial x by this much in the transformed run, m");
  command->add_option("--codec", options->codec, "override codec.kind (nn, chebyshev, raw)")
      ->check(CLI::IsMember(settingNames<CodecKind>()));
  command->add_option("--duration-s", options->duration_s, "simulated time (default: the scenario's)")
      ->check(CLI::PositiveNumber);
  command->add_option("--report-s", options->report_s,
                      "times at which to report the difference so far, comma-separated (default: "
                      "every 10 s and the end)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  return command;
}

int runFrameBenchmark(const FrameBenchmarkOptions& options, std::ostream& out, std::ostream& err) {
  if (!std::isfinite(options.rotate_deg) || !std::isfinite(options.perturb_m)) {
    err << "dnmpc-bench frame: --rotate-deg and --perturb-m must be finite\n";
    return 2;
  }
  ScenarioSettings original = loadScenarioFile(options.scenario_path);
  if (!options.codec.empty()) {
    original.codec.kind = requireSettingName<CodecKind>("--codec", options.codec);
  }
  if (options.duration_s > 0.0) original.duration_s = options.duration_s;
  validateScenario(original);
  scenario::TransformOptions transform;
  transform.rotation_rad = options.rotate_deg * kPi / 180.0;
  transform.mirror = options.mirror;
  ScenarioSettings moved = scenario::transformScenario(original, transform).settings;
  moved.agents.front().initial_state(kX) += options.perturb_m;
  validateScenario(moved);

  ClosedLoopOptions run_options;
  run_options.duration_s = original.duration_s;
  err << "dnmpc-bench frame: running " << original.name << " (" << original.duration_s
      << " s, codec " << settingName(original.codec.kind) << ")\n";
  const ClosedLoopResult a = runClosedLoop(original, run_options);
  err << "dnmpc-bench frame: running " << moved.name << "\n";
  const ClosedLoopResult b = runClosedLoop(moved, run_options);

  std::vector<double> times = options.report_s;
  if (times.empty()) {
    for (double t = 10.0; t < original.duration_s; t += 10.0) times.push_back(t);
    times.push_back(original.duration_s);
  }
  std::sort(times.begin(), times.end());
  out << "| up to t [s] | largest position difference [m] | largest heading difference [rad] |\n"
         "|---|---|---|\n";
  for (double t : times) {
    const TransformedRunDifference d = compareTransformedRuns(a, b, transform, t);
    out << "| " << t << " | " << d.position_m << " | " << d.heading_rad << " |\n";
  }
  out << compareTransformedRuns(a, b, transform) << " (parting: 1 mm)\n";
  return 0;
}

}  // namespace dnmpc::bench
