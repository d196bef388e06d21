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
#include "common/settings/scenario_error.h"
#include "common/settings/scenario_validation.h"
#include "common/settings/scenario_yaml.h"
#include "tools/record/recorder.h"

int main(int argc, char** argv) {
  CLI::App app{"dnmpc-record: record a multi-process run (and be its lockstep clock)"};
  std::string scenario_path;
  dnmpc::RecorderOptions options;
  app.add_option("--scenario", scenario_path, "scenario YAML file (the agents' one)")->required();
  app.add_option("--out", options.out_dir, "run directory to write (created)")->required();
  app.add_flag("--clock", options.clock, "be the lockstep clock (agents in --mode lockstep)");
  app.add_option("--domain", options.domain_id, "DDS domain id")
      ->check(CLI::Range(0, dnmpc::kDdsMaxDomainId))
      ->capture_default_str();
  app.add_option("--partition", options.partition, "DDS partition of the run");
  app.add_option("--keystore", options.keystore,
                 "DDS Security: authenticate as the recorder of this keystore (dnmpc-keys init)")
      ->check(CLI::ExistingDirectory);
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? 0 : 2;
  }
  dnmpc::installStopHandlers();
  dnmpc::installCrashReporter("dnmpc-record");
  try {
    dnmpc::ScenarioSettings scenario;
    try {
      scenario = dnmpc::loadScenarioFile(scenario_path);
      dnmpc::validateScenario(scenario);
    } catch (const dnmpc::ScenarioError& error) {
      std::cerr << "dnmpc-record: bad scenario: " << error.what() << "\n";
      return 2;
    }
    return dnmpc::runRecorder(scenario, options, dnmpc::g_stop_requested);
  } catch (const std::invalid_argument& error) {
    std::cerr << "dnmpc-record: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "dnmpc-record: " << error.what() << "\n";
    return 1;
  }
}
