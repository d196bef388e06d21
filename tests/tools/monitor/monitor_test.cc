// dnmpc-monitor against real fleets: dnmpc-launch's processes over Fast DDS on loopback (a test
// domain, a fresh partition per run), asserted on the run directories and on the monitor's own
// files; the web page in headless Chromium (headless_chromium.h), live and in a replay.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "agent/closed_loop.h"
#include "common/settings/scenario_yaml.h"
#include "tests/common/dds/dds_test_support.h"
#include "tests/support/run_files.h"
#include "tests/tools/monitor/headless_chromium.h"
#include "tools/launch/child_process.h"

namespace dnmpc {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;
using std::chrono::seconds;
using testing::readCsv;
using testing::readFile;

class MonitorTest : public ::testing::Test {
 protected:
  static std::string root() {
    static const std::string path = [] {
      const fs::path dir = fs::temp_directory_path() /
                           ("dnmpc_monitor_test_" + std::to_string(::getpid()));
      fs::remove_all(dir);
      fs::create_directories(dir);
      return dir.string();
    }();
    return path;
  }
  // The directories stay for inspection when a test failed.
  static void TearDownTestSuite() {
    if (!::testing::UnitTest::GetInstance()->Failed()) fs::remove_all(root());
  }

  static std::string paperWeak(const std::string& name, double duration_s) {
    ScenarioSettings scenario = loadScenarioFile(testing::sourcePath("scenarios/paper_weak.yaml"));
    scenario.duration_s = duration_s;
    const std::string path = root() + "/" + name + ".yaml";
    std::ofstream(path) << scenarioToYaml(scenario);
    return path;
  }

  static std::string freshPartition() {
    static int runs = 0;
    return testing::testPartition() + "_monitor_" + std::to_string(++runs);
  }
  static std::string domain() { return std::to_string(testing::testDomainId()); }

  static std::unique_ptr<ChildProcess> startMonitor(const std::string& name,
                                                    const std::vector<std::string>& arguments) {
    ChildSpec spec;
    spec.name = name;
    spec.argv = {DNMPC_MONITOR_PATH};
    spec.argv.insert(spec.argv.end(), arguments.begin(), arguments.end());
    spec.output_path = root() + "/" + name + ".log";
    return std::make_unique<ChildProcess>(spec);
  }

  // Waits for a line of the monitor's log matching `pattern` (its first group returned).
  static std::string waitForLog(ChildProcess& process, const std::string& name,
                                const std::string& pattern) {
    const std::regex expression(pattern);
    const auto deadline = std::chrono::steady_clock::now() + seconds(30);
    while (std::chrono::steady_clock::now() < deadline) {
      const std::string log = readFile(root() + "/" + name + ".log");
      std::smatch match;
      if (std::regex_search(log, match, expression)) return match.size() > 1 ? match[1].str() : std::string();
      if (!process.running()) break;
      std::this_thread::sleep_for(milliseconds(20));
    }
    ADD_FAILURE() << name << ": no '" << pattern << "' in its log:\n"
                  << readFile(root() + "/" + name + ".log");
    return "";
  }

  static std::unique_ptr<ChildProcess> startLaunch(const std::string& scenario,
                                                   const std::string& out,
                                                   const std::string& partition,
                                                   const std::vector<std::string>& extra = {}) {
    ChildSpec spec;
    spec.name = "dnmpc-launch";
    spec.argv = {DNMPC_LAUNCH_PATH, scenario,  "--out",       out,      "--quiet", "--no-report",
                 "--domain",        domain(), "--partition", partition};
    spec.argv.insert(spec.argv.end(), extra.begin(), extra.end());
    spec.output_path = out + ".launch.log";
    return std::make_unique<ChildProcess>(spec);
  }

  static int launch(const std::string& scenario, const std::string& out,
                    const std::string& partition) {
    auto process = startLaunch(scenario, out, partition);
    EXPECT_TRUE(process->waitFor(std::chrono::minutes(3))) << "dnmpc-launch did not end";
    return process->exitCode().value_or(-1);
  }

  // trajectories.csv's rows by (t_s, agent) text, the whole line.
  static std::map<std::pair<std::string, std::string>, std::string> trajectoryLines(
      const std::string& run) {
    std::map<std::pair<std::string, std::string>, std::string> lines;
    std::ifstream in(run + "/trajectories.csv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      const auto first = line.find(',');
      const auto second = line.find(',', first + 1);
      lines[{line.substr(0, first), line.substr(first + 1, second - first - 1)}] = line;
    }
    return lines;
  }

  // Checks every vehicle the page drew against the run's trajectories.csv at the step it drew
  // (positions rounded to 0.1 mm by the page's data) and its pixel against the page's exposed
  // transform; returns how many were checked.
  static int expectDrawnWhereTheLogsPutThem(const testing::DrawnPage& page,
                                            const std::string& run) {
    const std::string path = run + "/trajectories.csv";
    const int t = testing::columnIndex(path, "t_s");
    const int agent = testing::columnIndex(path, "agent");
    const int x = testing::columnIndex(path, "x_m");
    const int y = testing::columnIndex(path, "y_m");
    std::map<std::pair<long, int>, std::pair<double, double>> logged;
    for (const auto& row : readCsv(path)) {
      logged[{std::lround(std::stod(row[t]) / 0.1), std::stoi(row[agent])}] = {std::stod(row[x]),
                                                                              std::stod(row[y])};
    }
    const double scale = std::stod(page.attributes.at("scale"));
    const double offset_x = std::stod(page.attributes.at("offset-x"));
    const double offset_y = std::stod(page.attributes.at("offset-y"));
    const double width = std::stod(page.attributes.at("canvas-width"));
    const double height = std::stod(page.attributes.at("canvas-height"));
    int checked = 0;
    for (const testing::DrawnVehicle& vehicle : page.vehicles) {
      const auto found = logged.find({vehicle.step, vehicle.id});
      if (found == logged.end()) {
        ADD_FAILURE() << "agent " << vehicle.id << " drawn at step " << vehicle.step
                      << ", which the run did not record";
        continue;
      }
      EXPECT_NEAR(vehicle.x_m, found->second.first, 1e-4) << "agent " << vehicle.id;
      EXPECT_NEAR(vehicle.y_m, found->second.second, 1e-4) << "agent " << vehicle.id;
      // Drawn at the logged position's pixel, on the canvas.
      EXPECT_NEAR(vehicle.px, offset_x + scale * found->second.first, 0.05);
      EXPECT_NEAR(vehicle.py, offset_y - scale * found->second.second, 0.05);
      EXPECT_TRUE(vehicle.px >= 0 && vehicle.px <= width && vehicle.py >= 0 &&
                  vehicle.py <= height)
          << "agent " << vehicle.id << " at " << vehicle.px << ", " << vehicle.py;
      ++checked;
    }
    return checked;
  }
};

// A lockstep run of paper_weak as five processes with two monitors attached, one of them
// stalled (SIGSTOP) for the whole run: every deterministic file is the bytes of the same run
// without them, the working monitor exits by itself once the run finished, dropped nothing,
// and every snapshot row it wrote is the recorded row of that agent and step, text for text.
TEST_F(MonitorTest, AttachedMonitorsChangeNoByteAndTheSnapshotsAreTheRecord) {
  const std::string scenario = paperWeak("paper_2s", 2.0);
  const std::string partition = freshPartition();
  const std::string snapshots = root() + "/snapshots.csv";
  auto watching = startMonitor(
      "monitor_watching", {"--scenario", scenario, "--domain", domain(), "--partition", partition,
                           "--snapshots", snapshots, "--exit-when-finished", "--plain",
                           "--refresh-hz", "10", "--http", "127.0.0.1:0"});
  auto stalled = startMonitor("monitor_stalled", {"--scenario", scenario, "--domain", domain(),
                                                  "--partition", partition, "--no-terminal"});
  waitForLog(*watching, "monitor_watching", "watching 5 agents");
  waitForLog(*stalled, "monitor_stalled", "watching 5 agents");
  stalled->signal(SIGSTOP);

  const std::string with_monitors = root() + "/with_monitors";
  ASSERT_EQ(launch(scenario, with_monitors, partition), 0)
      << readFile(with_monitors + ".launch.log");
  EXPECT_TRUE(watching->waitFor(seconds(20))) << "the monitor did not see the run finish";
  EXPECT_EQ(watching->exitCode(), 0);
  stalled->signal(SIGCONT);
  stalled->signal(SIGTERM);
  EXPECT_TRUE(stalled->waitFor(seconds(20)));
  EXPECT_EQ(stalled->exitCode(), 0);

  const std::string without = root() + "/without_monitors";
  ASSERT_EQ(launch(scenario, without, freshPartition()), 0) << readFile(without + ".launch.log");
  for (const char* file : {"trajectories.csv", "packets.csv", "plans.csv", "neighbour_plans.csv"}) {
    const std::string bytes = readFile(with_monitors + "/" + file);
    EXPECT_GT(bytes.size(), 100u) << file;
    EXPECT_EQ(bytes, readFile(without + "/" + file)) << file;
  }

  const std::string log = readFile(root() + "/monitor_watching.log");
  EXPECT_NE(log.find("100 records taken, dropped: none; 0 steps missed; the run finished"), std::string::npos)
      << log;
  // Plain lines, no escape code, on a pipe.
  EXPECT_NE(log.find("agent 5 finished step 19"), std::string::npos) << log;
  EXPECT_EQ(log.find('\x1b'), std::string::npos);

  const auto recorded = trajectoryLines(with_monitors);
  std::map<int, std::set<long>> steps_seen;
  int rows = 0;
  for (const auto& row : readCsv(snapshots)) {
    ASSERT_GE(row.size(), 11u);
    std::string first_ten = row[0];
    for (int c = 1; c < 10; ++c) first_ten += "," + row[c];
    const auto found = recorded.find({row[0], row[1]});
    ASSERT_NE(found, recorded.end()) << "no recorded row for t " << row[0] << " agent " << row[1];
    EXPECT_EQ(first_ten, found->second);
    steps_seen[std::stoi(row[1])].insert(std::stol(row[10]));
    ++rows;
  }
  EXPECT_GT(rows, 5);
  for (int id = 1; id <= 5; ++id) {
    ASSERT_EQ(steps_seen.count(id), 1u) << "agent " << id << " never in a snapshot";
    EXPECT_EQ(*steps_seen[id].rbegin(), 19) << "agent " << id << ": its last step not shown";
  }
}

// The live page against a fleet flying in real time: Chromium loads it while the run is under
// way, and the vehicles it drew are where the run recorded them at the step it drew.
TEST_F(MonitorTest, TheLivePageDrawsTheVehiclesWhereTheRunRecordsThem) {
  const std::string scenario = paperWeak("paper_8s", 8.0);
  const std::string partition = freshPartition();
  auto monitor = startMonitor("monitor_live", {"--scenario", scenario, "--domain", domain(),
                                               "--partition", partition, "--no-terminal",
                                               "--http", "127.0.0.1:0"});
  const std::string port = waitForLog(*monitor, "monitor_live", R"(page at http://127\.0\.0\.1:(\d+)/)");
  ASSERT_FALSE(port.empty());
  const std::string run = root() + "/live";
  auto launcher = startLaunch(scenario, run, partition, {"--mode", "realtime"});
  // Under way: the recorder has written steps.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while (readCsv(run + "/trajectories.csv").size() < 10) {
    ASSERT_TRUE(launcher->running()) << readFile(run + ".launch.log");
    ASSERT_LT(std::chrono::steady_clock::now(), deadline);
    std::this_thread::sleep_for(milliseconds(50));
  }
  const std::string dom = testing::runChromium(
      root(), "http://127.0.0.1:" + port + "/?frames=3", {"--dump-dom"});
  EXPECT_TRUE(launcher->running()) << "the run ended before the page was drawn";
  ASSERT_TRUE(launcher->waitFor(std::chrono::minutes(1)));
  ASSERT_EQ(launcher->exitCode(), 0) << readFile(run + ".launch.log");
  monitor->signal(SIGTERM);
  EXPECT_TRUE(monitor->waitFor(seconds(20)));
  EXPECT_EQ(monitor->exitCode(), 0);

  const testing::DrawnPage page = testing::drawnPage(dom);
  ASSERT_EQ(page.attributes.count("mode"), 1u) << dom.substr(0, 3000);
  EXPECT_EQ(page.attributes.at("mode"), "live");
  EXPECT_EQ(page.attributes.at("frames-received"), "3");
  EXPECT_EQ(page.vehicles.size(), 5u);
  EXPECT_EQ(expectDrawnWhereTheLogsPutThem(page, run), 5);
  // Mid-run: not the last step (79).
  EXPECT_LT(std::stol(page.attributes.at("step")), 79);
}

// A recorded run replayed in the same page: opened at step 10 it draws every vehicle where
// trajectories.csv has it at 1 s; a screenshot of it is a PNG image.
TEST_F(MonitorTest, TheReplayPageDrawsTheRecordedRun) {
  ScenarioSettings settings = loadScenarioFile(testing::sourcePath("scenarios/paper_weak.yaml"));
  settings.duration_s = 2.0;
  const std::string run = root() + "/recorded";
  ClosedLoopOptions options;
  options.run_directory = run;
  runClosedLoop(settings, options);
  auto monitor = startMonitor("monitor_replay", {"--replay", run, "--http", "127.0.0.1:0"});
  const std::string port =
      waitForLog(*monitor, "monitor_replay", R"(\(20 steps\) at http://127\.0\.0\.1:(\d+)/)");
  ASSERT_FALSE(port.empty());
  const std::string url = "http://127.0.0.1:" + port + "/?step=10";
  const testing::DrawnPage page = testing::drawnPage(testing::runChromium(root(), url, {"--dump-dom"}));
  ASSERT_EQ(page.attributes.count("mode"), 1u);
  EXPECT_EQ(page.attributes.at("mode"), "replay");
  EXPECT_EQ(page.attributes.at("step"), "10");
  EXPECT_EQ(page.attributes.at("frames-received"), "20");
  ASSERT_EQ(page.vehicles.size(), 5u);
  for (const testing::DrawnVehicle& vehicle : page.vehicles) EXPECT_EQ(vehicle.step, 10);
  EXPECT_EQ(expectDrawnWhereTheLogsPutThem(page, run), 5);

  const std::string png = root() + "/replay.png";
  testing::runChromium(root(), url, {"--screenshot=" + png});
  const std::string image = readFile(png);
  ASSERT_GT(image.size(), 8u);
  EXPECT_EQ(image.substr(1, 3), "PNG");
  monitor->signal(SIGTERM);
  EXPECT_TRUE(monitor->waitFor(seconds(20)));
  EXPECT_EQ(monitor->exitCode(), 0);
}

// Bad input is named: what was wrong and what was expected, exit 2.
TEST_F(MonitorTest, BadInputIsNamedAndExits2) {
  struct Case {
    std::vector<std::string> arguments;
    std::string message;
  };
  const std::string scenario = paperWeak("paper_bad_input", 1.0);
  const std::string empty = root() + "/not_a_run";
  fs::create_directories(empty);
  const std::vector<Case> cases = {
      {{}, "--scenario FILE is required"},
      {{"--scenario", scenario, "--http", "127.0.0.1"}, "--http: expected HOST:PORT"},
      {{"--scenario", scenario, "--http", "localhost:80"}, "expected an IPv4 address"},
      {{"--scenario", scenario, "--refresh-hz", "100"}, "--refresh-hz"},
      {{"--replay", empty}, "--replay needs --http"},
      {{"--replay", empty, "--http", "127.0.0.1:0"}, "has no scenario.yaml"},
      {{"--replay", empty, "--http", "127.0.0.1:0", "--scenario", scenario},
       "--scenario does not apply with --replay"},
      {{"--scenario", root() + "/missing.yaml"}, "dnmpc-monitor: "},
  };
  for (const Case& c : cases) {
    std::vector<std::string> argv = {DNMPC_MONITOR_PATH};
    argv.insert(argv.end(), c.arguments.begin(), c.arguments.end());
    std::string output;
    EXPECT_EQ(runToCompletion(argv, &output), 2) << output;
    EXPECT_NE(output.find(c.message), std::string::npos) << output;
  }
  // Nobody there: exit 3 after --wait-s, saying where it looked.
  std::string output;
  EXPECT_EQ(runToCompletion({DNMPC_MONITOR_PATH, "--scenario", scenario, "--domain", domain(),
                             "--partition", freshPartition(), "--wait-s", "1", "--no-terminal"},
                            &output),
            3)
      << output;
  EXPECT_NE(output.find("no step record of any agent in 1 s"), std::string::npos) << output;
}

}  // namespace
}  // namespace dnmpc
