// dnmpc-report --compare RUN_A RUN_B [...]: one report of several runs side by side.
//   compare.md: which runs, the scenario keys in which they differ (flattened YAML paths such
//   as collision.mode, with each run's value), and every metric of metrics.json (computed
//   afresh by the same analysis as dnmpc-report RUN_DIR) in adjacent columns, with each run's
//   difference from the first and the rows that differ marked.
#pragma once

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "common/analysis/run_metrics.h"

namespace dnmpc::report {

struct CompareOptions {
  std::vector<std::string> runs;  // two or more run directories
  std::string out_path;           // the markdown file to write
  MetricsOptions metrics;
};

struct ComparedRun {
  std::string directory;
  std::string scenario_name;
  std::map<std::string, std::string> scenario;  // flattened scenario.yaml: path -> value
  std::map<std::string, double> metrics;        // flattened metrics.json: path -> number
};

struct CompareResult {
  std::vector<ComparedRun> runs;
  std::vector<std::string> differing_keys;  // scenario paths whose values are not all equal
  std::string markdown;
};

// Reads and analyses every run, writes out_path. Throws std::invalid_argument for fewer than
// two runs, RunDataError / ScenarioError naming the file (a directory that is not a run, a
// missing scenario.yaml or trajectories.csv), std::runtime_error when out_path cannot be written.
CompareResult writeComparison(const CompareOptions& options, std::ostream& log);

// "a.b[2].c" paths of every scalar in a YAML text (sequences indexed), values as written.
std::map<std::string, std::string> flattenYaml(const std::string& yaml_text);

}  // namespace dnmpc::report
