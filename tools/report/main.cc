// dnmpc-report RUN_DIR: the run's metrics.json, figures and report.md (tools/report/report.h).
// dnmpc-report --compare RUN_A RUN_B [...] [--out FILE]: the runs side by side
// (tools/report/compare.h), compare.md by default.
// Exit codes (the footer of --help, docs/cli.md): 0 done (also without matplotlib, with a
// warning), 1 the plotting script failed, 2 bad command line or bad input (the message names the
// file, line and column).
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "common/analysis/run_data.h"
#include "common/settings/scenario_error.h"
#include "tools/cli/command_line.h"
#include "tools/report/compare.h"
#include "tools/report/report.h"

int main(int argc, char** argv) {
  CLI::App app{"dnmpc-report: metrics.json, the paper's figures and report.md for a run directory"};
  dnmpc::report::ReportOptions options;
  options.executable_path = argc > 0 ? argv[0] : "";
  bool no_plots = false;
  std::vector<std::string> run_directories;
  bool compare = false;
  std::string compare_out = "compare.md";
  app.add_option("run_directory", run_directories,
                 "run directory (dnmpc-launch --out): scenario.yaml, trajectories.csv, "
                 "steps.csv, packets.csv; two or more with --compare")
      ->required();
  app.add_flag("--compare", compare,
               "compare the runs side by side (scenario keys that differ, every metric)");
  app.add_option("--out", compare_out, "--compare: the markdown file to write")
      ->capture_default_str();
  app.add_option("--scenario", options.scenario_path,
                 "scenario YAML to use instead of RUN_DIR/scenario.yaml");
  bool no_replay = false;
  app.add_flag("--no-replay", no_replay,
               "no figures/replay.gif (the animation takes about 20 s for an 80 s run)");
  app.add_flag("--no-plots", no_plots,
               "write metrics.json and report.md only (with --compare: compare.md only)");
  app.add_option("--python", options.python, "python with matplotlib")->capture_default_str();
  app.add_option("--plot-script", options.plot_script,
                 "plotting script (default: tools/report/plot_run.py of the source tree; with "
                 "--compare, plot_compare.py beside it)");
  app.add_option("--settle-time-s", options.metrics.settle_time_s,
                 "formation error ignores t below this")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--corner-lead-s", options.metrics.corner_lead_s,
                 "excluded before each corner of the leader's path (< 0: N_p T)")
      ->capture_default_str();
  app.add_option("--corner-settle-s", options.metrics.corner_settle_s,
                 "excluded after each corner of the leader's path")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--sync-threshold-m", options.metrics.sync_threshold_m,
                 "formation error below which a follower counts as synchronised")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--small-gain-k", options.metrics.small_gain_k,
                 "k of Remark 1 (rho(s) = k s); the paper uses 5e3")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  dnmpc::cli::applyConvention(
      app, "dnmpc-report",
      {"the report was written (also without matplotlib: then with a warning and no figures)",
       "the plotting script failed (metrics.json and report.md are written)",
       "command line, or a run directory or scenario that is not one (the message names the "
       "file, line and column)",
       "", ""});
  if (const auto code = dnmpc::cli::parse(app, argc, argv)) return *code;
  options.plots = !no_plots;
  options.replay = !no_replay;
  if (compare) {
    try {
      dnmpc::report::CompareOptions compare_options;
      compare_options.runs = run_directories;
      compare_options.out_path = compare_out;
      compare_options.metrics = options.metrics;
      compare_options.plots = options.plots;
      compare_options.python = options.python;
      compare_options.plot_script = options.plot_script;
      compare_options.executable_path = options.executable_path;
      return dnmpc::report::writeComparison(compare_options, std::cerr).exit_code;
    } catch (const dnmpc::RunDataError& e) {  // a run directory that is not one: bad input
      std::cerr << "dnmpc-report: " << e.what() << "\n";
      return 2;
    } catch (const dnmpc::ScenarioError& e) {
      std::cerr << "dnmpc-report: " << e.what() << "\n";
      return 2;
    } catch (const std::invalid_argument& e) {
      std::cerr << "dnmpc-report: " << e.what() << "\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "dnmpc-report: " << e.what() << "\n";
      return 1;
    }
  }
  if (run_directories.size() != 1) {
    std::cerr << "dnmpc-report: one run directory expected, got " << run_directories.size()
              << " (several only with --compare)\n";
    return 2;
  }
  options.run_directory = run_directories.front();

  try {
    const dnmpc::report::ReportResult result = dnmpc::report::writeReport(options, std::cerr);
    return result.exit_code;
  } catch (const dnmpc::RunDataError& e) {  // a run directory that is not one: bad input
    std::cerr << "dnmpc-report: " << e.what() << "\n";
    return 2;
  } catch (const dnmpc::ScenarioError& e) {
    std::cerr << "dnmpc-report: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dnmpc-report: " << e.what() << "\n";
    return 1;
  }
}
