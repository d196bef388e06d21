// Multi-process scenario tests: dnmpc-agent daemons and dnmpc-record over real Fast DDS on
// loopback (a test domain, a fresh partition per run), asserted on the recorded run
// directories, never on the programs' output. The reference is the in-process closed loop
// (runClosedLoop) of the same scenario: a lockstep DDS run must write the same bytes.
// Durations are short (a few seconds of simulated time) to keep the suite fast.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "agent/agent_core.h"
#include "agent/closed_loop.h"
#include "agent/daemon_protocol.h"
#include "common/analysis/run_metrics.h"
#include "common/core/vehicle_model.h"
#include "common/dds/endpoints.h"
#include "common/dds/security.h"
#include "common/graph/formation.h"
#include "common/settings/scenario_graph.h"
#include "common/settings/scenario_yaml.h"
#include "tests/common/dds/dds_test_support.h"
#include "tests/common/dds/process_inspection.h"
#include "tests/support/run_files.h"
#include "tests/tools/launch/plain_dds_driver.h"
#include "tests/tools/launch/plain_dds_intruder.h"
#include "tests/tools/launch/plain_dds_loopback.h"
#include "tools/keys/keystore.h"
#include "tools/launch/child_process.h"
#include "tools/scenario/scenario_generator.h"

namespace dnmpc {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

// The count an agent's log prints just before `label` on its "done:" line ("done: 60 steps, 0
// overruns, 0 delivery timeouts, 3 ticks dropped"); fails the test when the line is missing.
std::uint64_t countBefore(const std::string& agent_log, const std::string& label) {
  const std::size_t done = agent_log.rfind("done: ");
  const std::size_t at = done == std::string::npos ? done : agent_log.find(label, done);
  if (at == std::string::npos) {
    ADD_FAILURE() << "no \"done:\" line with '" << label << "' in the agent's log:\n" << agent_log;
    return 0;
  }
  const std::size_t start = agent_log.rfind(' ', at - 1) + 1;
  return std::stoull(agent_log.substr(start, at - start));
}

using testing::columnIndex;
using testing::readCsv;
using testing::readFile;
using testing::readSummary;

// Fastrtps files in /dev/shm that appeared and that no process holds: leftovers.
std::set<std::string> leftoverSharedMemory(const std::set<std::string>& before) {
  const std::set<std::string> in_use = testing::sharedMemoryInUseByAnyProcess();
  std::set<std::string> leftovers;
  for (const std::string& name : testing::sharedMemoryEntries()) {
    if (before.count(name) == 0 && in_use.count(name) == 0 &&
        name.find("fastrtps") != std::string::npos) {
      leftovers.insert(name);
    }
  }
  return leftovers;
}

class MultiProcessTest : public ::testing::Test {
 protected:
  static std::string root() {
    static const std::string path = [] {
      const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                        ("dnmpc_multi_process_" + std::to_string(::getpid()));
      std::filesystem::remove_all(dir);
      std::filesystem::create_directories(dir);
      return dir.string();
    }();
    return path;
  }

  // The run directories stay for inspection when a test failed.
  static void TearDownTestSuite() {
    if (!::testing::UnitTest::GetInstance()->Failed()) std::filesystem::remove_all(root());
  }

  // paper_weak.yaml with another duration, written where the processes can read it.
  static std::string writeScenario(const std::string& name, double duration_s,
                                   ScenarioSettings* settings = nullptr) {
    ScenarioSettings scenario = loadScenarioFile(testing::sourcePath("scenarios/paper_weak.yaml"));
    scenario.duration_s = duration_s;
    const std::string path = root() + "/" + name + ".yaml";
    std::ofstream(path) << scenarioToYaml(scenario);
    if (settings != nullptr) *settings = scenario;
    return path;
  }

  // crossing.yaml for 3 s with every disturbance of the simulation: section: wind, gusts,
  // sensor noise, mass and damping mismatch, thrust saturation.
  static ScenarioSettings disturbedCrossing(std::uint64_t seed) {
    ScenarioSettings scenario = loadScenarioFile(testing::sourcePath("scenarios/crossing.yaml"));
    scenario.duration_s = 3.0;
    scenario.simulation.substeps = 4;
    scenario.simulation.wind_force_n = Vector2(0.2, -0.1);
    scenario.simulation.gust_force_n = 0.5;
    scenario.simulation.position_noise_m = 0.05;
    scenario.simulation.velocity_noise_mps = 0.02;
    scenario.simulation.mass_factor = 1.2;
    scenario.simulation.damping_factor = 0.9;
    scenario.simulation.thrust_limit_n = 5.0;
    scenario.simulation.seed = seed;
    return scenario;
  }

  // crossing.yaml (four independent agents, all-to-all) in collision mode "constraints", where
  // the daemons carry their vehicle states on dnmpc/vehicle_state (AgentCore::sense), with
  // another duration.
  static std::string writeConstraintCrossing(const std::string& name, double duration_s,
                                             ScenarioSettings* settings = nullptr) {
    ScenarioSettings scenario = loadScenarioFile(testing::sourcePath("scenarios/crossing.yaml"));
    scenario.collision.mode = CollisionMode::kConstraints;
    scenario.duration_s = duration_s;
    const std::string path = root() + "/" + name + ".yaml";
    std::ofstream(path) << scenarioToYaml(scenario);
    if (settings != nullptr) *settings = scenario;
    return path;
  }

  // A fresh partition per run: a run never sees the participants of an earlier one.
  static std::string freshPartition() {
    static int runs = 0;
    return testing::testPartition() + "_" + std::to_string(++runs);
  }

  static std::string domain() { return std::to_string(testing::testDomainId()); }

  // The in-process closed loop's run directory for a scenario file (computed once per file).
  static std::string reference(const std::string& scenario_path) {
    static std::map<std::string, std::string> done;
    auto found = done.find(scenario_path);
    if (found != done.end()) return found->second;
    const std::string directory = scenario_path + ".in_process";
    ClosedLoopOptions options;
    options.run_directory = directory;
    runClosedLoop(loadScenarioFile(scenario_path), options);
    done[scenario_path] = directory;
    return directory;
  }

  static std::unique_ptr<ChildProcess> startRecorder(const std::string& scenario_path,
                                                     const std::string& out_dir,
                                                     const std::string& partition, bool clock,
                                                     const std::vector<std::string>& extra = {}) {
    ChildSpec spec;
    spec.name = "recorder";
    spec.argv = {DNMPC_RECORD_PATH,
                 "--scenario",
                 scenario_path,
                 "--out",
                 out_dir,
                 "--domain",
                 domain(),
                 "--partition",
                 partition,
                 "--discovery-timeout-s",
                 "90"};
    if (clock) spec.argv.push_back("--clock");
    spec.argv.insert(spec.argv.end(), extra.begin(), extra.end());
    spec.output_path = out_dir + ".record.log";
    return std::make_unique<ChildProcess>(spec);
  }

  static std::unique_ptr<ChildProcess> startAgent(const std::string& scenario_path, int id,
                                                  const std::string& partition,
                                                  const std::string& log_path,
                                                  const std::vector<std::string>& extra = {}) {
    ChildSpec spec;
    spec.name = "agent " + std::to_string(id);
    spec.argv = {DNMPC_AGENT_PATH,
                 "--scenario",
                 scenario_path,
                 "--id",
                 std::to_string(id),
                 "--domain",
                 domain(),
                 "--partition",
                 partition,
                 "--discovery-timeout-s",
                 "90"};
    spec.argv.insert(spec.argv.end(), extra.begin(), extra.end());
    spec.output_path = log_path;
    return std::make_unique<ChildProcess>(spec);
  }

  // dnmpc-launch in multi-process mode; returns its exit code.
  static int launch(const std::string& scenario_path, const std::string& out_dir,
                    const std::vector<std::string>& extra = {}) {
    ChildSpec spec;
    spec.name = "dnmpc-launch";
    spec.argv = {DNMPC_LAUNCH_PATH, scenario_path, "--out",  out_dir,       "--quiet",
                 "--no-report",     "--domain",    domain(), "--partition", freshPartition()};
    spec.argv.insert(spec.argv.end(), extra.begin(), extra.end());
    spec.output_path = out_dir + ".launch.log";
    ChildProcess process(spec);
    EXPECT_TRUE(process.waitFor(std::chrono::minutes(5))) << "dnmpc-launch did not end";
    return process.exitCode().value_or(-1);
  }

  // dnmpc-launch in the given partition, returned once the recorder has the first step (null if
  // it ended or took over 2 minutes): a participant of the test that joins then never stands
  // in for an agent's endpoint in the daemons' wait for their peers.
  static std::unique_ptr<ChildProcess> launchUnderWay(const std::string& scenario_path,
                                                      const std::string& run,
                                                      const std::string& partition,
                                                      const std::vector<std::string>& extra = {}) {
    ChildSpec spec;
    spec.name = "dnmpc-launch";
    spec.argv = {DNMPC_LAUNCH_PATH, scenario_path, "--out",  run,           "--quiet",
                 "--no-report",     "--domain",    domain(), "--partition", partition};
    spec.argv.insert(spec.argv.end(), extra.begin(), extra.end());
    spec.output_path = run + ".launch.log";
    auto launcher = std::make_unique<ChildProcess>(spec);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
    while (rowsPerAgent(run)[1] < 1) {
      if (std::chrono::steady_clock::now() > deadline || !launcher->running()) return nullptr;
      std::this_thread::sleep_for(milliseconds(20));
    }
    return launcher;
  }

  // Rows of trajectories.csv per agent id.
  // Agent 3 killed during a run and started again (defined with the tests that use it).
  static std::string runWithAgent3Restarted(
      const std::string& scenario_path, const std::string& run, bool clock,
      const std::vector<std::string>& flags, int kill_after,
      const std::function<std::unique_ptr<ChildProcess>(const std::string& partition,
                                                        const std::string& log)>& restart);

  // Real time: per agent, the steps recorded plus those it said it skipped (daemon.csv
  // skipped_before); checks that each record's skipped_before is the gap before it and that
  // trajectories.csv has a row for every record. Agents in `restarted` are left out (the gap
  // of a dead process is not a skip).
  static std::map<int, int> stepsAccountedFor(const std::string& directory,
                                              const std::set<int>& restarted = {}) {
    const std::string daemon = directory + "/daemon.csv";
    const int agent = columnIndex(daemon, "agent");
    const int step = columnIndex(daemon, "step");
    const int skipped = columnIndex(daemon, "skipped_before");
    std::map<int, int> steps;
    std::map<int, int> records;
    std::map<int, long> previous;
    for (const auto& row : readCsv(daemon)) {
      const int id = std::stoi(row.at(agent));
      if (restarted.count(id) > 0) continue;
      const long n = std::stol(row.at(step));
      const int gap = std::stoi(row.at(skipped));
      const auto last = previous.find(id);
      EXPECT_EQ(n - (last == previous.end() ? -1 : last->second) - 1, gap)
          << "agent " << id << " step " << n;
      previous[id] = n;
      steps[id] += 1 + gap;
      ++records[id];
    }
    std::map<int, int> rows = rowsPerAgent(directory);
    for (int id : restarted) rows.erase(id);
    EXPECT_EQ(records, rows);
    return steps;
  }

  static std::map<int, int> rowsPerAgent(const std::string& directory) {
    std::map<int, int> rows;
    // Polled while the recorder creates the file: no header yet is no rows yet.
    const std::string path = directory + "/trajectories.csv";
    const int agent = columnIndex(path, "agent", false);
    if (agent < 0) return rows;
    for (const auto& row : readCsv(path)) ++rows[std::stoi(row.at(agent))];
    return rows;
  }
};

// The recorded outcome of the paper scenario: bounds and separation, from trajectories.csv.
void expectPhysicalOutcome(const ScenarioSettings& scenario, const std::string& directory) {
  std::map<std::string, std::vector<std::vector<double>>> by_time;
  double worst_input = 0.0;
  double worst_yaw_rate = 0.0;
  const std::string path = directory + "/trajectories.csv";
  const int t = columnIndex(path, "t_s");
  const int x = columnIndex(path, "x_m");
  const int y = columnIndex(path, "y_m");
  const int omega = columnIndex(path, "omega_radps");
  const int u_right = columnIndex(path, "u_right_n");
  const int u_left = columnIndex(path, "u_left_n");
  for (const auto& row : readCsv(path)) {
    worst_input = std::max(
        {worst_input, std::abs(std::stod(row.at(u_right))), std::abs(std::stod(row.at(u_left)))});
    worst_yaw_rate = std::max(worst_yaw_rate, std::abs(std::stod(row.at(omega))));
    by_time[row.at(t)].push_back({std::stod(row.at(x)), std::stod(row.at(y))});
  }
  double separation_m = 1e300;
  for (const auto& [time, agents] : by_time) {
    for (std::size_t i = 0; i < agents.size(); ++i) {
      for (std::size_t j = i + 1; j < agents.size(); ++j) {
        separation_m = std::min(
            separation_m, std::hypot(agents[i][0] - agents[j][0], agents[i][1] - agents[j][1]));
      }
    }
  }
  EXPECT_LE(worst_input, scenario.constraints.max_thrust_n + 1e-6);
  EXPECT_LE(worst_yaw_rate, scenario.constraints.max_yaw_rate_radps + 1e-6);
  EXPECT_GT(separation_m, scenario.collision.safety_radius_m);
  ::testing::Test::RecordProperty("min_separation_m", std::to_string(separation_m));
}

int fallbackCount(const std::string& directory) {
  int fallbacks = 0;
  const int column = columnIndex(directory + "/steps.csv", "fallback");
  for (const auto& row : readCsv(directory + "/steps.csv")) fallbacks += std::stoi(row.at(column));
  return fallbacks;
}

// steps.csv without its wall-clock columns (solve_ms, codec_fit_ms, step_cpu_ms).
std::vector<std::vector<std::string>> deterministicStepColumns(const std::string& directory) {
  const std::string path = directory + "/steps.csv";
  std::vector<std::vector<std::string>> rows = readCsv(path);
  const int wall_clock[] = {columnIndex(path, "solve_ms"), columnIndex(path, "codec_fit_ms"),
                            columnIndex(path, "step_cpu_ms")};
  for (auto& row : rows) {
    for (int column : wall_clock) row.at(column).clear();
  }
  return rows;
}

TEST_F(MultiProcessTest, PaperScenarioAsFiveProcessesGivesTheInProcessRun) {
  ScenarioSettings scenario;
  const std::string scenario_path = writeScenario("paper_2s", 2.0, &scenario);
  const std::string in_process = reference(scenario_path);
  const std::set<std::string> shm_before = testing::sharedMemoryEntries();
  const std::string run = root() + "/launch_lockstep";
  ASSERT_EQ(launch(scenario_path, run), 0) << readFile(run + ".launch.log");

  // Every agent has every step, and the deterministic files are the in-process run's bytes.
  EXPECT_EQ(rowsPerAgent(run), (std::map<int, int>{{1, 20}, {2, 20}, {3, 20}, {4, 20}, {5, 20}}));
  for (const char* file :
       {"trajectories.csv", "packets.csv", "plans.csv", "neighbour_plans.csv"}) {
    EXPECT_EQ(readFile(run + "/" + file), readFile(in_process + "/" + file)) << file;
  }
  // The beliefs came across the DDS step log: at the logged step 10 (1 s, after every first
  // delay) each agent lists each of its in-neighbours (A4 hears A2, A5 hears A3, the triangle
  // each other).
  const std::string beliefs = run + "/neighbour_plans.csv";
  const int stamp = testing::columnIndex(beliefs, "stamp_s");
  const int agent = testing::columnIndex(beliefs, "agent");
  const int neighbour = testing::columnIndex(beliefs, "neighbour");
  std::set<std::pair<int, int>> heard;
  for (const auto& row : readCsv(beliefs)) {
    if (std::stod(row[stamp]) == 1.0) {
      heard.insert({std::stoi(row[agent]), std::stoi(row[neighbour])});
    }
  }
  EXPECT_EQ(heard, (std::set<std::pair<int, int>>{
                       {1, 2}, {1, 3}, {2, 1}, {2, 3}, {3, 1}, {3, 2}, {4, 2}, {5, 3}}));
  EXPECT_EQ(deterministicStepColumns(run), deterministicStepColumns(in_process));
  EXPECT_EQ(fallbackCount(run), fallbackCount(in_process));
  EXPECT_EQ(readFile(run + "/scenario.yaml"), readFile(in_process + "/scenario.yaml"));
  expectPhysicalOutcome(scenario, run);

  const std::map<std::string, std::string> summary = readSummary(run);
  EXPECT_EQ(summary.at("records"), "100");
  EXPECT_EQ(summary.at("agents_lost"), "[]");
  RecordProperty("discovery_together_s", summary.at("discovery_s"));
  RecordProperty("lockstep_wall_s_per_sim_s", summary.at("wall_s_per_sim_s"));
  // Clean shutdown leaves nothing in /dev/shm (the loopback profile is UDP only).
  EXPECT_TRUE(leftoverSharedMemory(shm_before).empty());
}

// Sensed states travel between the processes: with the sensing path active, a lockstep run is
// still the in-process run's bytes (the core uses only states stamped before each step, so
// arrival order cannot matter, and every state of step n has arrived before an agent takes
// tick n + 1 in: the tick lists it).
// Eight processes that sense each other on two cores: a faster agent's state of a step is
// often taken (and consumed by the core) before the tick that waits for it. No wait may miss
// it: every agent ends with 0 delivery timeouts, and the run is the in-process run's bytes.
TEST_F(MultiProcessTest, EightAgentsSensingEachOtherNeverWaitForAStateTheyHave) {
  ScenarioSettings scenario = loadScenarioFile(testing::sourcePath("scenarios/crossing8.yaml"));
  ASSERT_TRUE(AgentCore::sensingEnabled(scenario));
  scenario.duration_s = 4.0;
  const std::string scenario_path = root() + "/crossing8_4s.yaml";
  std::ofstream(scenario_path) << scenarioToYaml(scenario);
  const std::string in_process = reference(scenario_path);
  const std::string run = root() + "/crossing8_lockstep";
  ASSERT_EQ(launch(scenario_path, run), 0) << readFile(run + ".launch.log");
  for (const char* file : {"trajectories.csv", "packets.csv", "plans.csv"}) {
    EXPECT_EQ(readFile(run + "/" + file), readFile(in_process + "/" + file)) << file;
  }
  for (const AgentSettings& agent : scenario.agents) {
    const std::string agent_log =
        readFile(run + "/logs/agent_" + std::to_string(agent.id) + ".log");
    EXPECT_EQ(countBefore(agent_log, " delivery timeouts"), 0u) << agent_log;
  }
}

// A plant that is not the model: wind, gusts, sensor noise (also in the states the others
// sense), mass and damping off, a thrust limit, RK4 substeps. Its draws are keyed by (seed,
// agent, step), so four processes fly the in-process run's bytes.
// The vehicles in their own process (dnmpc-launch --simulator: dnmpc-sim, every agent with
// --external-vehicle), with wind, gusts, sensor noise, mass and damping mismatch and saturation:
// the true states dnmpc-sim records are the in-process loop's, and the agents decided exactly
// as there (same packets, same plans) from the measurements it sent them.
TEST_F(MultiProcessTest, TheSimulatorProcessFliesTheDisturbedPlantAsTheInProcessLoop) {
  const ScenarioSettings scenario = disturbedCrossing(7);
  const std::string scenario_path = root() + "/crossing_disturbed_sim_3s.yaml";
  std::ofstream(scenario_path) << scenarioToYaml(scenario);
  const std::string in_process = reference(scenario_path);
  const std::string run = root() + "/crossing_disturbed_sim";
  ASSERT_EQ(launch(scenario_path, run, {"--simulator"}), 0) << readFile(run + ".launch.log");
  for (const char* file : {"packets.csv", "plans.csv"}) {
    EXPECT_EQ(readFile(run + "/" + file), readFile(in_process + "/" + file)) << file;
  }
  // simulator.csv: t_s, agent, true state, input as trajectories.csv has them, then the hold.
  const auto truth = readCsv(in_process + "/trajectories.csv");
  const auto simulated = readCsv(run + "/simulator.csv");
  ASSERT_EQ(simulated.size(), truth.size());
  ASSERT_EQ(truth.size(), 4u * 30u);
  const int commands = columnIndex(run + "/simulator.csv", "commands");
  const int held = columnIndex(run + "/simulator.csv", "held");
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_EQ(std::vector<std::string>(simulated[i].begin(), simulated[i].begin() + 10), truth[i])
        << "row " << i;
    EXPECT_EQ(simulated[i].at(commands), "1") << "row " << i;
    EXPECT_EQ(simulated[i].at(held), "0") << "row " << i;
  }
  // The agents recorded what they measured: the noisy states, not the true ones.
  EXPECT_NE(readFile(run + "/trajectories.csv"), readFile(in_process + "/trajectories.csv"));
  // Every vehicle was commanded every step: the watchdog (0.5 s by default) never stopped one.
  const std::string sim_log = readFile(run + "/logs/sim.log");
  EXPECT_NE(sim_log.find("0 command timeouts, 0 watchdog stops"), std::string::npos) << sim_log;
}

// A vehicle driver written in the test with the plain Fast DDS API (plain_dds_driver.h) stands
// in for agent 3's vehicle: it sends the measurement of each step, integrates the command that
// comes back (the controller's model, which the default plant is) and sends the next. The run
// is the in-process run's bytes; every command is for its step, answers that step's measurement
// and names the plan the agent sent in it; the not-finite measurements the driver slips in are
// dropped and counted, and change nothing.
TEST_F(MultiProcessTest, ADriverWrittenWithPlainDdsControlsAnAgentsVehicle) {
  const std::string scenario_path = writeScenario("paper_2s", 2.0);
  const ScenarioSettings scenario = loadScenarioFile(scenario_path);
  const std::string in_process = reference(scenario_path);
  const std::string run = root() + "/driver";
  const std::string partition = freshPartition();
  // Vehicle 3's topics travel in its own partition under the run's (vehicle-interface.md).
  testing::PlainDdsDriver driver(testing::testDomainId(), partition + "/vehicle_3");
  auto recorder = startRecorder(scenario_path, run, partition, true);
  std::vector<std::unique_ptr<ChildProcess>> agents;
  for (int id = 1; id <= 5; ++id) {
    std::vector<std::string> extra;
    if (id == 3) extra = {"--external-vehicle"};
    agents.push_back(startAgent(scenario_path, id, partition,
                                run + ".agent_" + std::to_string(id) + ".log", extra));
  }
  const AgentSettings& agent3 = agentById(scenario, 3);
  const VehicleModel model(agent3.vehicle, scenario.horizon.sample_time_s);
  const std::int64_t period_ns = 100'000'000;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  while (driver.measurementReaders() < 1 || driver.commandWriters() < 1) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "agent 3 never matched the driver";
    std::this_thread::sleep_for(milliseconds(10));
  }
  auto measure = [&](std::int64_t stamp_ns, const State& x) {
    dnmpc_idl::VehicleMeasurement bad;  // not finite: to be dropped
    bad.agent_id(3);
    bad.stamp_ns(stamp_ns);
    bad.state().x_m(std::numeric_limits<double>::quiet_NaN());
    EXPECT_TRUE(driver.writeMeasurement(bad));
    dnmpc_idl::VehicleMeasurement measurement;
    measurement.agent_id(3);
    measurement.stamp_ns(stamp_ns);
    measurement.state().x_m(x(kX));
    measurement.state().vx_mps(x(kVx));
    measurement.state().y_m(x(kY));
    measurement.state().vy_mps(x(kVy));
    measurement.state().theta_rad(x(kTheta));
    measurement.state().omega_radps(x(kOmega));
    EXPECT_TRUE(driver.writeMeasurement(measurement));
  };
  State x = agent3.initial_state;
  measure(0, x);
  std::vector<dnmpc_idl::VehicleCommand> received;
  while (recorder->running()) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline + std::chrono::minutes(1));
    for (const dnmpc_idl::VehicleCommand& command : driver.takeCommands(milliseconds(50))) {
      const std::int64_t step_ns = static_cast<std::int64_t>(received.size()) * period_ns;
      EXPECT_EQ(command.agent_id(), 3);
      EXPECT_EQ(command.stamp_ns(), step_ns);
      EXPECT_EQ(command.measurement_stamp_ns(), step_ns);
      EXPECT_EQ(command.apply_at_ns(), step_ns);  // lockstep: no computing time
      received.push_back(command);
      Input u;
      u << command.input().right_thrust_n(), command.input().left_thrust_n();
      x = model.step(x, u);
      measure(step_ns + period_ns, x);
    }
  }
  ASSERT_TRUE(recorder->waitFor(std::chrono::minutes(1)));
  ASSERT_EQ(recorder->exitCode(), 0) << readFile(run + ".record.log");
  for (auto& agent : agents) {
    ASSERT_TRUE(agent->waitFor(std::chrono::minutes(1)));
    EXPECT_EQ(agent->exitCode(), 0);
  }
  EXPECT_EQ(readFile(run + "/trajectories.csv"), readFile(in_process + "/trajectories.csv"));
  ASSERT_EQ(received.size(), 20u);
  // Each command names the plan agent 3 sent at its step.
  const std::string packets = run + "/packets.csv";
  const int event = columnIndex(packets, "event");
  const int agent = columnIndex(packets, "agent");
  const int origin = columnIndex(packets, "origin");
  const int sequence = columnIndex(packets, "sequence");
  const int t = columnIndex(packets, "t_s");
  std::map<long, std::uint64_t> sent;  // step -> sequence
  for (const auto& row : readCsv(packets)) {
    if (row.at(event) == "sent" && row.at(agent) == "3" && row.at(origin) == "3") {
      sent[std::lround(std::stod(row.at(t)) * 10.0)] = std::stoull(row.at(sequence));
    }
  }
  for (std::size_t k = 0; k < received.size(); ++k) {
    EXPECT_EQ(received[k].plan_sequence(), sent.at(static_cast<long>(k))) << "step " << k;
  }
  const std::string log = readFile(run + ".agent_3.log");
  EXPECT_NE(log.find("0 stale measurements, 20 measurements dropped"), std::string::npos) << log;
}

// The driver template (examples/driver/, dnmpc-driver-example, the plain Fast DDS API) flies
// agent 3's vehicle in a secured 5-agent lockstep run, authenticated as driver_3 of the run's
// keystore; its stand-in plant is the model, so the run is the in-process run's bytes. Every
// command it received was taken (20, one per step), it wrote the 21 measurements of steps 0 to
// 20, and agent 3 planned from each on time.
TEST_F(MultiProcessTest, TheDriverTemplateFliesAVehicleOfASecuredFiveAgentRun) {
  const std::string scenario_path = writeScenario("paper_2s", 2.0);
  const ScenarioSettings scenario = loadScenarioFile(scenario_path);
  const std::string in_process = reference(scenario_path);
  const std::string run = root() + "/driver_template";
  const std::string keystore = root() + "/driver_template_keystore";
  KeystoreOptions keys;
  keys.quiet = true;
  createKeystore(keystore, keystoreIdentities(scenario), keys);
  const std::string partition = freshPartition();
  const std::vector<std::string> secured = {"--keystore", keystore};
  auto recorder = startRecorder(scenario_path, run, partition, true, secured);
  std::vector<std::unique_ptr<ChildProcess>> agents;
  for (int id = 1; id <= 5; ++id) {
    std::vector<std::string> extra = secured;
    if (id == 3) extra.push_back("--external-vehicle");
    agents.push_back(startAgent(scenario_path, id, partition,
                                run + ".agent_" + std::to_string(id) + ".log", extra));
  }
  const State& x0 = agentById(scenario, 3).initial_state;
  std::string initial;
  for (int i = 0; i < kStateSize; ++i) {
    char value[40];
    std::snprintf(value, sizeof value, "%.17g", x0(i));
    initial += (i == 0 ? "" : ",") + std::string(value);
  }
  ChildSpec spec;
  spec.name = "driver template";
  spec.argv = {DNMPC_DRIVER_EXAMPLE_PATH, "--vehicle", "3", "--domain", domain(),
               "--partition", partition, "--keystore", keystore, "--initial-state=" + initial,
               "--sample-time-s", "0.1", "--discovery-timeout-s", "90"};
  spec.output_path = run + ".driver.log";
  ChildProcess driver(spec);
  ASSERT_TRUE(recorder->waitFor(std::chrono::minutes(3)));
  ASSERT_EQ(recorder->exitCode(), 0) << readFile(run + ".record.log");
  for (auto& agent : agents) {
    ASSERT_TRUE(agent->waitFor(std::chrono::minutes(1)));
    EXPECT_EQ(agent->exitCode(), 0);
  }
  ASSERT_TRUE(driver.waitFor(std::chrono::seconds(30))) << readFile(run + ".driver.log");
  EXPECT_EQ(driver.exitCode(), 0) << readFile(run + ".driver.log");
  EXPECT_EQ(readFile(run + "/trajectories.csv"), readFile(in_process + "/trajectories.csv"));
  const std::string driver_log = readFile(run + ".driver.log");
  EXPECT_NE(driver_log.find("done: 21 measurements written, 20 commands taken, 0 dropped"),
            std::string::npos)
      << driver_log;
  const std::string log = readFile(run + ".agent_3.log");
  EXPECT_NE(log.find("0 stale measurements, 0 measurements dropped"), std::string::npos) << log;
  EXPECT_EQ(countBefore(log, " delivery timeouts"), 0u) << log;
}

TEST_F(MultiProcessTest, ADisturbedPlantFliesTheSameInFourProcessesAsInOne) {
  ScenarioSettings scenario = disturbedCrossing(5);
  scenario.collision.mode = CollisionMode::kConstraints;
  const std::string scenario_path = root() + "/crossing_disturbed_3s.yaml";
  std::ofstream(scenario_path) << scenarioToYaml(scenario);
  const std::string in_process = reference(scenario_path);
  const std::string run = root() + "/crossing_disturbed_lockstep";
  ASSERT_EQ(launch(scenario_path, run), 0) << readFile(run + ".launch.log");
  EXPECT_EQ(rowsPerAgent(run), (std::map<int, int>{{1, 30}, {2, 30}, {3, 30}, {4, 30}}));
  for (const char* file : {"trajectories.csv", "packets.csv", "plans.csv"}) {
    EXPECT_EQ(readFile(run + "/" + file), readFile(in_process + "/" + file)) << file;
  }
  // And the plant did differ from the model: the undisturbed run flies otherwise.
  ScenarioSettings undisturbed = scenario;
  undisturbed.simulation = SimulationSettings{};
  const std::string undisturbed_path = root() + "/crossing_undisturbed_3s.yaml";
  std::ofstream(undisturbed_path) << scenarioToYaml(undisturbed);
  EXPECT_NE(readFile(reference(undisturbed_path) + "/trajectories.csv"),
            readFile(in_process + "/trajectories.csv"));
}

TEST_F(MultiProcessTest, ConstraintModeCrossingAsFourProcessesGivesTheInProcessRun) {
  ScenarioSettings scenario;
  const std::string scenario_path =
      writeConstraintCrossing("crossing_constraints_3s", 3.0, &scenario);
  ASSERT_TRUE(AgentCore::sensingEnabled(scenario));
  const std::string in_process = reference(scenario_path);
  const std::string run = root() + "/crossing_constraints_lockstep";
  ASSERT_EQ(launch(scenario_path, run), 0) << readFile(run + ".launch.log");

  EXPECT_EQ(rowsPerAgent(run), (std::map<int, int>{{1, 30}, {2, 30}, {3, 30}, {4, 30}}));
  for (const char* file : {"trajectories.csv", "packets.csv", "plans.csv"}) {
    EXPECT_EQ(readFile(run + "/" + file), readFile(in_process + "/" + file)) << file;
  }
  EXPECT_EQ(deterministicStepColumns(run), deterministicStepColumns(in_process));
  EXPECT_EQ(readSummary(run).at("agents_lost"), "[]");
  for (int id = 1; id <= 4; ++id) {
    const std::string agent_log = readFile(run + "/logs/agent_" + std::to_string(id) + ".log");
    EXPECT_NE(agent_log.find("0 delivery timeouts"), std::string::npos) << agent_log;
    // Every state of the other three agents' 30 steps arrived, none was dropped.
    EXPECT_NE(agent_log.find("vehicle states: 90 from others, 0 sensing drops, 0 queue drops, "
                             "0 not written"),
              std::string::npos)
        << agent_log;
  }
}

// Vehicle states of an unknown agent and non-finite states, injected into a lockstep run by
// a participant of the test: every daemon counts and drops them, none crashes, and the run
// is still the in-process run's bytes.
TEST_F(MultiProcessTest, BadVehicleStatesAreDroppedAndTheRunIsUnchanged) {
  const std::string scenario_path = writeConstraintCrossing("crossing_constraints_3s", 3.0);
  const std::string in_process = reference(scenario_path);
  const std::string run = root() + "/crossing_bad_states";
  const std::string partition = freshPartition();
  ParticipantOptions options;
  options.domain_id = testing::testDomainId();
  options.name = "dnmpc_bad_states@" + partition;
  options.partition = partition;
  DdsParticipant injector(options);  // the loopback-only QoS built in code

  std::unique_ptr<ChildProcess> started = launchUnderWay(scenario_path, run, partition);
  ASSERT_TRUE(started) << readFile(run + ".launch.log");
  ChildProcess& launcher = *started;
  DdsWriter<VehicleStateSample> writer(injector);
  int written = 0;
  for (std::int64_t stamp_ns = 0; launcher.running(); stamp_ns += 100'000'000) {
    if (writer.matchedReaderCount() < 4) {
      std::this_thread::sleep_for(milliseconds(5));
      continue;
    }
    VehicleStateSample unknown;
    unknown.agent_id = 99;
    unknown.stamp_ns = stamp_ns;
    unknown.state << 0.0, 0.0, 0.0, 0.0, 0.0, 0.0;  // on the crossing's centre
    VehicleStateSample not_finite;
    not_finite.agent_id = 2;
    not_finite.stamp_ns = stamp_ns + 1;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    not_finite.state << nan, 0.0, nan, 0.0, 0.0, 0.0;
    VehicleStateSample infinite = not_finite;
    infinite.agent_id = 3;
    infinite.state << 1.0, 0.0, 1.0, 0.0, std::numeric_limits<double>::infinity(), 0.0;
    for (const VehicleStateSample& bad : {unknown, not_finite, infinite}) {
      if (writer.write(bad)) ++written;
    }
    std::this_thread::sleep_for(milliseconds(20));
  }
  ASSERT_TRUE(launcher.waitFor(std::chrono::minutes(3))) << "dnmpc-launch did not end";
  ASSERT_EQ(launcher.exitCode(), 0) << readFile(run + ".launch.log");
  ASSERT_GT(written, 0) << "the run ended before the injector's writer matched";

  EXPECT_EQ(rowsPerAgent(run), (std::map<int, int>{{1, 30}, {2, 30}, {3, 30}, {4, 30}}));
  EXPECT_EQ(readFile(run + "/trajectories.csv"), readFile(in_process + "/trajectories.csv"));
  EXPECT_EQ(readFile(run + "/packets.csv"), readFile(in_process + "/packets.csv"));
  // Every daemon counted drops (agents 2 and 3 ignore the states stamped with their own id).
  for (int id = 1; id <= 4; ++id) {
    const std::string agent_log = readFile(run + "/logs/agent_" + std::to_string(id) + ".log");
    const std::size_t at = agent_log.find(" from others, ");
    ASSERT_NE(at, std::string::npos) << agent_log;
    EXPECT_GT(std::stoull(agent_log.substr(at + 14)), 0u) << agent_log;  // sensing drops
  }
  RecordProperty("bad_vehicle_states_written", std::to_string(written));
}

// The hostile-participant table of issue 11, replayed against a running five-agent lockstep
// formation by an outsider written with the plain Fast DDS API (PlainDdsIntruder): copies of
// genuine plans forged into a leader plan 400 m away with a high sequence number, a stamp of
// INT64_MIN, a stamp an hour ahead, weights of 3e38, a payload of 100 000 floats, and clock
// ticks far ahead of the run. Every one is dropped (logged with its reason; the oversize plan is
// refused by the bounded type before it is sent), no agent exits, every step is recorded, and the trajectories are
// the in-process run's bytes: nothing changed them.
// The premise of the stubborn-reader attack below: a reader of the plain API whose KEEP_ALL
// history has room for one sample, never taken, leaves a reliable writer's later samples
// unacknowledged (so a writer waiting for acknowledgements would wait in vain).
TEST(PlainDdsIntruder, StubbornReadersNeverAcknowledge) {
  DdsParticipant participant(testing::testParticipantOptions("acknowledged_writer"));
  DdsWriter<StepDone> writer(participant);
  testing::PlainDdsIntruder intruder(testing::testDomainId(), testing::testPartition());
  intruder.addStubbornReaders();
  ASSERT_EQ(writer.waitForMatchedReaders(1, testing::kDiscoveryTimeout), 1);
  for (std::uint64_t step = 0; step < 3; ++step) ASSERT_TRUE(writer.write(StepDone{1, step, 0, 0}));
  EXPECT_FALSE(writer.waitForAcknowledgments(std::chrono::seconds(1)));
}

TEST_F(MultiProcessTest, HostileParticipantChangesNothingAndEveryAttackIsDropped) {
  const std::string scenario_path = writeScenario("paper_6s", 6.0);
  const std::string in_process = reference(scenario_path);
  const std::string run = root() + "/hostile";
  const std::string partition = freshPartition();
  std::unique_ptr<ChildProcess> started = launchUnderWay(scenario_path, run, partition);
  ASSERT_TRUE(started) << readFile(run + ".launch.log");
  ChildProcess& launcher = *started;
  testing::PlainDdsIntruder intruder(testing::testDomainId(), partition);
  // Readers that never acknowledge, on every topic: lockstep once waited 10 s per step for them.
  intruder.addStubbornReaders();
  int stubborn_matches = 0;
  constexpr std::uint64_t kForged = 1'000'000;  // above any genuine sequence number
  const std::int64_t hour_ns = 3'600'000'000'000LL;
  int rounds = 0;
  int written = 0;
  int oversize_written = 0;
  int ticks = 0;
  int requests = 0;
  while (launcher.running() && rounds < 8) {
    std::this_thread::sleep_for(milliseconds(50));
    const auto leader = intruder.newestDirectPlan(1);
    const auto a2 = intruder.newestDirectPlan(2);
    const auto a3 = intruder.newestDirectPlan(3);
    stubborn_matches = std::max(stubborn_matches, intruder.stubbornMatches());
    if (!leader || !a2 || !a3 || intruder.planReaders() < 5) continue;
    ++rounds;
    const std::uint64_t base = kForged * static_cast<std::uint64_t>(rounds);
    // The leader 400 m east: the network codec's output bias of x (payload 13 H + 0, H = 6).
    dnmpc_idl::TrajectoryPacket far = *leader;
    far.sequence_number(base + far.sequence_number());
    far.payload().at(78) += 400.0f;
    // Agent 2's plan stamped at the beginning of time, and an hour ahead.
    dnmpc_idl::TrajectoryPacket ancient = *a2;
    ancient.sequence_number(base + 1 + ancient.sequence_number());
    ancient.stamp_ns(std::numeric_limits<std::int64_t>::min());
    dnmpc_idl::TrajectoryPacket future = *a2;
    future.sequence_number(base + 2 + future.sequence_number());
    future.stamp_ns(future.stamp_ns() + hour_ns);
    // Agent 3's plan with every weight at 3e38.
    dnmpc_idl::TrajectoryPacket huge = *a3;
    huge.sequence_number(base + 3 + huge.sequence_number());
    for (float& w : huge.payload()) w = 3e38f;
    // Agent 2's plan with 100 000 floats (400 kB): beyond the type's bound (idl/dnmpc.idl).
    dnmpc_idl::TrajectoryPacket oversize = *a2;
    oversize.sequence_number(base + 4 + oversize.sequence_number());
    oversize.payload().assign(100'000, 1.0f);
    for (const auto& forged : {far, ancient, future, huge}) written += intruder.writePlan(forged) ? 1 : 0;
    oversize_written += intruder.writePlan(oversize) ? 1 : 0;
    if (intruder.tickReaders() >= 5) {
      dnmpc_idl::ClockTick ahead;
      ahead.step(100'000 + rounds);
      ahead.stamp_ns(static_cast<std::int64_t>(ahead.step()) * 100'000'000LL);
      ticks += intruder.writeTick(ahead) ? 1 : 0;
    }
    if (intruder.missionRequestReaders() >= 1) {
      // Mission requests the fleet cannot take (a valid one an unsecured leader would take:
      // docs/operations.md): not finite, other agents, an old id, another speed.
      dnmpc_idl::MissionRequest request;
      dnmpc_idl::MissionMessage& m = request.mission();
      m.leader_id(1);
      m.cruise_speed_mps(3.0);
      m.mission_id(1);
      m.agent_ids({1, 2, 3, 4, 5});
      dnmpc_idl::Point2 point;
      point.x_m(40.0);
      point.y_m(0.0);
      m.waypoints({point});
      m.formation_offsets(std::vector<dnmpc_idl::Point2>(5, point));
      switch (rounds % 4) {
        case 0: m.waypoints()[0].x_m(std::numeric_limits<double>::quiet_NaN()); break;
        case 1: m.agent_ids({1, 2, 3, 4, 9}); break;
        case 2: m.mission_id(0); break;
        default: m.cruise_speed_mps(9.0); break;
      }
      requests += intruder.writeMissionRequest(request) ? 1 : 0;
    }
  }
  ASSERT_TRUE(launcher.waitFor(std::chrono::minutes(3))) << "dnmpc-launch did not end";
  ASSERT_EQ(launcher.exitCode(), 0) << readFile(run + ".launch.log");
  ASSERT_GT(written, 0) << "the run ended before the intruder matched";
  // The IDL's bounded type cannot serialise the oversize plan: the intruder's own writer
  // refuses it (a stranger with an unbounded type is refused by the readers instead:
  // tests/common/dds/endpoints_test.cc).
  EXPECT_EQ(oversize_written, 0);
  ASSERT_GT(ticks, 0) << "the run ended before the intruder's tick writer matched";

  EXPECT_EQ(rowsPerAgent(run), (std::map<int, int>{{1, 60}, {2, 60}, {3, 60}, {4, 60}, {5, 60}}));
  EXPECT_EQ(readFile(run + "/trajectories.csv"), readFile(in_process + "/trajectories.csv"));
  // The leader refused every mission request, named why, and the mission never changed.
  ASSERT_GT(requests, 0) << "the run ended before the intruder's request writer matched";
  const std::string leader_log = readFile(run + "/logs/agent_1.log");
  EXPECT_NE(leader_log.find("refused: "), std::string::npos) << leader_log;
  EXPECT_EQ(leader_log.find("taken up"), std::string::npos) << leader_log;
  EXPECT_EQ(readCsv(run + "/missions.csv").size(), 1u);
  // Every forged packet that reached an agent was dropped, with the reason of its attack.
  const std::string path = run + "/packets.csv";
  const int kind = columnIndex(path, "event");
  const int sequence = columnIndex(path, "sequence");
  const int reason = columnIndex(path, "reason");
  std::map<std::string, int> forged_reasons;
  for (const auto& row : readCsv(path)) {
    if (std::stoull(row.at(sequence)) < kForged) continue;
    EXPECT_EQ(row.at(kind), "dropped") << "a forged packet was " << row.at(kind);
    const std::string why = row.at(reason);
    forged_reasons[why.substr(0, why.find(':'))] += 1;
  }
  EXPECT_GT(forged_reasons["bad_stamp"], 0);
  EXPECT_GT(forged_reasons["implausible"], 0);
  // No oversize plan reached an agent (decoded, it would be dropped as "malformed: payload").
  EXPECT_EQ(forged_reasons.count("malformed"), 0u);
  for (const auto& [why, count] : forged_reasons) {
    RecordProperty("forged_dropped_" + why, std::to_string(count));
  }
  // The stubborn readers matched the agents' and the clock's writers (5 agents' plans and
  // logs, the clock's ticks, ...), and delayed no step: no agent waited for a delivery in vain.
  EXPECT_GE(stubborn_matches, 5 + 1 + 5);
  // Every agent dropped and counted the intruder's ticks, and none exited early.
  for (int id = 1; id <= 5; ++id) {
    const std::string agent_log = readFile(run + "/logs/agent_" + std::to_string(id) + ".log");
    EXPECT_GT(countBefore(agent_log, " ticks dropped"), 0u) << agent_log;
    EXPECT_EQ(countBefore(agent_log, " delivery timeouts"), 0u) << agent_log;
  }
}

// DDS Security (dnmpc-launch --secure: a keystore made for the run): the secured lockstep run
// is byte for byte the unsecured one and the in-process loop.
TEST_F(MultiProcessTest, SecuredLockstepRunIsByteIdenticalToTheUnsecuredOne) {
  const std::string scenario_path = writeScenario("paper_2s", 2.0);
  const std::string secured = root() + "/secured";
  const std::string plain = root() + "/unsecured";
  ASSERT_EQ(launch(scenario_path, secured, {"--secure"}), 0) << readFile(secured + ".launch.log");
  ASSERT_EQ(launch(scenario_path, plain), 0) << readFile(plain + ".launch.log");
  EXPECT_NE(readFile(secured + ".launch.log").find("DDS Security keystore for the run"),
            std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(secured + "/keystore/agent_1/cert.pem"));
  for (const char* file : {"trajectories.csv", "packets.csv", "plans.csv"}) {
    const std::string bytes = readFile(secured + "/" + file);
    EXPECT_GT(bytes.size(), 100u) << file;
    EXPECT_EQ(bytes, readFile(plain + "/" + file)) << file;
  }
  EXPECT_EQ(readFile(secured + "/trajectories.csv"),
            readFile(reference(scenario_path) + "/trajectories.csv"));
}

// The outsider of the hostile test (plain Fast DDS, no certificate) against a secured run:
// it matches no endpoint, so it reads no plan and its forged plans and ticks reach nobody; the
// run is the in-process run's bytes.
TEST_F(MultiProcessTest, AnOutsiderWithoutACertificateReadsNothingAndChangesNothing) {
  const std::string scenario_path = writeScenario("paper_4s", 4.0);
  const std::string in_process = reference(scenario_path);
  const std::string run = root() + "/secured_hostile";
  const std::string partition = freshPartition();
  std::unique_ptr<ChildProcess> started =
      launchUnderWay(scenario_path, run, partition, {"--secure"});
  ASSERT_TRUE(started) << readFile(run + ".launch.log");
  ChildProcess& launcher = *started;
  testing::PlainDdsIntruder intruder(testing::testDomainId(), partition);
  int attempts = 0;
  bool heard = false;
  while (launcher.running()) {
    std::this_thread::sleep_for(milliseconds(50));
    for (int id = 1; id <= 5; ++id) heard = heard || intruder.newestDirectPlan(id).has_value();
    // A plan as an outsider with the IDL would forge it: the leader 400 m away.
    dnmpc_idl::TrajectoryPacket forged;
    forged.origin_id(1);
    forged.sender_id(1);
    forged.sequence_number(1'000'000 + static_cast<std::uint64_t>(attempts));
    forged.codec_id(2);
    forged.horizon_steps(1);
    forged.sample_time_s(0.1);
    forged.payload().assign(12, 400.0f);
    intruder.writePlan(forged);
    dnmpc_idl::ClockTick ahead;
    ahead.step(100'000 + static_cast<std::uint64_t>(attempts));
    intruder.writeTick(ahead);
    ++attempts;
  }
  ASSERT_TRUE(launcher.waitFor(std::chrono::minutes(3)));
  ASSERT_EQ(launcher.exitCode(), 0) << readFile(run + ".launch.log");
  ASSERT_GT(attempts, 10);
  EXPECT_FALSE(heard);
  EXPECT_EQ(intruder.planReaders(), 1);  // its own plan reader alone
  EXPECT_EQ(intruder.tickReaders(), 0);
  EXPECT_EQ(readFile(run + "/trajectories.csv"), readFile(in_process + "/trajectories.csv"));
  const std::string path = run + "/packets.csv";
  const int sequence = columnIndex(path, "sequence");
  for (const auto& row : readCsv(path)) EXPECT_LT(std::stoull(row.at(sequence)), 1'000'000u);
  RecordProperty("outsider_attempts", std::to_string(attempts));
}

// Origin authenticity (agent/plan_signature.h): an insider with a valid certificate (agent
// 3's identity, as a stolen or misused agent key would give) copies the leader's signed plans
// off the wire and sends them altered, as the leader (sender 1) and as agent 2's relay copy
// (sender 2, hop 1); DDS lets it write plans (agent 3 may), the receivers drop every one and
// the run is the in-process run's bytes. A forgery that reached a receiver within the stamp
// window is dropped by the signature check; one the insider read or wrote too late (a loaded
// machine: CI ran it beside another test) is dropped by the cheaper stamp check before it, and
// then it must really be older than the window.
TEST_F(MultiProcessTest, ACertifiedAgentCannotSpeakForAnotherNorAlterARelayedPlan) {
  const std::string scenario_path = writeScenario("paper_4s", 4.0);
  const std::string in_process = reference(scenario_path);
  const std::string keystore = root() + "/insider_keystore";
  KeystoreOptions keys;
  keys.quiet = true;
  createKeystore(keystore, keystoreIdentities(loadScenarioFile(scenario_path)), keys);
  const std::string run = root() + "/insider";
  const std::string partition = freshPartition();
  std::unique_ptr<ChildProcess> started =
      launchUnderWay(scenario_path, run, partition, {"--keystore", keystore});
  ASSERT_TRUE(started) << readFile(run + ".launch.log");
  ChildProcess& launcher = *started;
  eprosima::fastdds::dds::DomainParticipantQos secured;
  applySecurity(keystoreFiles(keystore, agentIdentity(3)), &secured);
  std::vector<std::pair<std::string, std::string>> properties;
  for (const auto& property : secured.properties().properties()) {
    properties.emplace_back(property.name(), property.value());
  }
  testing::PlainDdsIntruder insider(testing::testDomainId(), partition, properties);
  constexpr std::uint64_t kForged = 1'000'000;
  int written = 0;
  std::uint64_t forged_up_to = 0;  // each leader plan is forged once, as soon as it is read
  while (launcher.running()) {
    std::this_thread::sleep_for(milliseconds(5));
    const auto leader = insider.newestDirectPlan(1);
    if (!leader || leader->signature().empty()) continue;
    if (leader->sequence_number() <= forged_up_to) continue;
    forged_up_to = leader->sequence_number();
    dnmpc_idl::TrajectoryPacket as_leader = *leader;  // the leader's signature, another plan
    as_leader.sequence_number(kForged + as_leader.sequence_number());
    as_leader.payload().at(78) += 40.0f;
    dnmpc_idl::TrajectoryPacket as_relay = *leader;  // agent 2's relay copy, altered
    as_relay.sender_id(2);
    as_relay.hop_count(1);
    as_relay.sequence_number(kForged + 1 + as_relay.sequence_number());
    as_relay.payload().at(79) += 40.0f;
    dnmpc_idl::TrajectoryPacket unsigned_claim = *leader;  // no signature at all
    unsigned_claim.sequence_number(kForged + 2 + unsigned_claim.sequence_number());
    unsigned_claim.signature().clear();
    for (const auto& forged : {as_leader, as_relay, unsigned_claim}) {
      written += insider.writePlan(forged) ? 1 : 0;
    }
  }
  ASSERT_TRUE(launcher.waitFor(std::chrono::minutes(3)));
  ASSERT_EQ(launcher.exitCode(), 0) << readFile(run + ".launch.log");
  ASSERT_GT(written, 0) << "the insider never read a signed leader plan";
  EXPECT_EQ(insider.tickReaders(), 0);  // its permissions give it no clock writer
  EXPECT_EQ(readFile(run + "/trajectories.csv"), readFile(in_process + "/trajectories.csv"));
  const std::string path = run + "/packets.csv";
  const int kind = columnIndex(path, "event");
  const int sequence = columnIndex(path, "sequence");
  const int reason = columnIndex(path, "reason");
  const int agent = columnIndex(path, "agent");
  const int age = columnIndex(path, "age_s");
  const double window_s = loadScenarioFile(scenario_path).delay.loss_threshold_s;
  int bad_signatures = 0;
  int stale = 0;
  for (const auto& row : readCsv(path)) {
    if (std::stoull(row.at(sequence)) < kForged) continue;
    EXPECT_EQ(row.at(kind), "dropped");
    if (row.at(reason) == "bad_stamp") {
      EXPECT_GT(std::stod(row.at(age)), window_s) << "at agent " << row.at(agent);
      ++stale;
      continue;
    }
    // The leader drops every copy of its own origin before any signature check.
    const std::string expected = row.at(agent) == "1" ? "own_plan" : "bad_signature";
    EXPECT_EQ(row.at(reason), expected) << "at agent " << row.at(agent);
    bad_signatures += row.at(reason) == "bad_signature" ? 1 : 0;
  }
  EXPECT_GT(bad_signatures, 0);
  RecordProperty("insider_forgeries_dropped", std::to_string(bad_signatures));
  RecordProperty("insider_forgeries_too_late", std::to_string(stale));
}

// A live mission change (dnmpc-mission) to a lockstep fleet under way: from the triangle to a
// line abreast and onto new waypoints. The leader takes it up from where it is, the followers
// follow, missions.csv records when; no pair comes inside R_min, and from 15 s after the change
// the followers' RMS error from their new slots is within the sync threshold
// (common/analysis/run_metrics.h)
// (10 s after it is docs/operations.md's figure, recorded here as a property).
// A file the fleet cannot take (other agents) is refused with its reason and nothing is sent.
TEST_F(MultiProcessTest, AMissionChangedMidRunIsTakenUpByTheWholeFleet) {
  ScenarioSettings scenario;
  constexpr double kDurationS = 30.0;
  const std::string scenario_path = writeScenario("paper_30s", kDurationS, &scenario);
  ScenarioSettings line = scenario;
  // A new heading at once (about 28 degrees left), then straight to the end of the run: the
  // leader flies from where it is to the first waypoint, so it lies far ahead, nearly in line
  // with the second, and wherever the leader is when the mission arrives the path has no
  // second turn within the run (an earlier version's turned again 17 s after the change, inside
  // the settling window when the mission came late).
  line.mission.waypoints_m = {Vector2(600.0, 320.0), Vector2(900.0, 480.0)};
  const std::map<int, Vector2> abreast = {{1, Vector2(0.0, 0.0)},   {2, Vector2(0.0, 12.0)},
                                          {3, Vector2(0.0, -12.0)}, {4, Vector2(0.0, 24.0)},
                                          {5, Vector2(0.0, -24.0)}};
  for (AgentSettings& agent : line.agents) agent.formation_offset_m = abreast.at(agent.id);
  const std::string line_path = root() + "/paper_line.yaml";
  std::ofstream(line_path) << scenarioToYaml(line);
  ScenarioSettings other_agents = line;
  other_agents.agents.pop_back();
  const std::string other_path = root() + "/paper_four.yaml";
  std::ofstream(other_path) << scenarioToYaml(other_agents);

  const std::string run = root() + "/mission_change";
  const std::string partition = freshPartition();
  std::unique_ptr<ChildProcess> started = launchUnderWay(scenario_path, run, partition);
  ASSERT_TRUE(started) << readFile(run + ".launch.log");
  auto missionTool = [&](const std::string& path, const std::string& log) {
    ChildSpec spec;
    spec.name = "dnmpc-mission";
    spec.argv = {DNMPC_MISSION_PATH, "--scenario", path,        "--domain",
                 domain(),           "--partition", partition, "--timeout-s", "60"};
    spec.output_path = log;
    ChildProcess tool(spec);
    EXPECT_TRUE(tool.waitFor(std::chrono::minutes(2)));
    return tool.exitCode().value_or(-1);
  };
  EXPECT_EQ(missionTool(other_path, run + ".refused.log"), 2);
  EXPECT_NE(readFile(run + ".refused.log").find("agents: not the fleet's"), std::string::npos)
      << readFile(run + ".refused.log");
  ASSERT_EQ(missionTool(line_path, run + ".mission.log"), 0) << readFile(run + ".mission.log");
  ASSERT_TRUE(started->waitFor(std::chrono::minutes(3)));
  ASSERT_EQ(started->exitCode(), 0) << readFile(run + ".launch.log");

  // missions.csv: the scenario's mission at 0, then mission 1 (the refused file sent nothing).
  const auto missions = readCsv(run + "/missions.csv");
  ASSERT_EQ(missions.size(), 2u) << readFile(run + "/missions.csv");
  EXPECT_EQ(missions[0].at(1), "0");
  EXPECT_EQ(missions[1].at(1), "1");
  const double change_s = std::stod(missions[1].at(0));
  EXPECT_GT(change_s, 0.0);
  ASSERT_LT(change_s, kDurationS - 15.0)
      << "the mission took effect too late in the run to see the fleet settle";
  for (int id = 2; id <= 5; ++id) {
    EXPECT_NE(readFile(run + "/logs/agent_" + std::to_string(id) + ".log")
                  .find("mission 1 from the leader"),
              std::string::npos)
        << id;
  }
  // Positions per step and agent from trajectories.csv.
  const std::string path = run + "/trajectories.csv";
  const int t = columnIndex(path, "t_s");
  const int agent = columnIndex(path, "agent");
  const int x = columnIndex(path, "x_m");
  std::map<long, std::map<int, State>> states;
  for (const auto& row : readCsv(path)) {
    State s;
    for (int i = 0; i < kStateSize; ++i) s(i) = std::stod(row.at(x + i));
    states[std::lround(std::stod(row.at(t)) * 10.0)][std::stoi(row.at(agent))] = s;
  }
  ASSERT_EQ(states.size(), static_cast<std::size_t>(kDurationS * 10));
  const double r_min = scenario.collision.safety_radius_m;
  const double sync_m = MetricsOptions{}.sync_threshold_m;
  double worst_after_settling_m = 0.0;
  double worst_10s_after_m = 0.0;
  double squares_after_settling = 0.0;
  int samples_after_settling = 0;
  for (const auto& [step, at] : states) {
    for (const auto& [i, si] : at) {
      for (const auto& [j, sj] : at) {
        if (j <= i) continue;
        EXPECT_GE(std::hypot(si(kX) - sj(kX), si(kY) - sj(kY)), r_min)
            << "agents " << i << " and " << j << " at step " << step;
      }
    }
    const double time_s = static_cast<double>(step) * 0.1;
    if (time_s < change_s + 10.0 - 1e-9) continue;
    for (int id = 2; id <= 5; ++id) {
      const State goal = formationGoalState(at.at(1), abreast.at(id));
      const double error_m = std::hypot(at.at(id)(kX) - goal(kX), at.at(id)(kY) - goal(kY));
      worst_10s_after_m = std::max(worst_10s_after_m, error_m);
      if (time_s >= change_s + 15.0 - 1e-9) {
        worst_after_settling_m = std::max(worst_after_settling_m, error_m);
        squares_after_settling += error_m * error_m;
        ++samples_after_settling;
      }
    }
  }
  // RMS, not the worst sample: the outer slots, 24 m abeam, swing with the leader's heading
  // (a worst sample of 1.07 m was seen on CI's loaded machine).
  ASSERT_GT(samples_after_settling, 0);
  EXPECT_LT(std::sqrt(squares_after_settling / samples_after_settling), sync_m);
  RecordProperty("mission_change_s", std::to_string(change_s));
  RecordProperty("formation_error_from_10s_after_m", std::to_string(worst_10s_after_m));
  RecordProperty("formation_error_from_15s_after_m", std::to_string(worst_after_settling_m));
}

// A stranger that takes agent 3's participant name before the run starts cannot keep the real
// agent 3 from starting: it is reported in agent 3's log (whenever agent 3 discovers it, which
// may be after every peer) and the run is the in-process run. The stranger is a name and no
// more: a bare participant of the plain Fast DDS API. (A stranger that also had a plan reader
// before the start could stand in for a neighbour's reader in a writer's matched count, and the
// neighbour miss step 0's plan: the known limit of counting matches without DDS Security, which
// the attack tests avoid by joining runs under way, launchUnderWay.)
TEST_F(MultiProcessTest, AStrangerWithAnAgentsNameDoesNotKeepItFromStarting) {
  const std::string scenario_path = writeScenario("paper_2s", 2.0);
  const std::string run = root() + "/namesake";
  const std::string partition = freshPartition();
  auto* factory = eprosima::fastdds::dds::DomainParticipantFactory::get_instance();
  eprosima::fastdds::dds::DomainParticipant* squatter = factory->create_participant(
      static_cast<eprosima::fastdds::dds::DomainId_t>(testing::testDomainId()),
      testing::plainLoopbackQos(agentParticipantName(3, partition)));
  ASSERT_NE(squatter, nullptr);
  struct Deleted {
    eprosima::fastdds::dds::DomainParticipantFactory* factory;
    eprosima::fastdds::dds::DomainParticipant* participant;
    ~Deleted() { factory->delete_participant(participant); }
  } deleted{factory, squatter};
  ChildSpec spec;
  spec.name = "dnmpc-launch";
  spec.argv = {DNMPC_LAUNCH_PATH, scenario_path, "--out",  run,           "--quiet",
               "--no-report",     "--domain",    domain(), "--partition", partition};
  spec.output_path = run + ".launch.log";
  ChildProcess launcher(spec);
  ASSERT_TRUE(launcher.waitFor(std::chrono::minutes(3)));
  ASSERT_EQ(launcher.exitCode(), 0) << readFile(run + ".launch.log");
  EXPECT_EQ(readFile(run + "/trajectories.csv"),
            readFile(reference(scenario_path) + "/trajectories.csv"));
  const std::string agent3 = readFile(run + "/logs/agent_3.log");
  EXPECT_NE(agent3.find("another participant is named " + agentParticipantName(3, partition)),
            std::string::npos)
      << agent3;
}

TEST_F(MultiProcessTest, TwoLockstepRunsAreByteIdentical) {
  const std::string scenario_path = writeScenario("paper_2s", 2.0);
  const std::string first = root() + "/deterministic_1";
  const std::string second = root() + "/deterministic_2";
  ASSERT_EQ(launch(scenario_path, first), 0) << readFile(first + ".launch.log");
  ASSERT_EQ(launch(scenario_path, second), 0) << readFile(second + ".launch.log");
  for (const char* file : {"trajectories.csv", "packets.csv", "plans.csv"}) {
    const std::string bytes = readFile(first + "/" + file);
    EXPECT_GT(bytes.size(), 100u) << file;
    EXPECT_EQ(bytes, readFile(second + "/" + file)) << file;
  }
  EXPECT_EQ(readFile(first + "/trajectories.csv"),
            readFile(reference(scenario_path) + "/trajectories.csv"));
}

// With a discovery server (dnmpc-launch --discovery server: the recorder serves, everyone
// else is its client and knows no other peer) the paper scenario is still the in-process
// run's bytes.
TEST_F(MultiProcessTest, TheDiscoveryServerModeCompletesThePaperScenario) {
  const std::string scenario_path = writeScenario("paper_2s", 2.0);
  const std::string run = root() + "/discovery_server";
  ASSERT_EQ(launch(scenario_path, run, {"--discovery", "server"}), 0)
      << readFile(run + ".launch.log");
  for (const char* file : {"trajectories.csv", "packets.csv", "plans.csv"}) {
    EXPECT_EQ(readFile(run + "/" + file), readFile(reference(scenario_path) + "/" + file)) << file;
  }
  const std::string client = readFile(run + "/profiles/discovery_client.xml");
  EXPECT_NE(client.find("<discoveryProtocol>CLIENT</discoveryProtocol>"), std::string::npos);
  EXPECT_EQ(client.find("<initialPeersList>"), std::string::npos) << client;
  EXPECT_NE(readFile(run + "/profiles/discovery_server.xml").find("SERVER"), std::string::npos);
  const std::map<std::string, std::string> summary = readSummary(run);
  EXPECT_EQ(summary.at("agents_lost"), "[]");
  RecordProperty("discovery_s", summary.at("discovery_s"));
}

// 20 agent processes on a generated formation (wedge, each follower hearing the two agents
// ahead of it nearest to its slot) complete a lockstep run, every step of every agent
// recorded, and it is the in-process run's bytes. From 20 agents on dnmpc-launch discovers
// through the recorder's discovery server by default (--discovery auto).
TEST_F(MultiProcessTest, TwentyAgentProcessesCompleteAGeneratedFormationInLockstep) {
  scenario::FormationOptions options;
  options.agents = 20;
  options.topology = scenario::FormationTopology::kKNearest;
  options.k = 2;
  options.seed = 7;
  ScenarioSettings scenario =
      scenario::formation(loadScenarioFile(testing::sourcePath("scenarios/paper_weak.yaml")),
                          options)
          .settings;
  scenario.duration_s = 2.0;
  const std::string scenario_path = root() + "/wedge20.yaml";
  std::ofstream(scenario_path) << scenarioToYaml(scenario);
  const std::string run = root() + "/wedge20";
  ASSERT_EQ(launch(scenario_path, run), 0) << readFile(run + ".launch.log");
  std::map<int, int> expected;
  for (int id = 1; id <= 20; ++id) expected[id] = 20;
  EXPECT_EQ(rowsPerAgent(run), expected);
  for (const char* file : {"trajectories.csv", "packets.csv", "plans.csv"}) {
    EXPECT_EQ(readFile(run + "/" + file), readFile(reference(scenario_path) + "/" + file)) << file;
  }
  const std::map<std::string, std::string> summary = readSummary(run);
  EXPECT_EQ(summary.at("records"), "400");
  EXPECT_EQ(summary.at("agents_lost"), "[]");
  EXPECT_TRUE(std::filesystem::exists(run + "/profiles/discovery_server.xml"));
  RecordProperty("discovery_s", summary.at("discovery_s"));
  RecordProperty("lockstep_wall_s_per_sim_s", summary.at("wall_s_per_sim_s"));
}

TEST_F(MultiProcessTest, AgentsStartedSecondsApartStillMakeACompleteRun) {
  const std::string scenario_path = writeScenario("paper_2s", 2.0);
  const std::string run = root() + "/staggered";
  const std::string partition = freshPartition();
  std::vector<std::unique_ptr<ChildProcess>> children;
  children.push_back(startRecorder(scenario_path, run, partition, true));
  const std::map<int, int> start_delay_s = {{1, 0}, {2, 0}, {3, 1}, {4, 2}, {5, 2}};
  const auto started = std::chrono::steady_clock::now();
  for (const auto& [id, delay_s] : start_delay_s) {
    std::this_thread::sleep_until(started + seconds(delay_s));
    children.push_back(
        startAgent(scenario_path, id, partition, run + ".agent_" + std::to_string(id) + ".log"));
  }
  for (auto& child : children) {
    ASSERT_TRUE(child->waitFor(std::chrono::minutes(3))) << child->name();
    EXPECT_EQ(child->exitCode(), 0) << child->name();
  }
  EXPECT_EQ(rowsPerAgent(run), (std::map<int, int>{{1, 20}, {2, 20}, {3, 20}, {4, 20}, {5, 20}}));
  EXPECT_EQ(readFile(run + "/trajectories.csv"),
            readFile(reference(scenario_path) + "/trajectories.csv"));
  // The clock's wait for the last agent (2 s late) bounds the discovery time from below.
  const std::map<std::string, std::string> summary = readSummary(run);
  EXPECT_GE(std::stod(summary.at("discovery_s")), 2.0);
  RecordProperty("discovery_staggered_s", summary.at("discovery_s"));
}

TEST_F(MultiProcessTest, AKilledAgentIsDroppedAndTheOthersFinish) {
  const std::string scenario_path = writeScenario("paper_4s", 4.0);
  const std::string run = root() + "/killed";
  const std::string partition = freshPartition();
  auto recorder = startRecorder(scenario_path, run, partition, true);
  std::map<int, std::unique_ptr<ChildProcess>> agents;
  for (int id = 1; id <= 5; ++id) {
    agents[id] =
        startAgent(scenario_path, id, partition, run + ".agent_" + std::to_string(id) + ".log");
  }
  // Kill agent 3 (A1, A2 and A5 hear it; it relays the leader to A5) once step 10 is recorded.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  while (rowsPerAgent(run)[3] < 10) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "the run did not get to step 10";
    ASSERT_TRUE(agents[3]->running());
    std::this_thread::sleep_for(milliseconds(20));
  }
  agents[3]->signal(SIGKILL);
  ASSERT_TRUE(agents[3]->waitFor(seconds(10)));
  EXPECT_TRUE(agents[3]->killedBySignal());
  for (int id : {1, 2, 4, 5}) {
    ASSERT_TRUE(agents[id]->waitFor(std::chrono::minutes(3))) << id;
    EXPECT_EQ(agents[id]->exitCode(), 0) << id;
  }
  ASSERT_TRUE(recorder->waitFor(seconds(60)));
  EXPECT_EQ(recorder->exitCode(), 0);

  // The others ran to the end; what agent 3 reported before it died was kept.
  const std::map<int, int> rows = rowsPerAgent(run);
  for (int id : {1, 2, 4, 5}) EXPECT_EQ(rows.at(id), 40) << id;
  EXPECT_GE(rows.at(3), 10);
  EXPECT_LT(rows.at(3), 40);
  EXPECT_EQ(readSummary(run).at("agents_lost"), "[3]");

  // Its packets stopped arriving; A1, A2 and A5 report it silent at the end.
  const double killed_after_s = 0.1 * rows.at(3);
  const std::string packets = run + "/packets.csv";
  const int event = columnIndex(packets, "event");
  const int sender = columnIndex(packets, "sender");
  const int time = columnIndex(packets, "t_s");
  for (const auto& row : readCsv(packets)) {
    if (row.at(event) == "accepted" && row.at(sender) == "3") {
      EXPECT_LE(std::stod(row.at(time)), killed_after_s + 0.6 + 1e-9) << "a packet of dead agent 3";
    }
  }
  std::map<int, std::string> last_silent;
  const std::string daemon = run + "/daemon.csv";
  const int agent = columnIndex(daemon, "agent");
  const int silent = columnIndex(daemon, "silent_neighbours");
  for (const auto& row : readCsv(daemon)) last_silent[std::stoi(row.at(agent))] = row.at(silent);
  for (int id : {1, 2, 5}) EXPECT_NE(last_silent[id].find('3'), std::string::npos) << id;
  EXPECT_EQ(last_silent[4], "");
}

// Agent 3's recorded trajectory around its restart: rows 0..k of the dead process and from the
// rejoin step n on (the one the restarted process's log names), nothing in between (there may
// be nothing to skip: a clock still waiting for step k + 1 admits the new process there), every
// row once, and the row at n where its vehicle drifted to without input (resumeState of row k).
// Also: the others heard it again after it rejoined. Returns n (0 when it never rejoined).
std::uint64_t expectOneConsistentTrajectoryAcrossTheRestart(const ScenarioSettings& scenario,
                                                            const std::string& run,
                                                            const std::string& restarted_log,
                                                            std::uint64_t steps) {
  const std::string log = readFile(restarted_log);
  const std::string said = "rejoining the run at step ";
  const std::size_t at = log.find(said);
  if (at == std::string::npos) {
    ADD_FAILURE() << "the restarted agent 3 never says it rejoined:\n" << log;
    return 0;
  }
  const std::uint64_t n = std::stoull(log.substr(at + said.size()));
  const std::string path = run + "/trajectories.csv";
  const int t = columnIndex(path, "t_s");
  const int agent = columnIndex(path, "agent");
  const int x = columnIndex(path, "x_m");
  const int u_right = columnIndex(path, "u_right_n");
  std::map<std::uint64_t, std::vector<std::string>> rows;  // step -> row of agent 3
  for (const auto& row : readCsv(path)) {
    if (row.at(agent) != "3") continue;
    const auto step = static_cast<std::uint64_t>(
        std::llround(std::stod(row.at(t)) / scenario.horizon.sample_time_s));
    EXPECT_TRUE(rows.emplace(step, row).second) << "agent 3 recorded twice at step " << step;
  }
  // The steps form two runs 0..k and n..steps-1.
  if (rows.lower_bound(n) == rows.begin()) {
    ADD_FAILURE() << "agent 3 has no rows before its rejoin step " << n;
    return 0;
  }
  const std::uint64_t k = std::prev(rows.lower_bound(n))->first;
  // In real time either process may skip late steps (the restarted one's first solves are
  // cold): those it says it skipped (daemon.csv skipped_before) need no row.
  std::set<std::uint64_t> skipped;
  const std::string daemon = run + "/daemon.csv";
  const int daemon_agent = columnIndex(daemon, "agent");
  const int daemon_step = columnIndex(daemon, "step");
  const int skipped_before = columnIndex(daemon, "skipped_before");
  for (const auto& row : readCsv(daemon)) {
    if (row.at(daemon_agent) != "3") continue;
    const std::uint64_t step = std::stoull(row.at(daemon_step));
    const std::uint64_t gap = std::stoull(row.at(skipped_before));
    if (step == n) continue;  // the rejoin step's gap is the restart itself
    for (std::uint64_t g = 1; g <= gap && g <= step; ++g) skipped.insert(step - g);
  }
  for (std::uint64_t step = 0; step <= k; ++step) {
    EXPECT_EQ(rows.count(step) + skipped.count(step), 1u)
        << "agent 3 neither recorded nor skipped at step " << step << " before dying";
  }
  for (std::uint64_t step = n; step < steps; ++step) {
    EXPECT_EQ(rows.count(step) + skipped.count(step), 1u)
        << "agent 3 neither recorded nor skipped at step " << step << " after rejoining";
  }
  EXPECT_EQ(rows.size(), (k + 1) + (steps - n) - skipped.size());
  ResumePoint point;
  point.agent_id = 3;
  point.recorded = true;
  point.step = k;
  for (int i = 0; i < kStateSize; ++i) point.state(i) = std::stod(rows.at(k).at(x + i));
  for (int i = 0; i < kInputSize; ++i) point.input(i) = std::stod(rows.at(k).at(u_right + i));
  const State expected = resumeState(scenario, point, n);
  for (int i = 0; i < kStateSize; ++i) {
    EXPECT_NEAR(std::stod(rows.at(n).at(x + i)), expected(i), 1e-6)
        << "state " << i << " at the rejoin step " << n << " is not where the vehicle drifted";
  }
  // Its neighbours accepted its plans again.
  const std::string packets = run + "/packets.csv";
  const int event = columnIndex(packets, "event");
  const int sender = columnIndex(packets, "sender");
  const int time = columnIndex(packets, "t_s");
  int accepted_after = 0;
  for (const auto& row : readCsv(packets)) {
    if (row.at(event) == "accepted" && row.at(sender) == "3" &&
        std::stod(row.at(time)) > static_cast<double>(n) * scenario.horizon.sample_time_s) {
      ++accepted_after;
    }
  }
  EXPECT_GT(accepted_after, 0) << "no plan of rejoined agent 3 was accepted";
  ::testing::Test::RecordProperty("last_step_before_restart", std::to_string(k));
  ::testing::Test::RecordProperty("rejoin_step", std::to_string(n));
  return n;
}

// A 5-agent run (recorder with or without the clock, `flags` on every agent) in which agent 3
// is killed once `kill_after` of its steps are recorded; `restart` then starts it again (and
// may try other starts first). Waits for every process; the restarted one and the recorder
// must exit 0, the others too. Returns the restarted process's log path.
std::string MultiProcessTest::runWithAgent3Restarted(
    const std::string& scenario_path, const std::string& run, bool clock,
    const std::vector<std::string>& flags, int kill_after,
    const std::function<std::unique_ptr<ChildProcess>(const std::string& partition,
                                                      const std::string& log)>& restart) {
  const std::string partition = freshPartition();
  auto recorder = startRecorder(scenario_path, run, partition, clock);
  std::map<int, std::unique_ptr<ChildProcess>> agents;
  for (int id = 1; id <= 5; ++id) {
    agents[id] = startAgent(
        scenario_path, id, partition, run + ".agent_" + std::to_string(id) + ".log", flags);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  while (rowsPerAgent(run)[3] < kill_after) {
    if (std::chrono::steady_clock::now() > deadline || !agents[3]->running()) {
      ADD_FAILURE() << "the run did not get to step " << kill_after;
      return "";
    }
    std::this_thread::sleep_for(milliseconds(20));
  }
  agents[3]->signal(SIGKILL);
  EXPECT_TRUE(agents[3]->waitFor(seconds(10)));
  const std::string restarted_log = run + ".agent_3_restarted.log";
  std::unique_ptr<ChildProcess> restarted = restart(partition, restarted_log);
  for (int id : {1, 2, 4, 5}) {
    EXPECT_TRUE(agents[id]->waitFor(std::chrono::minutes(3))) << id;
    EXPECT_EQ(agents[id]->exitCode(), 0) << id;
  }
  EXPECT_TRUE(restarted->waitFor(std::chrono::minutes(1)));
  EXPECT_EQ(restarted->exitCode(), 0) << readFile(restarted_log);
  EXPECT_TRUE(recorder->waitFor(seconds(60)));
  EXPECT_EQ(recorder->exitCode(), 0) << readFile(run + ".record.log");
  return restarted_log;
}

// Agent 3 killed and started again with the same id: the clock admits it at its next tick from
// where its vehicle drifted, and the run records one trajectory per agent.
TEST_F(MultiProcessTest, AKilledAgentRestartedInLockstepRejoinsTheRun) {
  ScenarioSettings scenario;
  const std::string scenario_path = writeScenario("paper_6s", 6.0, &scenario);
  const std::string run = root() + "/rejoin_lockstep";
  const std::string restarted_log = runWithAgent3Restarted(
      scenario_path, run, true, {}, 10, [&](const std::string& partition, const std::string& log) {
        return startAgent(scenario_path, 3, partition, log);
      });
  const std::map<int, int> rows = rowsPerAgent(run);
  for (int id : {1, 2, 4, 5}) EXPECT_EQ(rows.at(id), 60) << id;
  const std::uint64_t n =
      expectOneConsistentTrajectoryAcrossTheRestart(scenario, run, restarted_log, 60);
  EXPECT_NE(readFile(restarted_log).find("rejoining the run at step " + std::to_string(n)),
            std::string::npos)
      << readFile(restarted_log);
  const auto summary = readSummary(run);
  EXPECT_EQ(summary.at("agents_lost"), "[3]");
  EXPECT_EQ(summary.at("agents_rejoined"), "[3]");
}

// The same in real time: the restarted process, with --rejoin, takes the recorder's resume
// point and joins at the next step of the wall clock; one without --rejoin refuses to replay.
TEST_F(MultiProcessTest, AKilledAgentRestartedInRealTimeWithRejoinResumesTheRun) {
  ScenarioSettings scenario;
  const std::string scenario_path = writeScenario("paper_12s", 12.0, &scenario);
  const std::string run = root() + "/rejoin_realtime";
  const std::vector<std::string> realtime = {"--mode", "realtime", "--wait-for-recorder"};
  const std::string restarted_log = runWithAgent3Restarted(
      scenario_path, run, false, realtime, 20,
      [&](const std::string& partition, const std::string& log) {
        // Without --rejoin, a follower refuses a run whose start was chosen before it existed
        // (exit 3, naming the way).
        const std::string refused_log = run + ".agent_3_refused.log";
        auto refused = startAgent(scenario_path, 3, partition, refused_log, realtime);
        EXPECT_TRUE(refused->waitFor(std::chrono::minutes(1)));
        EXPECT_EQ(refused->exitCode(), 3);
        EXPECT_NE(readFile(refused_log).find("--rejoin"), std::string::npos) << readFile(refused_log);
        std::vector<std::string> rejoin = realtime;
        rejoin.push_back("--rejoin");
        return startAgent(scenario_path, 3, partition, log, rejoin);
      });
  const std::map<int, int> steps = stepsAccountedFor(run, {3});
  for (int id : {1, 2, 4, 5}) EXPECT_EQ(steps.at(id), 120) << id;
  const std::uint64_t n =
      expectOneConsistentTrajectoryAcrossTheRestart(scenario, run, restarted_log, 120);
  EXPECT_NE(readFile(restarted_log).find("rejoining the run at step " + std::to_string(n)),
            std::string::npos)
      << readFile(restarted_log);
  EXPECT_EQ(readSummary(run).at("agents_rejoined"), "[3]");
}

TEST_F(MultiProcessTest, RealTimeRunRecordsEveryStepAndCountsOverruns) {
  const std::string scenario_path = writeScenario("paper_2s", 2.0);
  const std::string run = root() + "/realtime";
  const std::int64_t launched_ns = unixNow_ns();
  ASSERT_EQ(launch(scenario_path, run, {"--mode", "realtime"}), 0) << readFile(run + ".launch.log");
  const std::int64_t ended_ns = unixNow_ns();
  // Every step recorded, or skipped by an agent more than a step behind (a loaded machine).
  EXPECT_EQ(stepsAccountedFor(run),
            (std::map<int, int>{{1, 20}, {2, 20}, {3, 20}, {4, 20}, {5, 20}}));
  const std::map<std::string, std::string> summary = readSummary(run);
  EXPECT_EQ(summary.at("mode"), "realtime");
  // The leader's start time, as the recorder heard it: after the launch, 2 s before its end.
  const std::int64_t start_ns = std::stoll(summary.at("start_unix_ns"));
  EXPECT_GT(start_ns, launched_ns);
  EXPECT_LT(start_ns, ended_ns - 2'000'000'000);
  EXPECT_EQ(std::stoi(summary.at("real_time_steps")) + std::stoi(summary.at("skipped_steps")),
            100);
  // The summary counts what daemon.csv records.
  int overruns = 0;
  int deadline_misses = 0;
  const std::string daemon = run + "/daemon.csv";
  const int mode = columnIndex(daemon, "mode");
  const int overrun_column = columnIndex(daemon, "overrun");
  const int missed_column = columnIndex(daemon, "deadline_missed");
  const int command_delay = columnIndex(daemon, "command_delay_ms");
  for (const auto& row : readCsv(daemon)) {
    EXPECT_EQ(row.at(mode), "realtime");
    // A solve takes time: the vehicle held the previous command for a while every step.
    EXPECT_GT(std::stod(row.at(command_delay)), 0.0);
    const bool overrun = row.at(overrun_column) == "1";
    const bool missed = row.at(missed_column) == "1";
    overruns += overrun ? 1 : 0;
    deadline_misses += missed ? 1 : 0;
  }
  EXPECT_EQ(std::to_string(overruns), summary.at("overrun_steps"));
  EXPECT_EQ(std::to_string(deadline_misses), summary.at("deadline_miss_steps"));
  RecordProperty("realtime_overrun_rate", summary.at("overrun_rate"));
  // Each agent's process CPU (daemon.csv process_cpu_s, all its threads) never falls and grows
  // by at least what its steps' own thread used (steps.csv step_cpu_ms) after the first record.
  const int agent_column = columnIndex(daemon, "agent");
  const int step_column = columnIndex(daemon, "step");
  const int cpu_column = columnIndex(daemon, "process_cpu_s");
  std::map<int, std::map<int, double>> process_cpu;  // agent -> step -> CPU s
  for (const auto& row : readCsv(daemon)) {
    process_cpu[std::stoi(row.at(agent_column))][std::stoi(row.at(step_column))] =
        std::stod(row.at(cpu_column));
  }
  const std::string steps_csv = run + "/steps.csv";
  const int steps_agent = columnIndex(steps_csv, "agent");
  const int steps_time = columnIndex(steps_csv, "t_s");
  const int steps_cpu = columnIndex(steps_csv, "step_cpu_ms");
  std::map<int, double> step_cpu_after_first;  // agent -> sum of step_cpu_ms / 1e3 after step 0
  for (const auto& row : readCsv(steps_csv)) {
    if (std::stod(row.at(steps_time)) > 0.05) {
      step_cpu_after_first[std::stoi(row.at(steps_agent))] += std::stod(row.at(steps_cpu)) * 1e-3;
    }
  }
  ASSERT_EQ(process_cpu.size(), 5u);
  for (const auto& [id, by_step] : process_cpu) {
    double previous = 0.0;
    for (const auto& [step, cpu_s] : by_step) {
      EXPECT_GE(cpu_s, previous) << "agent " << id << " step " << step;
      previous = cpu_s;
    }
    ASSERT_EQ(by_step.begin()->first, 0) << "agent " << id;
    EXPECT_GE(by_step.rbegin()->second - by_step.begin()->second, step_cpu_after_first[id])
        << "agent " << id;
  }
  // Real time receives plans best effort unless told otherwise (dnmpc-agent --plan-delivery),
  // and every agent used its in-neighbours' plans (packets.csv: accepted; in the paper's
  // topology the leader too hears A2 and A3).
  for (int id = 1; id <= 5; ++id) {
    const std::string agent_log = readFile(run + "/logs/agent_" + std::to_string(id) + ".log");
    EXPECT_NE(agent_log.find("plans received best effort"), std::string::npos) << agent_log;
  }
  std::set<int> receivers;
  const std::string packets = run + "/packets.csv";
  const int agent = columnIndex(packets, "agent");
  const int event = columnIndex(packets, "event");
  for (const auto& row : readCsv(packets)) {
    if (row.at(event) == "accepted") receivers.insert(std::stoi(row.at(agent)));
  }
  EXPECT_EQ(receivers, (std::set<int>{1, 2, 3, 4, 5}));
}

// An agent whose every step takes longer than T (150 ms of computing added to each solve)
// falls more than a step behind the clock: it goes on at the current step instead of running
// every late one, says so in its next record, and the recorder accounts for every step.
TEST_F(MultiProcessTest, ARealTimeAgentMoreThanAStepBehindSkipsTheLateSteps) {
  const std::string scenario_path = writeScenario("paper_3s", 3.0);
  const std::string run = root() + "/realtime_skipping";
  ASSERT_EQ(launch(scenario_path, run,
                   {"--mode", "realtime", "--added-compute-delay-ms", "150", "--simulator"}),
            0)
      << readFile(run + ".launch.log");
  EXPECT_EQ(stepsAccountedFor(run),
            (std::map<int, int>{{1, 30}, {2, 30}, {3, 30}, {4, 30}, {5, 30}}));
  const std::map<std::string, std::string> summary = readSummary(run);
  const int skipped = std::stoi(summary.at("skipped_steps"));
  EXPECT_GT(skipped, 0);
  EXPECT_EQ(std::stoi(summary.at("real_time_steps")) + skipped, 150);
  // The vehicles held the last command through the skipped steps (simulator.csv).
  int held = 0;
  for (const auto& row : readCsv(run + "/simulator.csv")) {
    held += row.at(columnIndex(run + "/simulator.csv", "held")) == "1" ? 1 : 0;
  }
  EXPECT_GE(held, skipped);
  RecordProperty("skipped_steps", skipped);
}

// Real time with sensing: the daemons use whatever vehicle states arrived and finish.
TEST_F(MultiProcessTest, ConstraintModeRealTimeRunRecordsEveryStep) {
  const std::string scenario_path = writeConstraintCrossing("crossing_constraints_2s", 2.0);
  const std::string run = root() + "/crossing_constraints_realtime";
  // Reliable plans in real time, as a lossy network may want (dnmpc-launch passes it on).
  ASSERT_EQ(launch(scenario_path, run, {"--mode", "realtime", "--plan-delivery", "reliable"}), 0)
      << readFile(run + ".launch.log");
  EXPECT_EQ(stepsAccountedFor(run), (std::map<int, int>{{1, 20}, {2, 20}, {3, 20}, {4, 20}}));
  for (int id = 1; id <= 4; ++id) {
    const std::string agent_log = readFile(run + "/logs/agent_" + std::to_string(id) + ".log");
    EXPECT_NE(agent_log.find("vehicle states: "), std::string::npos) << agent_log;
    EXPECT_NE(agent_log.find("plans received reliably"), std::string::npos) << agent_log;
  }
}

TEST_F(MultiProcessTest, CtrlCStopsEveryProcessCleanlyAndKeepsWhatWasRecorded) {
  // 20 s (200 steps): long enough that the interrupt always lands mid-run (a 4 s run could
  // finish its 40 steps before the signal arrived once the solves got faster).
  const std::string scenario_path = writeScenario("paper_20s", 20.0);
  const std::set<std::string> shm_before = testing::sharedMemoryEntries();
  const std::string run = root() + "/interrupted";
  ChildSpec spec;
  spec.name = "dnmpc-launch";
  spec.argv = {DNMPC_LAUNCH_PATH, scenario_path, "--out",  run,           "--quiet",
               "--no-report",     "--domain",    domain(), "--partition", freshPartition()};
  spec.output_path = run + ".launch.log";
  ChildProcess launcher(spec);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  while (rowsPerAgent(run)[5] < 5) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << readFile(run + ".launch.log");
    ASSERT_TRUE(launcher.running()) << readFile(run + ".launch.log");
    std::this_thread::sleep_for(milliseconds(20));
  }
  launcher.signal(SIGINT);  // what a terminal's Ctrl-C sends to the launcher alone
  ASSERT_TRUE(launcher.waitFor(seconds(60)));
  EXPECT_EQ(launcher.exitCode(), 130);
  // Every child stopped on the forwarded SIGINT: the agents say so in their logs, the
  // recorder wrote its summary (it does after its last write).
  for (int id = 1; id <= 5; ++id) {
    const std::string agent_log = readFile(run + "/logs/agent_" + std::to_string(id) + ".log");
    EXPECT_NE(agent_log.find("stopped by a signal"), std::string::npos) << agent_log;
  }
  EXPECT_FALSE(readSummary(run).empty());
  // The recorder wrote what it had: at least the steps seen before the interrupt, none twice.
  const std::map<int, int> rows = rowsPerAgent(run);
  for (int id = 1; id <= 5; ++id) {
    EXPECT_GE(rows.at(id), 5) << id;
    EXPECT_LT(rows.at(id), 200) << id;
  }
  EXPECT_TRUE(leftoverSharedMemory(shm_before).empty());
}

TEST_F(MultiProcessTest, BadScenarioOrIdExitsWithCode2) {
  const std::string scenario_path = writeScenario("paper_2s", 2.0);
  auto bad_id = startAgent(scenario_path, 9, freshPartition(), root() + "/bad_id.log");
  auto bad_file =
      startAgent(root() + "/missing.yaml", 1, freshPartition(), root() + "/bad_file.log");
  ASSERT_TRUE(bad_id->waitFor(seconds(30)));
  ASSERT_TRUE(bad_file->waitFor(seconds(30)));
  EXPECT_EQ(bad_id->exitCode(), 2);
  EXPECT_EQ(bad_file->exitCode(), 2);
}

// Best-effort plans would stall lockstep at the first lost plan: the agent and the launcher
// refuse them there, and the in-process loop has no plan delivery to choose.
TEST_F(MultiProcessTest, BestEffortPlansAreRefusedInLockstep) {
  const std::string scenario_path = writeScenario("paper_2s", 2.0);
  auto agent = startAgent(scenario_path, 2, freshPartition(), root() + "/best_effort_agent.log",
                          {"--plan-delivery", "best-effort"});
  ASSERT_TRUE(agent->waitFor(seconds(30)));
  EXPECT_EQ(agent->exitCode(), 2);
  EXPECT_NE(readFile(root() + "/best_effort_agent.log")
                .find("best-effort plan delivery is for real-time mode"),
            std::string::npos)
      << readFile(root() + "/best_effort_agent.log");
  const std::string run = root() + "/best_effort_lockstep";
  EXPECT_EQ(launch(scenario_path, run, {"--plan-delivery", "best-effort"}), 2);
  EXPECT_NE(readFile(run + ".launch.log")
                .find("--plan-delivery best-effort does not apply with --mode lockstep"),
            std::string::npos)
      << readFile(run + ".launch.log");
  const std::string in_process = root() + "/best_effort_in_process";
  EXPECT_EQ(launch(scenario_path, in_process, {"--in-process", "--plan-delivery", "reliable"}), 2);
  // launch() passes --domain and --partition too: the first of them is named.
  EXPECT_NE(readFile(in_process + ".launch.log").find(" does not apply with --in-process"),
            std::string::npos)
      << readFile(in_process + ".launch.log");
}

// The vehicle-interface and mission programs refuse bad input with exit 2 and name it: a
// vehicle not in the scenario, a scenario key that does not exist, a computing delay in
// lockstep; the mission tool without a fleet to talk to gives up with exit 3, nothing sent.
TEST_F(MultiProcessTest, TheSimulatorAndTheMissionToolNameBadInput) {
  const std::string scenario_path = writeScenario("paper_2s", 2.0);
  const std::string typo_path = root() + "/typo.yaml";
  std::ofstream(typo_path) << readFile(scenario_path) << "missoin: {}\n";
  auto run = [&](std::vector<std::string> argv, const std::string& name) {
    ChildSpec spec;
    spec.name = name;
    spec.argv = std::move(argv);
    spec.output_path = root() + "/" + name + ".log";
    ChildProcess child(spec);
    EXPECT_TRUE(child.waitFor(seconds(60))) << name;
    return std::make_pair(child.exitCode().value_or(-1), readFile(spec.output_path));
  };
  const auto [sim_id, sim_id_log] =
      run({DNMPC_SIM_PATH, "--scenario", scenario_path, "--id", "9"}, "sim_bad_id");
  EXPECT_EQ(sim_id, 2);
  EXPECT_NE(sim_id_log.find("vehicle 9 is not an agent"), std::string::npos) << sim_id_log;
  const auto [sim_key, sim_key_log] = run({DNMPC_SIM_PATH, "--scenario", typo_path}, "sim_typo");
  EXPECT_EQ(sim_key, 2);
  EXPECT_NE(sim_key_log.find("missoin"), std::string::npos) << sim_key_log;
  const auto [mission_key, mission_key_log] =
      run({DNMPC_MISSION_PATH, "--scenario", typo_path, "--domain", domain(), "--partition",
           freshPartition()},
          "mission_typo");
  EXPECT_EQ(mission_key, 2);
  EXPECT_NE(mission_key_log.find("missoin"), std::string::npos) << mission_key_log;
  EXPECT_NE(mission_key_log.find("nothing sent"), std::string::npos) << mission_key_log;
  const auto [alone, alone_log] =
      run({DNMPC_MISSION_PATH, "--scenario", scenario_path, "--domain", domain(), "--partition",
           freshPartition(), "--timeout-s", "1"},
          "mission_alone");
  EXPECT_EQ(alone, 3);
  EXPECT_NE(alone_log.find("no mission on dnmpc/mission"), std::string::npos) << alone_log;
  const auto [delay, delay_log] =
      run({DNMPC_AGENT_PATH, "--scenario", scenario_path, "--id", "1", "--added-compute-delay-ms",
           "50", "--domain", domain(), "--partition", freshPartition()},
          "agent_delay_lockstep");
  EXPECT_EQ(delay, 2);
  EXPECT_NE(delay_log.find("real-time mode"), std::string::npos) << delay_log;
}

TEST_F(MultiProcessTest, AFollowerWithAnotherMissionRefusesToRun) {
  // Two agents in real time (no recorder needed): the follower's file moves a waypoint.
  ScenarioSettings scenario = loadScenarioFile(testing::sourcePath("scenarios/paper_weak.yaml"));
  scenario.agents.resize(2);
  scenario.agents[0].in_neighbours = {2};
  scenario.agents[1].in_neighbours = {1};
  scenario.duration_s = 0.3;
  const std::string leader_path = root() + "/pair_leader.yaml";
  std::ofstream(leader_path) << scenarioToYaml(scenario);
  scenario.mission.waypoints_m[1].x() += 1.0;
  const std::string follower_path = root() + "/pair_follower.yaml";
  std::ofstream(follower_path) << scenarioToYaml(scenario);
  const std::string partition = freshPartition();
  auto leader =
      startAgent(leader_path, 1, partition, root() + "/pair_1.log", {"--mode", "realtime"});
  auto follower =
      startAgent(follower_path, 2, partition, root() + "/pair_2.log", {"--mode", "realtime"});
  ASSERT_TRUE(follower->waitFor(seconds(60)));
  EXPECT_EQ(follower->exitCode(), 2);
  EXPECT_NE(readFile(root() + "/pair_2.log").find("waypoint 1"), std::string::npos);
  // The leader may still be waiting for its (now gone) peer: stop it like a user would.
  if (!leader->waitFor(seconds(5))) leader->signal(SIGINT);
  ASSERT_TRUE(leader->waitFor(seconds(60)));
}

}  // namespace
}  // namespace dnmpc
