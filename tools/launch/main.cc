// dnmpc-launch: runs a scenario and writes its run directory.
//   dnmpc-launch [SCENARIO] [--out DIR | --runs-dir DIR] [--mode lockstep|realtime]
//                [--in-process] [--duration-s S]
// Without --out the run goes to a new RUNS_DIR/<scenario name>-<date>-<time> (run_directory.h).
// By default one dnmpc-agent process per vehicle plus dnmpc-record (the lockstep clock) run
// over Fast DDS on loopback (tools/launch/multi_process_run.h); --mode realtime ticks on the
// wall clock and reports the overrun rate. --in-process runs every agent in this process over
// the in-memory bus (deterministic, the reference for the multi-process runs).
// Options that do not apply to the chosen run (a multi-process option with --in-process, a real-
// time one in lockstep) are refused, naming both. Exit codes: --help's footer (docs/cli.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <ctime>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "agent/closed_loop.h"
#include "common/core/stop_signal.h"
#include "common/dds/participant.h"
#include "tools/cli/command_line.h"
#include "tools/cli/fleet_options.h"
#include "tools/cli/scenario_file.h"
#include "tools/launch/multi_process_run.h"
#include "tools/launch/run_directory.h"

int main(int argc, char** argv) {
  CLI::App app{"dnmpc-launch: run a formation scenario and write its run directory"};
  std::string scenario_path = "scenarios/paper_weak.yaml";
  std::string out_dir;
  bool in_process = false;
  double duration_s = -1.0;
  bool quiet = false;
  std::vector<std::string> ipopt_options;
  app.add_option("scenario", scenario_path, "scenario YAML file")->capture_default_str();
  std::string runs_dir = "runs";
  auto* out_option = app.add_option(
      "--out", out_dir,
      "run directory to write (created; default: a new RUNS_DIR/<scenario name>-<date>-<time>)");
  app.add_option("--runs-dir", runs_dir,
                 "where a run directory named after the scenario is made when --out is not given")
      ->capture_default_str()
      ->excludes(out_option);
  std::string mode = "lockstep";
  int domain_id = -1;
  std::string partition;
  bool no_report = false;
  double grace_period_s = 5.0;
  double discovery_timeout_s = 60.0;
  auto* in_process_option = app.add_flag("--in-process", in_process,
                                         "run all agents in this process over the in-memory bus");
  auto* mode_option =
      app.add_option("--mode", mode,
                     "multi-process: lockstep (deterministic, clocked by dnmpc-record) or realtime")
          ->check(CLI::IsMember({"lockstep", "realtime"}))
          ->capture_default_str();
  app.add_option("--domain", domain_id, "multi-process: DDS domain (default: random in 1..200)")
      ->check(CLI::Range(0, dnmpc::kDdsMaxDomainId));
  app.add_option("--partition", partition, "multi-process: DDS partition (default: random)");
  bool secure = false;
  std::string keystore;
  app.add_flag("--secure", secure,
               "multi-process: DDS Security with a keystore made for the run (OUT/keystore)");
  app.add_option("--keystore", keystore,
                 "multi-process: DDS Security with this keystore (dnmpc-keys init)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--discovery-timeout-s", discovery_timeout_s,
                 "multi-process: how long the agents and the clock wait for each other")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--grace-s", grace_period_s,
                 "multi-process: after Ctrl-C, SIGKILL the children still running after this")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  bool simulator = false;
  bool compensate_latency = false;
  app.add_flag("--simulator", simulator,
               "multi-process: the vehicles in their own process (dnmpc-sim, OUT/simulator.csv), "
               "the agents controlling them over the vehicle interface (--external-vehicle)");
  app.add_flag("--compensate-latency", compensate_latency,
               "multi-process, real time: every agent predicts its measured state to when its "
               "command will act (dnmpc-agent --compensate-latency)");
  double added_delay_ms = 0.0;
  app.add_option("--added-compute-delay-ms", added_delay_ms,
                 "multi-process, real time: every agent waits this long after each solve, as a "
                 "slower computer would (dnmpc-agent --added-compute-delay-ms)")
      ->check(CLI::PositiveNumber);
  std::string plan_delivery;
  dnmpc::cli::addPlanDeliveryOption(app, &plan_delivery, "multi-process, every agent: ");
  std::string discovery = "auto";
  app.add_option("--discovery", discovery,
                 "multi-process: simple (every participant announces itself to the others), "
                 "server (the recorder is a Fast DDS discovery server on 127.0.0.1, the others "
                 "its clients; profiles in OUT/profiles/) or auto: server from " +
                     std::to_string(dnmpc::kDiscoveryServerFromAgents) +
                     " agents on, simple below (README \"A fleet of 50\")")
      ->check(CLI::IsMember({"auto", "simple", "server"}))
      ->capture_default_str();
  app.add_flag("--no-report", no_report, "do not run dnmpc-report at the end");
  double max_solve_time_s = -1.0;
  app.add_option("--max-solve-time-s", max_solve_time_s,
                 "multi-process: Ipopt CPU-time limit per solve (default: none in lockstep; "
                 "in real time the smaller of T/2 and 4 x T x cores / agents, the latter from "
                 "8 agents per core on; 0: none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--duration-s", duration_s, "simulated time, overrides the scenario's")
      ->check(CLI::PositiveNumber);
  app.add_flag("--quiet", quiet, "no progress line");
  app.add_option("--ipopt", ipopt_options, "extra Ipopt option name=value (repeatable)");
  dnmpc::cli::applyConvention(
      app, "dnmpc-launch",
      {"the run finished and its report was written",
       "a process of the run failed, or the report could not be made",
       "command line (options that do not apply to the chosen run included) or scenario; "
       "nothing is run and no run directory is made",
       "",
       "  130  interrupted (Ctrl-C): the children were stopped, what was recorded is written\n"});
  if (const auto code = dnmpc::cli::parse(app, argc, argv)) return *code;
  // Options that mean nothing for the chosen run: refused before anything is made.
  const auto refuse = [](const std::string& option, const std::string& context,
                         const std::string& why) {
    std::cerr << dnmpc::cli::notApplicable("dnmpc-launch", option, context, why) << "\n";
    return dnmpc::cli::kExitBadInput;
  };
  if (in_process) {
    // Every option whose help begins with "multi-process" is one: the help and the refusal
    // cannot disagree.
    for (const CLI::Option* option : app.get_options()) {
      const std::string& help = option->get_description();
      if (option->count() > 0 && help.rfind("multi-process", 0) == 0) {
        const std::string given = option == mode_option ? "--mode " + mode : option->get_name();
        return refuse(given, in_process_option->get_name(),
                      "it is for multi-process runs; --in-process runs every agent in this "
                      "process over the in-memory bus");
      }
    }
  } else if (mode != "realtime") {
    if (plan_delivery == "best-effort") {
      return refuse("--plan-delivery best-effort", "--mode lockstep",
                    "lockstep waits for every plan of a step, so a lost one would stall it");
    }
    if (compensate_latency) {
      return refuse("--compensate-latency", "--mode lockstep",
                    "computing takes no simulated time in lockstep (use --mode realtime)");
    }
    if (added_delay_ms > 0.0) {
      return refuse("--added-compute-delay-ms", "--mode lockstep",
                    "computing takes no simulated time in lockstep (use --mode realtime)");
    }
  }
  if (secure && !keystore.empty()) {
    return refuse("--secure", "--keystore",
                  "--secure makes a keystore for the run, --keystore uses the one given: choose "
                  "one");
  }

  const auto loaded = dnmpc::cli::loadValidScenario("dnmpc-launch", scenario_path);
  if (!loaded) return dnmpc::cli::kExitBadInput;
  const dnmpc::ScenarioSettings& scenario = *loaded;
  try {
    if (out_dir.empty()) {
      out_dir = dnmpc::createRunDirectory(runs_dir, scenario.name, std::time(nullptr));
      std::printf("dnmpc-launch: run directory %s\n", out_dir.c_str());
      std::fflush(stdout);
    }
    if (!in_process) {
      dnmpc::installStopHandlers();
      dnmpc::MultiProcessOptions options;
      options.scenario_path = scenario_path;
      options.out_dir = out_dir;
      options.mode =
          mode == "realtime" ? dnmpc::DaemonMode::kRealTime : dnmpc::DaemonMode::kLockstep;
      options.duration_s = duration_s;
      options.domain_id = domain_id;
      options.partition = partition;
      options.progress = !quiet;
      options.run_report = !no_report;
      options.grace_period_s = grace_period_s;
      options.discovery_server =
          discovery == "server" ||
          (discovery == "auto" &&
           static_cast<int>(scenario.agents.size()) >= dnmpc::kDiscoveryServerFromAgents);
      options.discovery_timeout_s = discovery_timeout_s;
      options.ipopt_options = ipopt_options;
      options.max_solve_time_s = max_solve_time_s;
      options.secure = secure;
      options.keystore = keystore;
      options.simulator = simulator;
      options.compensate_latency = compensate_latency;
      options.plan_delivery = plan_delivery;
      options.added_compute_delay_s = added_delay_ms * 1e-3;
      const int status = dnmpc::runMultiProcess(scenario, options, dnmpc::g_stop_requested);
      if (status == 0) std::printf("run directory: %s\n", out_dir.c_str());
      return status;
    }
    dnmpc::ClosedLoopOptions options;
    options.duration_s = duration_s;
    options.run_directory = out_dir;
    options.solver.extra_options = ipopt_options;
    if (!quiet) {
      options.progress = [](const dnmpc::ClosedLoopProgress& p) {
        if (p.step % 10 != 0 && p.step != p.steps) return;
        std::fprintf(stderr, "\r  t = %6.1f / %.1f s   %6.1f steps/s   worst solve %6.1f ms",
                     p.sim_time_s, static_cast<double>(p.steps) * (p.sim_time_s / p.step),
                     p.step / p.wall_time_s, p.worst_solve_ms);
        if (p.step == p.steps) std::fprintf(stderr, "\n");
      };
    }
    const dnmpc::ClosedLoopResult result = dnmpc::runClosedLoop(scenario, options);
    std::printf("%s: %llu steps of %zu agents in %.1f s wall; run directory %s\n",
                scenario.name.c_str(), static_cast<unsigned long long>(result.steps),
                scenario.agents.size(), result.wall_time_s, out_dir.c_str());
    std::fflush(stdout);
    if (!no_report && !dnmpc::runReportIfPresent("", out_dir)) return 1;
    std::printf("run directory: %s\n", out_dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "dnmpc-launch: " << e.what() << "\n";
    return 1;
  }
}
