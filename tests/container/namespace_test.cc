// The fleet on separate hosts: every agent and the recorder in a network namespace of its own,
// joined by veth pairs to a bridge in one more namespace, each "host" with an address of a
// private test subnet that exists only inside those namespaces (nothing is added to this
// machine's own network namespace). Each program runs as the container recipe runs it
// (container/entrypoint.sh: dnmpc-profile writes the host's profile from DNMPC_ADDRESS and
// DNMPC_PEERS, then the program runs with it). Asserted on the recorded run directories:
// - lockstep: the in-process run's bytes (trajectories, packets, plans), as on loopback, with
//   simple discovery (every host a peer) and with the recorder's host as discovery server;
// - real time with faults injected at the packet level by nftables inside the namespaces
//   (this kernel has no netem): 20 % of the packets dropped each way on agent 3's link for the
//   whole run, and agent 2's link cut for 5 s. The agents keep running, the cut shows in
//   packets.csv, and nothing the recorder received is lost.
// Needs root (as CI runs); where namespaces cannot be created the tests fail and say so.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "agent/closed_loop.h"
#include "agent/daemon_protocol.h"
#include "common/settings/scenario_yaml.h"
#include "tests/common/dds/dds_test_support.h"
#include "tests/support/run_files.h"
#include "common/dds/security.h"
#include "tools/keys/keystore.h"
#include "tools/launch/child_process.h"

namespace dnmpc {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

using testing::columnIndex;
using testing::readCsv;
using testing::readFile;
using testing::readSummary;

std::string ipProgram() {
  for (const char* path : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"}) {
    if (::access(path, X_OK) == 0) return path;
  }
  return "";
}

// Runs a shell command; its output (stdout and stderr) goes to `output` when given.
int shell(const std::string& command, std::string* output = nullptr) {
  const std::string full = command + " 2>&1";
  FILE* pipe = ::popen(full.c_str(), "r");
  if (pipe == nullptr) return -1;
  std::array<char, 512> buffer{};
  std::string text;
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) text += buffer.data();
  const int status = ::pclose(pipe);
  if (output != nullptr) *output = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The test's own network: a switch namespace holding a bridge, and one namespace per host with
// a veth pair to the bridge and an address of 10.<a>.<b>.0/24 (chosen from this process id so
// that two test processes never share a subnet). Removed by the destructor, also when a test
// fails; deleting a namespace deletes its interfaces.
class TestNetwork {
 public:
  explicit TestNetwork(int hosts) {
    const int id = static_cast<int>(::getpid() % 60000);
    prefix_ = "dnmpc" + std::to_string(id);
    subnet_ = "10." + std::to_string(100 + id / 250 % 150) + "." + std::to_string(id % 250);
    switch_ = prefix_ + "sw";
    std::string output;
    if (shell("ip netns add " + switch_, &output) != 0) {
      problem_ =
          "cannot create a network namespace ('ip netns add' said: " + output +
          "). This test puts every agent on a host of its own and needs root with CAP_SYS_ADMIN "
          "and CAP_NET_ADMIN (as CI runs it); it cannot pass without them";
      return;
    }
    created_.push_back(switch_);
    require("ip -n " + switch_ + " link add br0 type bridge");
    require("ip -n " + switch_ + " link set br0 up");
    for (int host = 0; host < hosts && problem_.empty(); ++host) {
      const std::string ns = prefix_ + "h" + std::to_string(host);
      const std::string port = "p" + std::to_string(host);
      require("ip netns add " + ns);
      created_.push_back(ns);
      require("ip -n " + ns + " link set lo up");
      require("ip -n " + switch_ + " link add " + port + " type veth peer name eth0 netns " + ns);
      require("ip -n " + switch_ + " link set " + port + " master br0 up");
      require("ip -n " + ns + " addr add " + address(host) + "/24 dev eth0");
      require("ip -n " + ns + " link set eth0 up");
      namespaces_.push_back(ns);
    }
  }
  ~TestNetwork() {
    for (auto it = created_.rbegin(); it != created_.rend(); ++it) shell("ip netns del " + *it);
  }
  TestNetwork(const TestNetwork&) = delete;
  TestNetwork& operator=(const TestNetwork&) = delete;

  // Empty when the network is up; otherwise what failed.
  const std::string& problem() const { return problem_; }
  const std::string& hostNamespace(int host) const { return namespaces_.at(host); }
  std::string address(int host) const { return subnet_ + "." + std::to_string(10 + host); }
  std::string addresses() const {
    std::string list;
    for (std::size_t host = 0; host < namespaces_.size(); ++host) {
      list += (host == 0 ? "" : ",") + address(static_cast<int>(host));
    }
    return list;
  }

  // nftables inside a host's namespace: `rule` (e.g. "drop", "numgen random mod 100 < 20
  // drop") applied to every packet in and out of its eth0, in table `table`.
  void addRule(int host, const std::string& table, const std::string& rule) {
    const std::string nft = "ip netns exec " + hostNamespace(host) + " nft ";
    require(nft + "add table inet " + table);
    require(nft + "'add chain inet " + table + " in { type filter hook input priority 0; }'");
    require(nft + "'add chain inet " + table + " out { type filter hook output priority 0; }'");
    require(nft + "'add rule inet " + table + " in iifname eth0 " + rule + "'");
    require(nft + "'add rule inet " + table + " out oifname eth0 " + rule + "'");
  }
  void removeTable(int host, const std::string& table) {
    require("ip netns exec " + hostNamespace(host) + " nft delete table inet " + table);
  }

 private:
  void require(const std::string& command) {
    if (!problem_.empty()) return;
    std::string output;
    if (shell(command, &output) != 0) problem_ = "'" + command + "' failed: " + output;
  }

  std::string prefix_;
  std::string subnet_;
  std::string switch_;
  std::vector<std::string> created_;
  std::vector<std::string> namespaces_;
  std::string problem_;
};

class NamespaceTest : public ::testing::Test {
 protected:
  static std::string root() {
    static const std::string path = [] {
      const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                        ("dnmpc_namespace_" + std::to_string(::getpid()));
      std::filesystem::remove_all(dir);
      return dir.string();
    }();
    std::filesystem::create_directories(path);  // again after a repeat's tear-down
    return path;
  }
  static void TearDownTestSuite() {
    if (!::testing::UnitTest::GetInstance()->Failed()) std::filesystem::remove_all(root());
  }

  // The in-process closed loop's run directory for a scenario file.
  static std::string inProcessRun(const std::string& scenario_path) {
    ClosedLoopOptions options;
    options.run_directory = scenario_path + ".in_process";
    runClosedLoop(loadScenarioFile(scenario_path), options);
    return options.run_directory;
  }

  static std::string writeScenario(const std::string& name, double duration_s) {
    ScenarioSettings scenario = loadScenarioFile(testing::sourcePath("scenarios/paper_weak.yaml"));
    scenario.duration_s = duration_s;
    const std::string path = root() + "/" + name + ".yaml";
    std::ofstream(path) << scenarioToYaml(scenario);
    return path;
  }

  // A program of the project run as container/entrypoint.sh runs it, inside host `host`'s
  // namespace, with the environment a container of container/compose.yaml gets.
  // With `discovery_server`, host 0 (the recorder) is the discovery server and every other
  // host its client (DNMPC_DISCOVERY, DNMPC_SERVER_ADDRESS; the entrypoint then ignores
  // DNMPC_PEERS).
  static std::unique_ptr<ChildProcess> startOnHost(const TestNetwork& network, int host,
                                                   const std::string& program,
                                                   const std::vector<std::string>& arguments,
                                                   const std::string& log_path,
                                                   bool discovery_server = false) {
    ChildSpec spec;
    spec.name = program + " on host " + std::to_string(host);
    spec.argv = {ipProgram(),
                 "netns",
                 "exec",
                 network.hostNamespace(host),
                 testing::sourcePath("container/entrypoint.sh"),
                 program};
    spec.argv.insert(spec.argv.end(), arguments.begin(), arguments.end());
    spec.environment = {
        "DNMPC_BIN_DIR=" + std::filesystem::path(DNMPC_AGENT_PATH).parent_path().string(),
        "DNMPC_ADDRESS=" + network.address(host), "DNMPC_PEERS=" + network.addresses(),
        "DNMPC_PROFILE_OUT=" + log_path + ".profile.xml",
        // Whatever the caller's environment says, the profile is the entrypoint's.
        "FASTRTPS_DEFAULT_PROFILES_FILE="};
    if (discovery_server) {
      spec.environment.push_back(std::string("DNMPC_DISCOVERY=") +
                                 (host == 0 ? "server" : "client"));
      spec.environment.push_back("DNMPC_SERVER_ADDRESS=" + network.address(0));
    }
    spec.output_path = log_path;
    return std::make_unique<ChildProcess>(spec);
  }

  // The scenario's keystore split into one directory per host as dnmpc-keys export writes
  // them: host 0 the recorder's, host N agent N's. Returns the directories by host.
  static std::vector<std::string> hostKeystores(const std::string& scenario_path,
                                                const std::string& name) {
    const std::string keystore = root() + "/" + name + "_keystore";
    KeystoreOptions options;
    options.quiet = true;
    createKeystore(keystore, keystoreIdentities(loadScenarioFile(scenario_path)), options);
    std::vector<std::string> hosts;
    for (int host = 0; host <= 5; ++host) {
      hosts.push_back(root() + "/" + name + "_host_" + std::to_string(host));
      exportHostKeystore(keystore, hosts.back(),
                         {host == 0 ? std::string(kRecorderIdentity) : agentIdentity(host)});
    }
    return hosts;
  }

  // The recorder on host 0, agents 1..5 on hosts 1..5; `mode` lockstep (the recorder is the
  // clock) or realtime.
  // In real time the agents start at `start_unix_ns` (0: the leader picks the start).
  // Off loopback DDS Security is required: each host gets its own of `keystores` (by host,
  // hostKeystores), or, when there are none, --insecure.
  static std::vector<std::unique_ptr<ChildProcess>> startFleet(
      const TestNetwork& network, const std::string& scenario_path, const std::string& run,
      bool lockstep, std::int64_t start_unix_ns = 0, bool discovery_server = false,
      const std::vector<std::string>& keystores = {}) {
    const std::vector<std::string> common = {"--scenario",
                                             scenario_path,
                                             "--domain",
                                             std::to_string(testing::testDomainId()),
                                             "--partition",
                                             testing::testPartition(),
                                             "--discovery-timeout-s",
                                             "60"};
    auto security = [&](int host) {
      return keystores.empty() ? std::vector<std::string>{"--insecure"}
                               : std::vector<std::string>{"--keystore", keystores.at(host)};
    };
    std::vector<std::unique_ptr<ChildProcess>> fleet;
    std::vector<std::string> record = {"--out", run};
    record.insert(record.end(), common.begin(), common.end());
    const std::vector<std::string> recorder_security = security(0);
    record.insert(record.end(), recorder_security.begin(), recorder_security.end());
    if (lockstep) record.push_back("--clock");
    fleet.push_back(
        startOnHost(network, 0, "record", record, run + ".record.log", discovery_server));
    for (int id = 1; id <= 5; ++id) {
      std::vector<std::string> agent = {"--id", std::to_string(id), "--mode",
                                        lockstep ? "lockstep" : "realtime"};
      agent.insert(agent.end(), common.begin(), common.end());
      const std::vector<std::string> agent_security = security(id);
      agent.insert(agent.end(), agent_security.begin(), agent_security.end());
      if (!lockstep) agent.push_back("--wait-for-recorder");
      if (start_unix_ns != 0) {
        agent.insert(agent.end(), {"--start-at-unix-ns", std::to_string(start_unix_ns)});
      }
      fleet.push_back(startOnHost(network, id, "agent", agent,
                                  run + ".agent_" + std::to_string(id) + ".log", discovery_server));
    }
    return fleet;
  }

  static void expectAllExitCleanly(std::vector<std::unique_ptr<ChildProcess>>& fleet,
                                   const std::string& run) {
    for (std::size_t i = 0; i < fleet.size(); ++i) {
      ASSERT_TRUE(fleet[i]->waitFor(std::chrono::minutes(3))) << fleet[i]->name() << " hangs";
      const std::string log =
          i == 0 ? run + ".record.log" : run + ".agent_" + std::to_string(i) + ".log";
      EXPECT_EQ(fleet[i]->exitCode().value_or(-1), 0)
          << fleet[i]->name() << " " << fleet[i]->statusText() << ":\n"
          << tailOfFile(log, 20);
    }
  }
};

// Each host's profile names its own address alone and every host as a peer; the programs
// found each other through those profiles only (unicast on the test subnet), each with DDS
// Security from its host's own keystore directory (dnmpc-keys export: its identity, the
// agents' certificates, no CA key), and the lockstep run is the in-process run's bytes.
TEST_F(NamespaceTest, AFleetOnSixHostsWritesTheInProcessRunsBytes) {
  TestNetwork network(6);
  ASSERT_TRUE(network.problem().empty()) << network.problem();
  const std::string scenario_path = writeScenario("paper_3s", 3.0);
  const std::string in_process = inProcessRun(scenario_path);
  const std::string run = root() + "/lockstep";
  const std::vector<std::string> keystores = hostKeystores(scenario_path, "lockstep");
  EXPECT_FALSE(std::filesystem::exists(keystores[3] + "/private"));
  EXPECT_FALSE(std::filesystem::exists(keystores[3] + "/agent_2/key.pem"));
  EXPECT_TRUE(std::filesystem::exists(keystores[3] + "/agent_2/cert.pem"));
  EXPECT_FALSE(std::filesystem::exists(keystores[0] + "/agent_2"));
  auto fleet = startFleet(network, scenario_path, run, true, 0, false, keystores);
  expectAllExitCleanly(fleet, run);
  for (int id = 1; id <= 5; ++id) {
    EXPECT_EQ(readFile(run + ".agent_" + std::to_string(id) + ".log").find("WITHOUT DDS Security"),
              std::string::npos);
  }

  for (const char* file :
       {"trajectories.csv", "packets.csv", "plans.csv", "neighbour_plans.csv"}) {
    EXPECT_EQ(readFile(run + "/" + file), readFile(in_process + "/" + file)) << file;
  }
  const std::map<std::string, std::string> summary = readSummary(run);
  EXPECT_EQ(summary.at("records"), "150");
  EXPECT_EQ(summary.at("agents_lost"), "[]");
  RecordProperty("discovery_s", summary.at("discovery_s"));
  const std::string profile = readFile(run + ".agent_3.log.profile.xml");
  EXPECT_NE(profile.find("<address>" + network.address(3) + "</address>"), std::string::npos);
  EXPECT_NE(profile.find("<address>" + network.address(5) + "</address>"), std::string::npos);
  EXPECT_EQ(profile.find("127.0.0.1"), std::string::npos) << profile;
}

// The same hosts with the recorder's host as the discovery server and the others its clients
// (the entrypoint's DNMPC_DISCOVERY): the agents find each other through the server alone, and
// the lockstep run is still the in-process run's bytes. Without keystores, with --insecure:
// every program says at its start that it runs without DDS Security off loopback.
TEST_F(NamespaceTest, AFleetDiscoveringThroughTheRecordersHostWritesTheSameBytes) {
  TestNetwork network(6);
  ASSERT_TRUE(network.problem().empty()) << network.problem();
  const std::string scenario_path = writeScenario("paper_2s_server", 2.0);
  const std::string in_process = inProcessRun(scenario_path);
  const std::string run = root() + "/lockstep_server";
  auto fleet = startFleet(network, scenario_path, run, true, 0, true);
  expectAllExitCleanly(fleet, run);
  for (const char* file :
       {"trajectories.csv", "packets.csv", "plans.csv", "neighbour_plans.csv"}) {
    EXPECT_EQ(readFile(run + "/" + file), readFile(in_process + "/" + file)) << file;
  }
  EXPECT_EQ(readSummary(run).at("agents_lost"), "[]");
  const std::string client = readFile(run + ".agent_4.log.profile.xml");
  EXPECT_NE(client.find("<discoveryProtocol>CLIENT</discoveryProtocol>"), std::string::npos);
  EXPECT_NE(client.find("<address>" + network.address(0) + "</address>"), std::string::npos);
  EXPECT_EQ(client.find("<initialPeersList>"), std::string::npos) << client;
  EXPECT_NE(readFile(run + ".record.log.profile.xml")
                .find("<discoveryProtocol>SERVER</discoveryProtocol>"),
            std::string::npos);
  for (const std::string& log : {std::string(".record.log"), std::string(".agent_1.log"),
                                 std::string(".agent_5.log")}) {
    EXPECT_NE(readFile(run + log).find("runs WITHOUT DDS Security (--insecure): the Fast DDS "
                                       "profile"),
              std::string::npos)
        << log;
  }
}

// Real time, 20 s: agent 3's link loses 20 % of the packets each way all run long, agent 2's
// link is cut from 6 s to 11 s of the run. Every agent flies the whole run; the agents that
// hear agent 2 accept none of its plans while it is cut off and accept them again after; the
// recorder has every step of every agent except agent 2's during the cut (its step logs of
// that time are kept by its writer and may arrive afterwards, or be lost with the participant
// when the cut outlasts the 5 s lease).
TEST_F(NamespaceTest, PacketLossAndALinkCutLeaveTheAgentsRunningAndShowInPackets) {
  TestNetwork network(6);
  ASSERT_TRUE(network.problem().empty()) << network.problem();
  const double duration_s = 20.0;
  const std::string scenario_path = writeScenario("paper_20s", duration_s);
  const double sample_time_s = loadScenarioFile(scenario_path).horizon.sample_time_s;
  const std::string run = root() + "/faults";
  network.addRule(3, "dnmpc_loss", "numgen random mod 100 < 20 drop");
  ASSERT_TRUE(network.problem().empty()) << network.problem();
  // The run starts 5 s from now (discovery on these links takes about a second); agent 2's
  // link is cut from 6 s to 11 s of the run.
  const std::int64_t start_ns = unixNow_ns() + 5'000'000'000;
  auto fleet = startFleet(network, scenario_path, run, false, start_ns);
  auto at_run_time = [&](double t_s) {
    std::this_thread::sleep_for(
        std::chrono::nanoseconds(start_ns + static_cast<std::int64_t>(t_s * 1e9) - unixNow_ns()));
  };
  at_run_time(6.0);
  const std::int64_t cut_ns = unixNow_ns();
  network.addRule(2, "dnmpc_cut", "drop");
  at_run_time(11.0);
  network.removeTable(2, "dnmpc_cut");
  const std::int64_t restored_ns = unixNow_ns();
  ASSERT_TRUE(network.problem().empty()) << network.problem();
  expectAllExitCleanly(fleet, run);

  const std::map<std::string, std::string> summary = readSummary(run);
  const double cut_s = static_cast<double>(cut_ns - start_ns) * 1e-9;
  const double restored_s = static_cast<double>(restored_ns - start_ns) * 1e-9;
  RecordProperty("cut_s", std::to_string(cut_s));
  RecordProperty("restored_s", std::to_string(restored_s));
  ASSERT_GT(cut_s, 2.0);
  ASSERT_LT(restored_s, duration_s - 4.0);

  // Every agent's steps: all of them, but agent 2's around the cut.
  const std::string trajectories = run + "/trajectories.csv";
  const int trajectory_agent = columnIndex(trajectories, "agent");
  const int trajectory_t = columnIndex(trajectories, "t_s");
  std::map<int, std::set<long>> steps;
  for (const auto& row : readCsv(trajectories)) {
    steps[std::stoi(row.at(trajectory_agent))].insert(
        std::lround(std::stod(row.at(trajectory_t)) / sample_time_s));
  }
  const std::string daemon = run + "/daemon.csv";
  const int daemon_agent = columnIndex(daemon, "agent");
  const int skipped_before = columnIndex(daemon, "skipped_before");
  std::map<int, long> skipped;
  for (const auto& row : readCsv(daemon)) {
    skipped[std::stoi(row.at(daemon_agent))] += std::stol(row.at(skipped_before));
  }
  const long expected = std::lround(duration_s / sample_time_s);
  for (int id = 1; id <= 5; ++id) {
    if (id == 2) continue;
    EXPECT_EQ(static_cast<long>(steps[id].size()) + skipped[id], expected) << "agent " << id;
  }
  // Agent 2's missing steps lie in the cut (plus the lease after it); it flew to the end.
  ASSERT_FALSE(steps[2].empty());
  EXPECT_EQ(*steps[2].rbegin(), expected - 1);
  long missing_outside_cut = 0;
  for (long step = 0; step < expected; ++step) {
    const double t = static_cast<double>(step) * sample_time_s;
    if (steps[2].count(step) == 0 && (t < cut_s - 0.5 || t > restored_s + 6.0)) {
      ++missing_outside_cut;
    }
  }
  EXPECT_LE(missing_outside_cut, skipped[2]);
  RecordProperty("agent_2_steps_recorded", std::to_string(steps[2].size()));

  // packets.csv: agent 2's plans, accepted by the agents that hear it (1, 3, 4), before the
  // cut and after it but never inside it; agent 3's lossy link still delivers its plans.
  const std::string packets = run + "/packets.csv";
  const int event_column = columnIndex(packets, "event");
  const int origin_column = columnIndex(packets, "origin");
  const int agent_column = columnIndex(packets, "agent");
  const int t_column = columnIndex(packets, "t_s");
  const int reason_column = columnIndex(packets, "reason");
  int before = 0;
  int during = 0;
  int after = 0;
  int dropped_of_2 = 0;
  std::map<std::string, int> drop_reasons_of_2;
  int accepted_of_3 = 0;
  for (const auto& row : readCsv(packets)) {
    const std::string& event = row.at(event_column);
    const int origin = std::stoi(row.at(origin_column));
    const double t = std::stod(row.at(t_column));
    if (origin == 3 && event == "accepted") ++accepted_of_3;
    if (origin != 2 || std::stoi(row.at(agent_column)) == 2) continue;
    if (event == "dropped") {
      ++dropped_of_2;
      const std::string& reason = row.at(reason_column);
      ++drop_reasons_of_2[reason.substr(0, reason.find(':'))];
    }
    if (event != "accepted") continue;
    if (t < cut_s) ++before;
    // A plan sent just before the cut may still come out of a receiver's delay queue.
    if (t > cut_s + 1.0 && t < restored_s) ++during;
    if (t > restored_s) ++after;
  }
  EXPECT_GT(before, 0);
  EXPECT_EQ(during, 0);
  EXPECT_GT(after, 0);
  EXPECT_GT(accepted_of_3, 0);
  RecordProperty(
      "plans_of_2_accepted_before_during_after",
      std::to_string(before) + "/" + std::to_string(during) + "/" + std::to_string(after));
  std::string reasons;
  for (const auto& [reason, count] : drop_reasons_of_2) {
    reasons += reason + " " + std::to_string(count) + "; ";
  }
  RecordProperty("plans_of_2_dropped", std::to_string(dropped_of_2) + " (" + reasons + ")");
  RecordProperty("plans_of_3_accepted", std::to_string(accepted_of_3));
  RecordProperty("agents_lost", summary.at("agents_lost"));
}

}  // namespace
}  // namespace dnmpc
