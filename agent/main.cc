// dnmpc-agent: one vehicle's daemon over Fast DDS (agent/agent_daemon.h).
//   dnmpc-agent --scenario FILE --id N [--mode lockstep|realtime] [--domain D] [--partition P]
//               [--discovery-timeout-s S] [--log-level quiet|info|debug] ...
// Exit codes (docs/cli.md, and the footer of --help below): 0 done or stopped by SIGINT/SIGTERM;
// 1 internal or DDS error; 2 bad command line, scenario, agent id or a mission that differs from
// the leader's; 3 peers not found in time or the lockstep clock gone.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "agent/agent_daemon.h"
#include "common/core/crash_report.h"
#include "common/core/stop_signal.h"
#include "common/dds/participant.h"
#include "tools/cli/command_line.h"
#include "tools/cli/fleet_options.h"
#include "tools/cli/scenario_file.h"

int main(int argc, char** argv) {
  CLI::App app{"dnmpc-agent: one vehicle of a formation, as a Fast DDS daemon"};
  std::string scenario_path;
  dnmpc::DaemonOptions options;
  std::string mode = "lockstep";
  std::string log_level = "info";
  app.add_option("--scenario", scenario_path, "scenario YAML file")->required();
  app.add_option("--id", options.agent_id, "this agent's id in the scenario")->required();
  app.add_option("--mode", mode, "lockstep (ticks from dnmpc-record --clock) or realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  dnmpc::cli::addFleetOptions(app, &options.domain_id, &options.partition, &options.keystore,
                              &options.insecure,
                              "agent_<id>",
                              "DDS partition: runs in different partitions never meet");
  app.add_option("--discovery-timeout-s", options.discovery_timeout_s,
                 "give up when the peers are not all there after this long")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--log-level", log_level, "quiet, info or debug")
      ->check(CLI::IsMember({"quiet", "info", "debug"}))
      ->capture_default_str();
  app.add_option("--duration-s", options.duration_s,
                 "real time: simulated time to run (default: the scenario's)")
      ->check(CLI::PositiveNumber);
  app.add_option("--start-at-unix-ns", options.start_at_unix_ns,
                 "real time: wall time (CLOCK_REALTIME, ns) of step 0; default: the leader "
                 "publishes one --start-delay-s after discovery");
  app.add_option("--start-delay-s", options.start_delay_s,
                 "real time, leader: start this long after every agent was discovered")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--wait-for-recorder", options.wait_for_recorder,
               "real time: wait for dnmpc-record before starting (lockstep always does)");
  app.add_flag("--rejoin", options.rejoin,
               "real time: this agent's process died in a run under way; resume the run at its "
               "next step from where the recorder last saw the vehicle (with "
               "--wait-for-recorder). In lockstep a restarted agent rejoins by itself");
  app.add_flag("--external-vehicle", options.external_vehicle,
               "control a vehicle behind the vehicle interface (dnmpc-sim or a real vehicle's "
               "driver): read its state on dnmpc/vehicle_measurement, write commands on "
               "dnmpc/vehicle_command; without it the agent simulates its own vehicle");
  app.add_flag("--compensate-latency", options.compensate_latency,
               "real time: plan from the measurement predicted forward to when the command will "
               "act (the mean computing delay so far, the command in force held meanwhile)");
  double added_delay_ms = 0.0;
  app.add_option("--added-compute-delay-ms", added_delay_ms,
                 "real time: wait this long after each solve before the command goes out, as a "
                 "slower computer would (latency experiments)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-solve-time-s", options.max_solve_time_s,
                 "CPU-time limit per solve, of the solving thread (default: none in lockstep, "
                 "T/2 in real time)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--plan-every-steps", options.plan_every_steps,
                 "send the raw plan to the recorder every n-th step (0: never)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  std::string plan_delivery;
  dnmpc::cli::addPlanDeliveryOption(app, &plan_delivery);
  app.add_option("--ipopt", options.ipopt_options, "extra Ipopt option name=value (repeatable)");
  dnmpc::cli::applyConvention(
      app, "dnmpc-agent",
      {"the run is over, or the agent was stopped by SIGINT/SIGTERM", "internal or DDS error",
       "command line, scenario, agent id, or a mission that differs from the leader's",
       "the peers were not all found in time, or the lockstep clock is gone", ""});
  if (const auto code = dnmpc::cli::parse(app, argc, argv)) return *code;
  if (!plan_delivery.empty()) {
    options.plan_delivery = plan_delivery == "reliable" ? dnmpc::PlanDelivery::kReliable
                                                        : dnmpc::PlanDelivery::kBestEffort;
  }
  options.mode = mode == "realtime" ? dnmpc::DaemonMode::kRealTime : dnmpc::DaemonMode::kLockstep;
  options.added_compute_delay_s = added_delay_ms * 1e-3;
  const std::map<std::string, dnmpc::DaemonLogLevel> levels = {
      {"quiet", dnmpc::DaemonLogLevel::kQuiet},
      {"info", dnmpc::DaemonLogLevel::kInfo},
      {"debug", dnmpc::DaemonLogLevel::kDebug}};
  options.log_level = levels.at(log_level);

  dnmpc::installStopHandlers();
  dnmpc::installCrashReporter("dnmpc-agent");
  try {
    const auto loaded = dnmpc::cli::loadValidScenario("dnmpc-agent", scenario_path);
    if (!loaded) return 2;
    const dnmpc::ScenarioSettings& scenario = *loaded;
    return dnmpc::runAgentDaemon(scenario, options, dnmpc::g_stop_requested);
  } catch (const dnmpc::DaemonError& error) {
    std::cerr << "dnmpc-agent: " << error.what() << "\n";
    return error.exitCode();
  } catch (const std::invalid_argument& error) {
    std::cerr << "dnmpc-agent: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "dnmpc-agent: " << error.what() << "\n";
    return 1;
  }
}
