// dnmpc-monitor: watch a running fleet (tools/monitor/monitor.h) in the terminal and in a web
// page, or replay a recorded run in the same page (docs/monitor.md).
//   dnmpc-monitor --scenario FILE [--domain D] [--partition P] [--keystore DIR]
//                 [--http 127.0.0.1:PORT] [--plain | --no-terminal] [--snapshots FILE]
//   dnmpc-monitor --replay RUN_DIR --http 127.0.0.1:PORT
// Exit codes: 0 stopped (SIGINT/SIGTERM) or the run finished (--exit-when-finished); 1 DDS,
// HTTP or file error; 2 bad command line, scenario or run directory; 3 nothing heard in --wait-s.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>

#include "common/core/crash_report.h"
#include "common/core/stop_signal.h"
#include "tools/cli/command_line.h"
#include "tools/cli/fleet_options.h"
#include "tools/cli/scenario_file.h"
#include "tools/monitor/monitor.h"

int main(int argc, char** argv) {
  CLI::App app{
      "dnmpc-monitor: watch a running fleet (a table in the terminal, a page in the browser), "
      "or replay a recorded run in the same page; it only reads, the fleet runs as without it"};
  namespace monitor = dnmpc::monitor;
  monitor::MonitorOptions options;
  std::string scenario_path;
  std::string http;
  std::string replay;
  bool plain = false;
  bool no_terminal = false;
  auto* scenario_option =
      app.add_option("--scenario", scenario_path, "the fleet's scenario YAML file (the agents' one)");
  dnmpc::cli::addFleetOptions(app, &options.domain_id, &options.partition, &options.keystore,
                              &options.insecure, "the monitor (read only)");
  app.add_option("--http", http,
                 "serve the web view at HOST:PORT, e.g. 127.0.0.1:8080 (port 0: any free one; "
                 "the URL is printed on stderr); another address than 127.0.0.1 lets other "
                 "machines see the fleet");
  auto* replay_option =
      app.add_option("--replay", replay, "serve this run directory in the page (needs --http)")
          ->check(CLI::ExistingDirectory);
  app.add_option("--refresh-hz", options.refresh_hz, "views redrawn this many times a second")
      ->check(CLI::Range(0.2, 30.0))
      ->capture_default_str();
  app.add_flag("--plain", plain, "plain lines on stdout even on a terminal (no table)");
  app.add_flag("--no-terminal", no_terminal, "nothing on stdout (the web view only)")
      ->excludes("--plain");
  app.add_option("--snapshots", options.snapshots_path,
                 "write every agent's newest record at each refresh to this CSV file "
                 "(docs/monitor.md)");
  app.add_flag("--exit-when-finished", options.exit_when_finished,
               "exit once every agent has sent its final record");
  app.add_option("--wait-s", options.wait_s,
                 "exit 3 when no step record came this long after the start (default: wait)")
      ->check(CLI::PositiveNumber);
  dnmpc::cli::applyConvention(
      app, "dnmpc-monitor",
      {"stopped (SIGINT/SIGTERM), or the run finished (--exit-when-finished)",
       "DDS error, the --http address or the --snapshots file cannot be opened",
       "command line, scenario or run directory", "no step record within --wait-s", ""});
  if (const auto code = dnmpc::cli::parse(app, argc, argv)) return *code;
  dnmpc::installStopHandlers();
  dnmpc::installCrashReporter("dnmpc-monitor");
  try {
    if (!http.empty()) {
      options.http = true;
      options.http_address = monitor::parseHttpAddress(http);
    }
    if (!replay_option->empty()) {
      for (const char* live_only : {"--scenario", "--domain", "--partition", "--keystore",
                                    "--insecure", "--snapshots", "--exit-when-finished", "--wait-s",
                                    "--plain", "--no-terminal", "--refresh-hz"}) {
        if (app.count(live_only) > 0) {
          std::cerr << dnmpc::cli::notApplicable("dnmpc-monitor", live_only, "--replay",
                                                 "a replay takes everything from the run "
                                                 "directory and shows it in the page only")
                    << "\n";
          return 2;
        }
      }
      if (!options.http) {
        std::cerr << "dnmpc-monitor: --replay needs --http HOST:PORT (the replay is shown in the "
                     "page), e.g. --http 127.0.0.1:8080\n";
        return 2;
      }
      return monitor::runReplayServer(replay, options.http_address, dnmpc::g_stop_requested);
    }
    if (scenario_option->empty()) {
      std::cerr << "dnmpc-monitor: --scenario FILE is required to watch a fleet (or --replay "
                   "RUN_DIR to replay a run)\n";
      return 2;
    }
    if (plain) options.terminal = monitor::TerminalMode::kPlain;
    if (no_terminal) options.terminal = monitor::TerminalMode::kNone;
    const auto loaded = dnmpc::cli::loadValidScenario("dnmpc-monitor", scenario_path);
    if (!loaded) return 2;
    return monitor::runLiveMonitor(*loaded, options, dnmpc::g_stop_requested);
  } catch (const std::invalid_argument& error) {
    std::cerr << "dnmpc-monitor: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "dnmpc-monitor: " << error.what() << "\n";
    return 1;
  }
}
