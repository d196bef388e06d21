// What the experiments share: running one closed loop into its own run directory and analysing
// it, tables written as markdown and CSV, and the plotting script under /usr/bin/python3.
#pragma once

#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "agent/closed_loop.h"
#include "common/analysis/run_metrics.h"
#include "common/settings/scenario_settings.h"
#include "common/settings/setting_names.h"

namespace dnmpc::experiments {

// Settings every experiment takes from the command line.
struct ExperimentContext {
  std::string out_directory;     // the experiment writes here (created)
  std::string source_directory;  // for default scenario paths and the plot script
  std::string python = "/usr/bin/python3";
  bool quiet = false;  // no progress lines
  bool plots = true;
  MetricsOptions metrics;
  std::ostream* log = nullptr;  // progress and warnings (stderr in main)
  std::ostream* out = nullptr;  // tables (stdout in main)
};

struct RunOutcome {
  std::string directory;
  RunAnalysis analysis;
  RunData data;  // the run read back from its directory
  double wall_time_s = 0.0;
};

// Validates the scenario, runs it for duration_s (< 0: its own) into out_directory/run_name,
// reads the directory back, analyses it and writes its metrics.json. Progress goes to the log.
RunOutcome runAndAnalyse(const ExperimentContext& context, const ScenarioSettings& scenario,
                         const std::string& run_name, double duration_s, int plan_every_steps = 0);

// Reads a run directory back, analyses it and writes its metrics.json (runAndAnalyse's second
// half, for runs made another way, e.g. multi-process).
RunOutcome analyseRunDirectory(const ExperimentContext& context, const ScenarioSettings& scenario,
                               const std::string& directory);

// A results table: written as NAME.csv and NAME.md in the out directory, and printed.
struct Table {
  std::string title;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  std::string notes;  // markdown under the table: definitions, what was held fixed
};
void writeTable(const ExperimentContext& context, const std::string& name, const Table& table);

// A progress line on the log unless quiet.
void progressLine(const ExperimentContext& context, const std::string& text);

// "1.235" with `digits` significant digits; "n/a" for NaN.
std::string cell(double value, int digits = 4);
std::string cell(long long value);

// Runs tools/experiments/plot_experiment.py NAME OUT_DIR; a warning (not an error) when python or
// matplotlib is missing. Returns true when the PNG was written.
bool plotExperiment(const ExperimentContext& context, const std::string& name);

// A scenario path relative to the source tree unless it is absolute or exists as given.
std::string scenarioPath(const ExperimentContext& context, const std::string& path);

// Comma-separated numbers ("2,4,6"); throws std::invalid_argument naming the option otherwise.
std::vector<double> parseNumberList(const std::string& text, const std::string& option_name);
std::vector<std::string> parseNameList(const std::string& text);

// Comma-separated names of an enum setting ("nn,raw", setting_names.h); throws
// std::invalid_argument naming the option, the name and the accepted ones otherwise.
template <typename Enum>
std::vector<Enum> parseSettingList(const std::string& text, const std::string& option_name) {
  std::vector<Enum> values;
  for (const std::string& name : parseNameList(text)) {
    values.push_back(requireSettingName<Enum>(option_name, name));
  }
  if (values.empty()) throw std::invalid_argument(option_name + ": expected at least one name");
  return values;
}

}  // namespace dnmpc::experiments
