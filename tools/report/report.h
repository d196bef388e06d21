// dnmpc-report: a run directory in, its numbers and figures out.
//   RUN_DIR/metrics.json              every metric of common/analysis/run_metrics.h
//   RUN_DIR/report_data/series.csv    per step and agent: the series behind the figures
//   RUN_DIR/report_data/plot_info.json  scenario facts the plotting script needs
//   RUN_DIR/figures/*.png             by tools/report/plot_run.py under /usr/bin/python3
//   RUN_DIR/figures/replay.gif        the run animated (tools/report/replay.py), and replay.mp4
//                                     when ffmpeg is installed; report_data/replay_frames.csv
//   RUN_DIR/report.md                 numbers and figures together
// Without matplotlib the figures are skipped with a warning (report.md says so).
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "common/analysis/real_time_timing.h"
#include "common/analysis/run_data.h"
#include "common/analysis/run_metrics.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc::report {

struct ReportOptions {
  std::string run_directory;
  std::string scenario_path;                // empty: RUN_DIR/scenario.yaml
  bool plots = true;                        // false: no figures (and no python)
  bool replay = true;                       // false: no figures/replay.gif (nor .mp4)
  std::string python = "/usr/bin/python3";  // Debian's, which has matplotlib
  std::string plot_script;                  // empty: findPlotScript(executable_path)
  std::string executable_path;              // argv[0], to find the script beside the build
  MetricsOptions metrics;
};

struct ReportResult {
  RunAnalysis analysis;
  bool plots_made = false;
  std::string plot_note;             // why there are no figures, if there are none
  std::vector<std::string> figures;  // file names under RUN_DIR/figures
  int exit_code = 0;                 // 0, or 1 when the plotting script itself failed
};

// metrics.json and plot_info.json: keys in the order written. nlohmann writes NaN and infinity
// as null, which is what these files want (JSON has no NaN; readers take null as "not measured").
using Json = nlohmann::ordered_json;

// The metrics as the JSON object written to metrics.json (NaN becomes null).
Json metricsToJson(const RunAnalysis& analysis);
// metrics.json "real_time_after_5s" (common/analysis/real_time_timing.h).
Json realTimeTimingJson(const RealTimeTiming& timing);

// The plotting script: beside the source tree this executable was configured from
// (DNMPC_SOURCE_DIR at build time), or ../../tools/report/plot_run.py from the executable's
// directory (build trees inside the source tree), or $DNMPC_SOURCE_DIR/tools/report. Empty
// when none exists.
std::string findPlotScript(const std::string& executable_path);

// report_data/series.csv: per step and agent, the series behind the figures (columns in the
// header; an empty field is "no value").
void writeSeriesCsv(const std::string& path, const RunSeries& series);
// report_data/small_gain_cycles.csv, for Fig. 3's cycle panels: for at most max_cycles cycles
// (the largest offsets under Remark 1's gains first), with both gain sets (gains remark_1 |
// corrected), the composed gain at `samples` values of r log-spaced from a decade below the
// smallest offset (at most 1e-6 R) to R, beside r (the identity). Columns gains,cycle,r,composed
// (cycle "1-2-3").
void writeCycleCurvesCsv(const std::string& path, const RunAnalysis& analysis, int samples = 80,
                         std::size_t max_cycles = 12);
// A run directory read and checked: the scenario (scenario_path, or DIR/scenario.yaml when
// empty), validated, and the logs with at least one step. Throws RunDataError naming what is
// missing (not a directory, no scenario.yaml, no steps) or ScenarioError with the line.
struct LoadedRun {
  ScenarioSettings scenario;
  RunData data;
};
LoadedRun loadRun(const std::string& directory, const std::string& scenario_path = "");
// Writes `text` to path; throws std::runtime_error naming the path when it cannot.
void writeText(const std::string& path, const std::string& text);

// Whether `python` can import matplotlib (runs it once).
bool pythonHasMatplotlib(const std::string& python);

// Writes everything listed above. Throws RunDataError or ScenarioError (the message names the
// file, line and column) for bad input, std::runtime_error when a file cannot be written.
ReportResult writeReport(const ReportOptions& options, std::ostream& log);

}  // namespace dnmpc::report
