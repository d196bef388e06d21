#include "tools/launch/multi_process_run.h"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "agent/daemon_protocol.h"
#include "common/dds/participant.h"
#include "common/rundir/recorder_summary.h"
#include "tools/keys/keystore.h"
#include "tools/launch/child_process.h"
#include "tools/profile/participant_profile.h"

namespace dnmpc {
namespace {

using SteadyClock = std::chrono::steady_clock;

std::string numberText(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

std::string requireProgram(const std::string& directory, const std::string& name) {
  const std::string path = directory + "/" + name;
  if (::access(path.c_str(), X_OK) != 0) {
    throw std::runtime_error("cannot find the program '" + path +
                             "' (dnmpc-launch runs the binaries next to itself; build them)");
  }
  return path;
}

}  // namespace

bool runReportIfPresent(const std::string& bin_dir, const std::string& out_dir) {
  const std::string report_program = (bin_dir.empty() ? executableDirectory() : bin_dir) +
                                     "/dnmpc-report";
  if (::access(report_program.c_str(), X_OK) != 0) return true;
  ChildProcess report(ChildSpec{"dnmpc-report", {report_program, out_dir}, "", false, {}});
  report.waitFor(std::chrono::hours(1));
  if (!report.exitCode() || *report.exitCode() != 0) {
    std::fprintf(stderr, "dnmpc-launch: dnmpc-report %s\n", report.statusText().c_str());
    return false;
  }
  return true;
}

double sharedHostSolveBudget_s(double sample_time_s, int agents, int cores) {
  const double own_core = 0.5 * sample_time_s;
  if (agents < 1) return own_core;
  return std::min(own_core,
                  kSolveBudgetShares * sample_time_s * std::max(cores, 1) / agents);
}

int usableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  return std::max(1, CPU_COUNT(&set));
}

int runMultiProcess(const ScenarioSettings& scenario, const MultiProcessOptions& options,
                    const std::atomic<bool>& stop_requested) {
  const std::string bin_dir = options.bin_dir.empty() ? executableDirectory() : options.bin_dir;
  const std::string agent_program = requireProgram(bin_dir, "dnmpc-agent");
  const std::string record_program = requireProgram(bin_dir, "dnmpc-record");
  const std::string sim_program = options.simulator ? requireProgram(bin_dir, "dnmpc-sim") : "";
  std::random_device entropy;
  const int domain_id = options.domain_id >= 0
                            ? options.domain_id
                            : std::uniform_int_distribution<int>(1, 200)(entropy);
  std::string partition = options.partition;
  if (partition.empty()) {
    char suffix[17];
    std::snprintf(suffix, sizeof suffix, "%08x%08x", entropy(), entropy());
    partition = "dnmpc_launch_" + std::to_string(::getpid()) + "_" + suffix;
  }
  const bool lockstep = options.mode == DaemonMode::kLockstep;
  double max_solve_time_s = options.max_solve_time_s;
  if (max_solve_time_s < 0.0 && !lockstep) {
    const int agents = static_cast<int>(scenario.agents.size());
    const int cores = usableCores();
    max_solve_time_s =
        sharedHostSolveBudget_s(scenario.horizon.sample_time_s, agents, cores);
    if (max_solve_time_s < 0.5 * scenario.horizon.sample_time_s) {
      std::fprintf(stderr,
                   "dnmpc-launch: real time, %d agents on %d cores: a solve gets at most %.1f ms "
                   "of CPU (%g times the share T x cores / agents; --max-solve-time-s sets it)\n",
                   agents, cores, max_solve_time_s * 1e3, kSolveBudgetShares);
    }
  }
  const std::string logs_dir = options.out_dir + "/logs";
  std::error_code error;
  std::filesystem::create_directories(logs_dir, error);
  if (error) throw std::runtime_error("cannot create '" + logs_dir + "': " + error.message());

  std::vector<std::string> common = {"--scenario",
                                     options.scenario_path,
                                     "--domain",
                                     std::to_string(domain_id),
                                     "--partition",
                                     partition,
                                     "--discovery-timeout-s",
                                     numberText(options.discovery_timeout_s)};
  std::string keystore = options.keystore;
  if (options.secure && keystore.empty()) {
    keystore = options.out_dir + "/keystore";
    KeystoreOptions keys;
    keys.quiet = true;
    createKeystore(keystore, keystoreIdentities(scenario), keys);
    std::fprintf(stderr, "dnmpc-launch: DDS Security keystore for the run in %s\n",
                 keystore.c_str());
  }
  if (!keystore.empty()) common.insert(common.end(), {"--keystore", keystore});
  // With a discovery server: the recorder's profile makes it the server, everyone else's a
  // client of it.
  std::vector<std::string> server_environment;
  std::vector<std::string> client_environment;
  if (options.discovery_server) {
    const std::string profiles_dir = options.out_dir + "/profiles";
    std::filesystem::create_directories(profiles_dir, error);
    if (error) {
      throw std::runtime_error("cannot create '" + profiles_dir + "': " + error.message());
    }
    ProfileOptions server;
    server.discovery = DiscoveryRole::kServer;
    server.server_port = freeLoopbackUdpPort();
    ProfileOptions client = server;
    client.discovery = DiscoveryRole::kClient;
    for (const auto& [profile, file, environment] :
         {std::tuple(server, profiles_dir + "/discovery_server.xml", &server_environment),
          std::tuple(client, profiles_dir + "/discovery_client.xml", &client_environment)}) {
      std::ofstream out(file);
      out << participantProfileXml(profile);
      out.close();
      if (!out) throw std::runtime_error("cannot write '" + file + "'");
      environment->push_back(std::string(kDdsProfilesFileVariable) + "=" + file);
    }
    std::fprintf(stderr, "dnmpc-launch: discovery server in the recorder on 127.0.0.1:%u\n",
                 static_cast<unsigned>(server.server_port));
  }
  std::vector<std::unique_ptr<ChildProcess>> children;
  {
    ChildSpec recorder;
    recorder.name = "recorder";
    recorder.argv = {record_program, "--out", options.out_dir};
    recorder.argv.insert(recorder.argv.end(), common.begin(), common.end());
    if (lockstep) recorder.argv.push_back("--clock");
    if (options.progress) recorder.argv.push_back("--progress");
    if (options.duration_s >= 0.0) {
      recorder.argv.insert(recorder.argv.end(), {"--duration-s", numberText(options.duration_s)});
    }
    recorder.output_path = logs_dir + "/record.log";
    recorder.keep_stderr = true;
    recorder.environment = server_environment;
    children.push_back(std::make_unique<ChildProcess>(recorder));
  }
  for (const AgentSettings& agent : scenario.agents) {
    ChildSpec spec;
    spec.name = "agent " + std::to_string(agent.id);
    spec.argv = {agent_program, "--id", std::to_string(agent.id), "--mode",
                 lockstep ? "lockstep" : "realtime"};
    spec.argv.insert(spec.argv.end(), common.begin(), common.end());
    if (!lockstep) {
      spec.argv.push_back("--wait-for-recorder");
      if (options.duration_s >= 0.0) {
        spec.argv.insert(spec.argv.end(), {"--duration-s", numberText(options.duration_s)});
      }
    }
    if (max_solve_time_s >= 0.0) {
      spec.argv.insert(spec.argv.end(), {"--max-solve-time-s", numberText(max_solve_time_s)});
    }
    for (const std::string& option : options.ipopt_options) {
      spec.argv.insert(spec.argv.end(), {"--ipopt", option});
    }
    if (options.simulator) spec.argv.push_back("--external-vehicle");
    if (options.compensate_latency) spec.argv.push_back("--compensate-latency");
    if (!options.plan_delivery.empty()) {
      spec.argv.insert(spec.argv.end(), {"--plan-delivery", options.plan_delivery});
    }
    if (options.added_compute_delay_s > 0.0) {
      spec.argv.insert(spec.argv.end(), {"--added-compute-delay-ms",
                                         numberText(options.added_compute_delay_s * 1e3)});
    }
    spec.output_path = logs_dir + "/agent_" + std::to_string(agent.id) + ".log";
    spec.environment = client_environment;
    children.push_back(std::make_unique<ChildProcess>(spec));
  }
  const std::size_t agent_count = scenario.agents.size();  // children 1 .. agent_count
  if (options.simulator) {
    ChildSpec sim;
    sim.name = "simulator";
    sim.argv = {sim_program, "--out", options.out_dir, "--mode",
                lockstep ? "lockstep" : "realtime"};
    sim.argv.insert(sim.argv.end(), common.begin(), common.end());
    if (!lockstep && options.duration_s >= 0.0) {
      sim.argv.insert(sim.argv.end(), {"--duration-s", numberText(options.duration_s)});
    }
    sim.output_path = logs_dir + "/sim.log";
    sim.environment = client_environment;
    children.push_back(std::make_unique<ChildProcess>(sim));
  }
  std::fprintf(stderr,
               "dnmpc-launch: %zu agents%s and the recorder%s on DDS domain %d, partition %s\n",
               agent_count, options.simulator ? ", the vehicle simulator" : "",
               lockstep ? " (clock)" : "", domain_id, partition.c_str());

  const auto started = SteadyClock::now();
  const auto grace = std::chrono::duration<double>(options.grace_period_s);
  // The recorder ends by itself once the agents are done or gone; this long after the last
  // agent it is asked to stop (more than its final wait for the agents' last records).
  const auto recorder_linger = std::chrono::seconds(20);
  // In lockstep the agents end by themselves this long after the clock is gone.
  const auto agent_linger = std::chrono::seconds(30);
  bool interrupted = false;
  std::optional<SteadyClock::time_point> asked_to_stop;
  std::optional<SteadyClock::time_point> agents_ended;
  std::optional<SteadyClock::time_point> recorder_ended;
  auto ask_all_to_stop = [&] {
    if (asked_to_stop) return;
    asked_to_stop = SteadyClock::now();
    for (auto& child : children) child->signal(SIGINT);
  };
  while (true) {
    bool any_running = false;
    bool any_agent_running = false;
    for (std::size_t i = 0; i < children.size(); ++i) {
      if (!children[i]->running()) continue;
      any_running = true;
      if (i > 0 && i <= agent_count) any_agent_running = true;
    }
    if (!any_running) break;
    const auto now = SteadyClock::now();
    if (!any_agent_running && !agents_ended) agents_ended = now;
    if (!children[0]->running() && !recorder_ended) recorder_ended = now;
    if (stop_requested.load() && !interrupted) {
      interrupted = true;
      std::fprintf(stderr, "\ndnmpc-launch: interrupted; stopping the children\n");
      ask_all_to_stop();
    }
    if (agents_ended && now - *agents_ended > recorder_linger) ask_all_to_stop();
    if (recorder_ended && now - *recorder_ended > agent_linger) ask_all_to_stop();
    if (asked_to_stop && now - *asked_to_stop > grace) {
      for (auto& child : children) {
        if (child->running()) {
          std::fprintf(stderr, "dnmpc-launch: %s (pid %d) did not stop; killing it\n",
                       child->name().c_str(), static_cast<int>(child->pid()));
          child->signal(SIGKILL);
        }
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const double wall_s = std::chrono::duration<double>(SteadyClock::now() - started).count();

  bool failed = false;
  for (std::size_t i = 0; i < children.size(); ++i) {
    const ChildProcess& child = *children[i];
    const bool ok = child.exitCode() && *child.exitCode() == 0;
    failed = failed || !ok;
    std::fprintf(stderr, "dnmpc-launch: %-9s %s\n", (child.name() + ":").c_str(),
                 child.statusText().c_str());
    if (!ok && i > 0) {
      const std::string log =
          i <= agent_count ? logs_dir + "/agent_" + std::to_string(scenario.agents[i - 1].id) + ".log"
                           : logs_dir + "/sim.log";
      // A crash's backtrace (common/core/crash_report.h) is the last 30 or so lines.
      const bool killed = child.statusText().find("signal") != std::string::npos;
      std::fprintf(stderr, "  last lines of %s:\n%s", log.c_str(),
                   tailOfFile(log, killed ? 40 : 5).c_str());
    }
  }
  const std::map<std::string, std::string> summary = readRecorderSummary(options.out_dir);
  auto value = [&](const std::string& key) {
    const auto found = summary.find(key);
    return found == summary.end() ? std::string("?") : found->second;
  };
  std::printf(
      "%s: %s steps of %zu agents recorded in %.1f s wall (%s wall s per simulated s); "
      "run directory %s\n",
      scenario.name.c_str(), value("steps_written").c_str(), scenario.agents.size(), wall_s,
      value("wall_s_per_sim_s").c_str(), options.out_dir.c_str());
  if (!lockstep) {
    std::printf(
        "real time: %s overruns (steps longer than T) in %s agent steps, rate %s; %s missed "
        "deadlines; step wall time mean %s ms, worst %s ms\n",
        value("overrun_steps").c_str(), value("real_time_steps").c_str(),
        value("overrun_rate").c_str(), value("deadline_miss_steps").c_str(),
        value("mean_step_wall_ms").c_str(), value("worst_step_wall_ms").c_str());
  }
  std::fflush(stdout);

  if (options.run_report && !interrupted && !runReportIfPresent(bin_dir, options.out_dir)) {
    failed = true;
  }
  if (interrupted) return 130;
  return failed ? 1 : 0;
}

}  // namespace dnmpc
