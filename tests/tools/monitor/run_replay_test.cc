// A recorded run replayed (tools/monitor/run_replay.h): one frame per step whose vehicles are
// where trajectories.csv puts them, the plans and beliefs of plans.csv and neighbour_plans.csv,
// and a broken run directory named with the file, line and column at fault.
#include "tools/monitor/run_replay.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "agent/closed_loop.h"
#include "common/settings/scenario_yaml.h"
#include "tests/support/run_files.h"

namespace dnmpc::monitor {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::string sourcePath(const std::string& relative_path) {
  const char* source_dir = std::getenv("DNMPC_SOURCE_DIR");
  return std::string(source_dir != nullptr ? source_dir : DNMPC_SOURCE_DIR_FALLBACK) + "/" +
         relative_path;
}

// paper_weak for 2 s in process, recorded once for the whole test process.
const std::string& recordedRun() {
  static const std::string directory = [] {
    const std::string path = "/tmp/dnmpc_replay_test_" + std::to_string(::getpid());
    fs::remove_all(path);
    ScenarioSettings scenario =
        loadScenarioFile(sourcePath("scenarios/paper_weak.yaml"));
    scenario.duration_s = 2.0;
    ClosedLoopOptions options;
    options.run_directory = path;
    runClosedLoop(scenario, options);
    return path;
  }();
  return directory;
}

class RunReplay : public ::testing::Test {
 protected:
  static void TearDownTestSuite() { fs::remove_all(recordedRun()); }
};

TEST_F(RunReplay, EveryStepIsAFrameWithTheVehiclesWhereTheRunPutThem) {
  const Replay replay = loadReplay(recordedRun());
  EXPECT_EQ(replay.layout.agent_ids, (std::vector<int>{1, 2, 3, 4, 5}));
  ASSERT_EQ(replay.frames.size(), 20u);  // 2 s of T = 0.1 s
  const std::string path = recordedRun() + "/trajectories.csv";
  const int t = testing::columnIndex(path, "t_s");
  const int agent = testing::columnIndex(path, "agent");
  const int x = testing::columnIndex(path, "x_m");
  const int y = testing::columnIndex(path, "y_m");
  int checked = 0;
  for (const auto& row : testing::readCsv(path)) {
    const auto step = static_cast<std::size_t>(std::llround(std::stod(row[t]) / 0.1));
    const json frame = json::parse(replay.frames.at(step));
    EXPECT_EQ(frame["step"], step);
    const int id = std::stoi(row[agent]);
    for (const json& entry : frame["agents"]) {
      if (entry["id"] != id) continue;
      EXPECT_NEAR(entry["x_m"].get<double>(), std::stod(row[x]), 1e-4) << "step " << step;
      EXPECT_NEAR(entry["y_m"].get<double>(), std::stod(row[y]), 1e-4) << "step " << step;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 100);
  // Plans every 10th step, with the beliefs: at step 10 agent 4 holds its belief of agent 2's
  // plan (its only in-neighbour); at step 11 the plan is not sent again.
  const json step10 = json::parse(replay.frames.at(10));
  const json& agent4 = step10["agents"][3];
  EXPECT_EQ(agent4["id"], 4);
  ASSERT_TRUE(agent4.contains("plan"));
  EXPECT_GT(agent4["plan"].size(), 10u);
  ASSERT_EQ(agent4["beliefs"].size(), 1u);
  EXPECT_EQ(agent4["beliefs"][0]["id"], 2);
  EXPECT_FALSE(json::parse(replay.frames.at(11))["agents"][3].contains("plan"));
  // Plans arrived: agent 4's newest plan of agent 2 has an age at the last step.
  const json last = json::parse(replay.frames.back());
  EXPECT_FALSE(last["agents"][3]["plan_age_s"]["2"].is_null());
  EXPECT_EQ(framesJson({"1", "2"}), "[1,2]");
}

TEST_F(RunReplay, ABrokenRunDirectoryIsNamedWithWhatIsWrong) {
  const std::string broken = recordedRun() + "_broken";
  fs::remove_all(broken);
  fs::copy(recordedRun(), broken, fs::copy_options::recursive);
  auto message = [&] {
    try {
      loadReplay(broken);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  {
    std::ifstream in(broken + "/plans.csv");
    std::string header;
    std::getline(in, header);
    std::ofstream(broken + "/plans.csv") << header << "\n0,1,0,nan,0,0,0,0,0\n";
  }
  EXPECT_NE(message().find("plans.csv:2:4 (x_m): expected a finite number, found 'nan'"),
            std::string::npos)
      << message();
  fs::remove(broken + "/trajectories.csv");
  EXPECT_NE(message().find("trajectories.csv"), std::string::npos) << message();
  fs::remove(broken + "/scenario.yaml");
  EXPECT_NE(message().find("has no scenario.yaml"), std::string::npos) << message();
  fs::remove_all(broken);
  EXPECT_NE(message().find("is not a directory"), std::string::npos) << message();
}

}  // namespace
}  // namespace dnmpc::monitor
