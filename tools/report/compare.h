// dnmpc-report --compare RUN_A RUN_B [...]: one report of several runs side by side.
//   compare.md: which runs, the scenario keys in which they differ (flattened YAML paths such
//   as collision.mode, with each run's value), and every metric of metrics.json (computed
//   afresh by the same analysis as dnmpc-report RUN_DIR) in adjacent columns, with each run's
//   difference from the first and the rows that differ marked.
//   <out stem>_figures/compare_trajectories.png and compare_separation.png (by
//   tools/report/plot_compare.py under /usr/bin/python3): every run's paths overlaid, and the
//   minimum separation over time of each run against R_min; their data (each run's
//   series.csv, as dnmpc-report writes it) in <out stem>_data/.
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
  bool plots = true;                        // false: compare.md only (no python)
  std::string python = "/usr/bin/python3";  // Debian's, which has matplotlib
  std::string plot_script;                  // empty: plot_compare.py beside findPlotScript's
  std::string executable_path;              // argv[0], to find the script beside the build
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
  std::vector<std::string> figures;  // paths of the figures written (empty without plots)
  std::string plot_note;             // why there are none, if there are none
  int exit_code = 0;                 // 0, or 1 when the plotting script itself failed
};

// Reads and analyses every run, writes out_path. Throws std::invalid_argument for fewer than
// two runs, RunDataError / ScenarioError naming the file (a directory that is not a run, a
// missing scenario.yaml or trajectories.csv), std::runtime_error when out_path cannot be written.
CompareResult writeComparison(const CompareOptions& options, std::ostream& log);

// "a.b[2].c" paths of every scalar in a YAML text (sequences indexed), values as written.
std::map<std::string, std::string> flattenYaml(const std::string& yaml_text);

}  // namespace dnmpc::report
