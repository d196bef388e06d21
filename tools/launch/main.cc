// dnmpc-launch: runs a scenario and writes its run directory.
//   dnmpc-launch [SCENARIO] --out DIR [--in-process] [--duration-s S]
// --in-process runs every agent in this process over the in-memory bus (deterministic, the
// reference for the multi-process runs).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "agent/closed_loop.h"
#include "common/settings/scenario_validation.h"
#include "common/settings/scenario_yaml.h"

int main(int argc, char** argv) {
  CLI::App app{"dnmpc-launch: run a formation scenario and write its run directory"};
  std::string scenario_path = "scenarios/paper_weak.yaml";
  std::string out_dir;
  bool in_process = false;
  double duration_s = -1.0;
  bool quiet = false;
  std::vector<std::string> ipopt_options;
  app.add_option("scenario", scenario_path, "scenario YAML file")->capture_default_str();
  app.add_option("--out", out_dir, "run directory to write (created)")->required();
  app.add_flag("--in-process", in_process,
               "run all agents in this process over the in-memory bus");
  app.add_option("--duration-s", duration_s, "simulated time, overrides the scenario's")
      ->check(CLI::PositiveNumber);
  app.add_flag("--quiet", quiet, "no progress line");
  app.add_option("--ipopt", ipopt_options, "extra Ipopt option name=value (repeatable)");
  CLI11_PARSE(app, argc, argv);

  try {
    const dnmpc::ScenarioSettings scenario = dnmpc::loadScenarioFile(scenario_path);
    dnmpc::validateScenario(scenario);
    if (!in_process) {
      std::cerr << "dnmpc-launch: multi-process mode is not available yet; use --in-process\n";
      return 2;
    }
    dnmpc::ClosedLoopOptions options;
    options.duration_s = duration_s;
    options.run_directory = out_dir;
    options.solver.extra_options = ipopt_options;
    if (!quiet) {
      options.progress = [](const dnmpc::ClosedLoopProgress& p) {
        if (p.step % 10 != 0 && p.step != p.steps) return;
        std::fprintf(stderr, "\r  t = %6.1f / %.1f s   %6.1f steps/s   worst solve %6.1f ms",
                     p.sim_time_s, static_cast<double>(p.steps) * (p.sim_time_s / p.step),
                     p.step / p.wall_time_s, p.worst_solve_ms);
        if (p.step == p.steps) std::fprintf(stderr, "\n");
      };
    }
    const dnmpc::ClosedLoopResult result = dnmpc::runClosedLoop(scenario, options);
    std::printf("%s: %llu steps of %zu agents in %.1f s wall; run directory %s\n",
                scenario.name.c_str(), static_cast<unsigned long long>(result.steps),
                scenario.agents.size(), result.wall_time_s, out_dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "dnmpc-launch: " << e.what() << "\n";
    return 1;
  }
}
