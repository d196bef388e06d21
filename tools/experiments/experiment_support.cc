#include "tools/experiments/experiment_support.h"


#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/analysis/run_data.h"
#include "common/settings/scenario_validation.h"
#include "tools/launch/child_process.h"
#include "tools/report/report.h"

namespace dnmpc::experiments {
namespace {

namespace fs = std::filesystem;

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

}  // namespace

RunOutcome runAndAnalyse(const ExperimentContext& context, const ScenarioSettings& scenario,
                         const std::string& run_name, double duration_s, int plan_every_steps) {
  validateScenario(scenario);
  RunOutcome outcome;
  outcome.directory = context.out_directory + "/runs/" + run_name;
  std::error_code error;
  fs::remove_all(outcome.directory, error);
  ClosedLoopOptions options;
  options.duration_s = duration_s;
  options.run_directory = outcome.directory;
  options.plan_every_steps = plan_every_steps;
  std::ostream& log = *context.log;
  if (!context.quiet) {
    options.progress = [&log, run_name](const ClosedLoopProgress& p) {
      if (p.step % 20 != 0 && p.step != p.steps) return;
      char line[160];
      std::snprintf(line, sizeof line, "\r  %-28s t = %6.1f / %5.1f s  %5.1f steps/s",
                    run_name.c_str(), p.sim_time_s,
                    static_cast<double>(p.steps) * (p.sim_time_s / static_cast<double>(p.step)),
                    static_cast<double>(p.step) / std::max(p.wall_time_s, 1e-9));
      log << line << (p.step == p.steps ? "\n" : "") << std::flush;
    };
  }
  const ClosedLoopResult result = runClosedLoop(scenario, options);
  RunOutcome analysed = analyseRunDirectory(context, scenario, outcome.directory);
  analysed.wall_time_s = result.wall_time_s;
  return analysed;
}

RunOutcome analyseRunDirectory(const ExperimentContext& context, const ScenarioSettings& scenario,
                               const std::string& directory) {
  RunOutcome outcome;
  outcome.directory = directory;
  outcome.data = readRunDirectory(directory);
  outcome.analysis = analyseRun(scenario, outcome.data, context.metrics);
  std::ofstream(directory + "/metrics.json")
      << report::metricsToJson(outcome.analysis).dump();
  return outcome;
}

void progressLine(const ExperimentContext& context, const std::string& text) {
  if (!context.quiet) *context.log << text << "\n" << std::flush;
}

std::string cell(double value, int digits) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

std::string cell(long long value) { return std::to_string(value); }

void writeTable(const ExperimentContext& context, const std::string& name, const Table& table) {
  fs::create_directories(context.out_directory);
  const std::string csv_path = context.out_directory + "/" + name + ".csv";
  std::ofstream csv(csv_path, std::ios::trunc);
  if (!csv) throw std::runtime_error("cannot write '" + csv_path + "'");
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    csv << (c ? "," : "") << csvField(table.columns[c]);
  }
  csv << "\n";
  for (const auto& row : table.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) csv << (c ? "," : "") << csvField(row[c]);
    csv << "\n";
  }
  std::ostringstream md;
  md << "### " << table.title << "\n\n|";
  for (const std::string& column : table.columns) md << " " << column << " |";
  md << "\n|";
  for (std::size_t c = 0; c < table.columns.size(); ++c) md << "---|";
  md << "\n";
  for (const auto& row : table.rows) {
    md << "|";
    for (const std::string& value : row) md << " " << value << " |";
    md << "\n";
  }
  if (!table.notes.empty()) md << "\n" << table.notes << "\n";
  const std::string md_path = context.out_directory + "/" + name + ".md";
  std::ofstream(md_path, std::ios::trunc) << md.str();
  *context.out << "\n" << md.str() << std::flush;
}

bool plotExperiment(const ExperimentContext& context, const std::string& name) {
  if (!context.plots) return false;
  const std::string script = context.source_directory + "/tools/experiments/plot_experiment.py";
  std::error_code error;
  if (!fs::is_regular_file(script, error)) {
    *context.log << "warning: no plot: " << script << " not found\n";
    return false;
  }
  if (!report::pythonHasMatplotlib(context.python)) {
    *context.log << "warning: no plot: " << context.python
                 << " cannot import matplotlib (Debian: python3-matplotlib)\n";
    return false;
  }
  std::string output;
  const int status = runToCompletion({context.python, script, name, context.out_directory},
                                &output);
  if (status != 0) {
    *context.log << "warning: the plotting script failed (exit " << status << "):\n" << output;
    return false;
  }
  *context.log << "wrote " << context.out_directory << "/" << name << ".png\n";
  return true;
}

std::string scenarioPath(const ExperimentContext& context, const std::string& path) {
  std::error_code error;
  if (fs::path(path).is_absolute() || fs::exists(path, error)) return path;
  return context.source_directory + "/" + path;
}

std::vector<double> parseNumberList(const std::string& text, const std::string& option_name) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double value = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(value)) {
      throw std::invalid_argument(option_name + ": expected comma-separated numbers, found '" +
                                  item + "' in '" + text + "'");
    }
    values.push_back(value);
  }
  if (values.empty()) throw std::invalid_argument(option_name + ": expected at least one number");
  return values;
}

std::vector<std::string> parseNameList(const std::string& text) {
  std::vector<std::string> names;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) names.push_back(item);
  }
  return names;
}

}  // namespace dnmpc::experiments
