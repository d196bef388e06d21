// dnmpc-record: writes the run directory of a multi-process run from the agents' step logs
// (tools/record/recorder.h); with --clock it is also the lockstep clock.
//   dnmpc-record --scenario FILE --out DIR [--clock] [--domain D] [--partition P] ...
// Exit codes: 0 done (also after SIGINT/SIGTERM: what was received is written); 1 internal,
// DDS or file error; 2 bad command line or scenario; 3 the agents were not all ready in time.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>

#include "common/core/crash_report.h"
#include "common/core/stop_signal.h"
#include "common/dds/participant.h"
#include "tools/cli/command_line.h"
#include "tools/cli/fleet_options.h"
#include "tools/cli/scenario_file.h"
#include "tools/record/recorder.h"

int main(int argc, char** argv) {
  CLI::App app{"dnmpc-record: record a multi-process run (and be its lockstep clock)"};
  std::string scenario_path;
  dnmpc::RecorderOptions options;
  app.add_option("--scenario", scenario_path, "scenario YAML file (the agents' one)")->required();
  app.add_option("--out", options.out_dir, "run directory to write (created)")->required();
  app.add_flag("--clock", options.clock, "be the lockstep clock (agents in --mode lockstep)");
  dnmpc::cli::addFleetOptions(app, &options.domain_id, &options.partition, &options.keystore,
                              &options.insecure,
                              "the recorder");
  app.add_option("--duration-s", options.duration_s,
                 "clock: simulated time to run (default: the scenario's)")
      ->check(CLI::PositiveNumber);
  app.add_option("--discovery-timeout-s", options.discovery_timeout_s,
                 "clock: give up when the agents are not all ready after this long")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--step-timeout-s", options.step_timeout_s,
                 "clock: stop waiting for an agent this late on a step")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--plan-every-steps", options.plan_every_steps,
                 "plans.csv gets every n-th plan (as the agents send them)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--progress", options.progress, "progress line on stderr");
  dnmpc::cli::applyConvention(app, "dnmpc-record",
                              {"done (also after SIGINT/SIGTERM: what was received is written)",
                               "internal, DDS or file error", "command line or scenario",
                               "the agents were not all ready in time", ""});
  if (const auto code = dnmpc::cli::parse(app, argc, argv)) return *code;
  dnmpc::installStopHandlers();
  dnmpc::installCrashReporter("dnmpc-record");
  try {
    const auto loaded = dnmpc::cli::loadValidScenario("dnmpc-record", scenario_path);
    if (!loaded) return 2;
    const dnmpc::ScenarioSettings& scenario = *loaded;
    return dnmpc::runRecorder(scenario, options, dnmpc::g_stop_requested);
  } catch (const std::invalid_argument& error) {
    std::cerr << "dnmpc-record: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "dnmpc-record: " << error.what() << "\n";
    return 1;
  }
}
