// dnmpc-sim: the vehicles of a scenario behind the vehicle interface (tools/sim/simulator.h),
// for agents started with --external-vehicle; a real vehicle's driver takes its place.
//   dnmpc-sim --scenario FILE [--id N ...] [--mode lockstep|realtime] [--out DIR] ...
// Exit codes: 0 done or stopped by SIGINT/SIGTERM; 1 internal or DDS error; 2 bad command line
// or scenario; 3 agents, clock or start not found in time, or the clock gone.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "agent/agent_daemon.h"
#include "common/core/crash_report.h"
#include "common/core/stop_signal.h"
#include "common/dds/participant.h"
#include "tools/cli/command_line.h"
#include "tools/cli/fleet_options.h"
#include "tools/cli/scenario_file.h"
#include "tools/sim/simulator.h"

int main(int argc, char** argv) {
  CLI::App app{
      "dnmpc-sim: simulate the vehicles of a scenario (the plant of its simulation: section) "
      "for agents started with --external-vehicle: measurements out on "
      "dnmpc/vehicle_measurement every step, commands in on dnmpc/vehicle_command, the last "
      "command held until the next"};
  std::string scenario_path;
  dnmpc::SimulatorOptions options;
  std::string mode = "lockstep";
  app.add_option("--scenario", scenario_path, "scenario YAML file (the agents' one)")->required();
  app.add_option("--id", options.ids, "simulate only this vehicle (repeatable; default: all)");
  app.add_option("--mode", mode, "lockstep (ticks from dnmpc-record --clock) or realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  dnmpc::cli::addFleetOptions(app, &options.domain_id, &options.partition, &options.keystore,
                              &options.insecure,
                              "the simulator");
  app.add_option("--out", options.out_dir,
                 "write DIR/simulator.csv: true state and command held per vehicle and step");
  app.add_option("--duration-s", options.duration_s,
                 "real time: simulated time to run (default: the scenario's)")
      ->check(CLI::PositiveNumber);
  app.add_option("--start-at-unix-ns", options.start_at_unix_ns,
                 "real time: wall time of step 0 (default: the leader's dnmpc/run_start)")
      ->check(CLI::PositiveNumber);
  app.add_option("--discovery-timeout-s", options.discovery_timeout_s,
                 "give up when the agents (and the clock or start) are not found after this long")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--delivery-timeout-s", options.delivery_timeout_s,
                 "lockstep: wait this long for a step's commands before holding the last ones")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--command-timeout-s", options.command_timeout_s,
                 "the watchdog: a vehicle without a command this long (run time) applies zero "
                 "thrust until the next one (0: off, the last command held for ever)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--quiet", options.quiet, "print errors only");
  dnmpc::cli::applyConvention(
      app, "dnmpc-sim",
      {"done, or stopped by SIGINT/SIGTERM", "internal or DDS error", "command line or scenario",
       "agents, clock or start not found in time, or the clock gone", ""});
  if (const auto code = dnmpc::cli::parse(app, argc, argv)) return *code;
  options.mode = mode == "realtime" ? dnmpc::DaemonMode::kRealTime : dnmpc::DaemonMode::kLockstep;
  dnmpc::installStopHandlers();
  dnmpc::installCrashReporter("dnmpc-sim");
  try {
    const auto loaded = dnmpc::cli::loadValidScenario("dnmpc-sim", scenario_path);
    if (!loaded) return 2;
    const dnmpc::ScenarioSettings& scenario = *loaded;
    return dnmpc::runSimulator(scenario, options, dnmpc::g_stop_requested);
  } catch (const dnmpc::DaemonError& error) {
    std::cerr << error.what() << "\n";
    return error.exitCode();
  } catch (const std::invalid_argument& error) {
    std::cerr << "dnmpc-sim: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "dnmpc-sim: " << error.what() << "\n";
    return 1;
  }
}
