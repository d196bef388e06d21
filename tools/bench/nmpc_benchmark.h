// `dnmpc-bench nmpc [SCENARIO]`: the in-process closed loop, timed. Prints a table and a JSON
// object: CPU seconds per simulated second for all agents with everything included (solve,
// codec fit, decode), solve-time percentiles, iterations, Ipopt status counts, fallbacks.
#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace dnmpc::bench {

struct NmpcBenchmarkOptions {
  std::string scenario_path = "scenarios/paper_weak.yaml";
  double duration_s = -1.0;               // < 0: the scenario's
  std::string json_path;                  // also write the JSON object here
  std::vector<std::string> ipopt_options; // extra Ipopt options name=value
  std::string linear_solver = "ldlt";     // IpoptSettings::linear_solver: ldlt or mumps
};

CLI::App* addNmpcBenchmarkCommand(CLI::App* app, NmpcBenchmarkOptions* options);
int runNmpcBenchmark(const NmpcBenchmarkOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dnmpc::bench
