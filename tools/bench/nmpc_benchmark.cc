#include "tools/bench/nmpc_benchmark.h"

#include <sys/resource.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "agent/closed_loop.h"
#include "common/analysis/run_metrics.h"
#include "common/nmpc/nonlinear_program.h"
#include "common/settings/scenario_validation.h"
#include "common/settings/scenario_yaml.h"
#include "tools/bench/bench_json.h"

namespace dnmpc::bench {
namespace {

double processCpuTime_s() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

}  // namespace

CLI::App* addNmpcBenchmarkCommand(CLI::App* app, NmpcBenchmarkOptions* options) {
  CLI::App* command = app->add_subcommand(
      "nmpc", "time the in-process closed loop: CPU per simulated second, solve-time percentiles");
  command->add_option("scenario", options->scenario_path, "scenario YAML file")
      ->capture_default_str();
  command->add_option("--duration-s", options->duration_s, "simulated time (default: the scenario's)")
      ->check(CLI::PositiveNumber);
  command->add_option("--json", options->json_path, "also write the JSON object to this file");
  command->add_option("--ipopt", options->ipopt_options, "extra Ipopt option name=value (repeatable)");
  command->add_option("--linear-solver", options->linear_solver,
                      "KKT factorisation: ldlt (ours, via Ipopt's MA27 interface) or mumps")
      ->check(CLI::IsMember({"ldlt", "mumps"}))
      ->capture_default_str();
  return command;
}

int runNmpcBenchmark(const NmpcBenchmarkOptions& options, std::ostream& out, std::ostream& err) {
  const ScenarioSettings scenario = loadScenarioFile(options.scenario_path);
  validateScenario(scenario);
  ClosedLoopOptions loop;
  loop.duration_s = options.duration_s;
  loop.solver.extra_options = options.ipopt_options;
  loop.solver.linear_solver = options.linear_solver;
  loop.progress = [&err](const ClosedLoopProgress& p) {
    if (p.step % 20 != 0 && p.step != p.steps) return;
    char line[160];
    std::snprintf(line, sizeof line, "\r  t = %6.1f s  step %llu/%llu  %5.1f steps/s  worst solve %6.1f ms",
                  p.sim_time_s, static_cast<unsigned long long>(p.step),
                  static_cast<unsigned long long>(p.steps), p.step / p.wall_time_s,
                  p.worst_solve_ms);
    err << line << (p.step == p.steps ? "\n" : "") << std::flush;
  };
  const double cpu_start = processCpuTime_s();
  const ClosedLoopResult result = runClosedLoop(scenario, loop);
  const double process_cpu_s = processCpuTime_s() - cpu_start;

  std::vector<double> solve_ms;
  std::vector<double> iterations;
  std::map<std::string, int> statuses;
  double step_cpu_s = 0.0;
  double codec_s = 0.0;
  int fallbacks = 0;
  int resolves = 0;
  int collision_steps = 0;
  for (const AgentStepReport& r : result.reports) {
    solve_ms.push_back(r.solve_time_s * 1e3);
    iterations.push_back(r.iterations);
    ++statuses[toString(static_cast<SolveStatus>(r.solver_status))];
    step_cpu_s += r.step_cpu_time_s;
    codec_s += r.codec_fit_time_s;
    fallbacks += r.fallback ? 1 : 0;
    resolves += r.solves > 1 ? 1 : 0;
    collision_steps += r.collision_terms > 0 ? 1 : 0;
  }
  const double sim_s = result.sim_duration_s;
  const double cpu_per_sim_s = step_cpu_s / sim_s;
  double mean_iterations = 0.0;
  for (double i : iterations) mean_iterations += i / static_cast<double>(iterations.size());

  char table[2048];
  std::snprintf(
      table, sizeof table,
      "scenario %s: %zu agents, %.1f s simulated, %zu solves, %.1f s wall, linear solver %s\n"
      "  CPU s per simulated s, all agents (solve + codec + decode): %.3f   (process total %.3f)\n"
      "  codec fit share of that: %.3f CPU s per simulated s\n"
      "  solve ms   p50 %.2f  p95 %.2f  p99 %.2f  max %.2f\n"
      "  iterations mean %.2f  p50 %.0f  p99 %.0f  max %.0f\n"
      "  fallbacks %d   re-solves with the potential switched on %d   steps with collision terms %d\n",
      scenario.name.c_str(), scenario.agents.size(), sim_s, result.reports.size(),
      result.wall_time_s, options.linear_solver.c_str(), cpu_per_sim_s, process_cpu_s / sim_s, codec_s / sim_s,
      quantile(solve_ms, 0.5), quantile(solve_ms, 0.95), quantile(solve_ms, 0.99),
      quantile(solve_ms, 1.0), mean_iterations, quantile(iterations, 0.5),
      quantile(iterations, 0.99), quantile(iterations, 1.0), fallbacks, resolves,
      collision_steps);
  out << table << "  statuses:";
  for (const auto& [name, count] : statuses) out << " " << name << "=" << count;
  out << "\n";
  const bool cpu_met = cpu_per_sim_s <= 0.5;
  const bool p99_met = quantile(solve_ms, 0.99) <= 50.0;
  out << "  target cpu_s_per_sim_s <= 0.5: " << (cpu_met ? "met" : "missed") << "\n"
      << "  target solve_ms_p99 <= 50: " << (p99_met ? "met" : "missed") << "\n";

  BenchJson json;
  json["scenario"] = scenario.name;
  json["agents"] = scenario.agents.size();
  json["sim_duration_s"] = jsonNumber(sim_s);
  json["solves"] = result.reports.size();
  json["wall_time_s"] = jsonNumber(result.wall_time_s);
  json["linear_solver"] = options.linear_solver;
  json["cpu_s_per_sim_s"] = jsonNumber(cpu_per_sim_s);
  json["process_cpu_s_per_sim_s"] = jsonNumber(process_cpu_s / sim_s);
  json["codec_cpu_s_per_sim_s"] = jsonNumber(codec_s / sim_s);
  json["solve_ms_p50"] = jsonNumber(quantile(solve_ms, 0.5));
  json["solve_ms_p95"] = jsonNumber(quantile(solve_ms, 0.95));
  json["solve_ms_p99"] = jsonNumber(quantile(solve_ms, 0.99));
  json["solve_ms_max"] = jsonNumber(quantile(solve_ms, 1.0));
  json["iterations_mean"] = jsonNumber(mean_iterations);
  json["iterations_max"] = jsonNumber(quantile(iterations, 1.0));
  json["fallbacks"] = fallbacks;
  json["resolves"] = resolves;
  json["statuses"] = BenchJson::object();
  for (const auto& [name, count] : statuses) json["statuses"][name] = count;
  const std::string text = json.dump();
  out << text << "\n";
  if (!options.json_path.empty()) {
    std::ofstream file(options.json_path);
    if (!file) {
      err << "dnmpc-bench: cannot write " << options.json_path << "\n";
      return 1;
    }
    file << text << "\n";
  }
  return 0;
}

}  // namespace dnmpc::bench
