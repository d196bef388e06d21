// dnmpc-bench collision: the per-run score on hand-made report series (a pair inside R_min fails,
// an agent short of its end fails, at or past the end succeeds, time to goal), then the
// benchmark as a user runs it: its JSON rows and summary, the same rows from forked workers as
// from one process, and the refusal of bad flag values.
#include "tools/bench/collision_benchmark.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "common/settings/scenario_yaml.h"

namespace dnmpc::bench {
namespace {

std::string sourceDir() {
  const char* root = std::getenv("DNMPC_SOURCE_DIR");
  return root != nullptr ? root : ".";
}

// Two independent agents 20 m apart, each flying 30 m east at 3 m/s (straight line: 10 s);
// R_min = 5 m, T = 0.1 s (crossing.yaml's other sections).
ScenarioSettings twoLanes() {
  ScenarioSettings scenario = loadScenarioFile(sourceDir() + "/scenarios/crossing.yaml");
  scenario.agents.clear();
  for (int id : {1, 2}) {
    AgentSettings agent;
    agent.id = id;
    agent.role = AgentRole::kIndependent;
    const double y_m = id == 1 ? 0.0 : 20.0;
    agent.waypoints_m = {Vector2(0.0, y_m), Vector2(30.0, y_m)};
    agent.initial_state << 0.0, 3.0, y_m, 0.0, 0.0, 0.0;
    agent.in_neighbours = {3 - id};
    scenario.agents.push_back(agent);
  }
  return scenario;
}

using PositionAt = std::function<Vector2(int id, double t_s)>;

// Reports every 0.1 s for steps steps, positions from `at`; every step costs 0.01 CPU s.
std::vector<AgentStepReport> series(int steps, const PositionAt& at) {
  std::vector<AgentStepReport> reports;
  for (int k = 0; k < steps; ++k) {
    for (int id : {1, 2}) {
      AgentStepReport report;
      report.agent_id = id;
      report.stamp_ns = static_cast<std::int64_t>(k) * 100'000'000;
      const Vector2 p = at(id, k * 0.1);
      report.state << p.x(), 3.0, p.y(), 0.0, 0.0, 0.0;
      report.step_cpu_time_s = 0.01;
      reports.push_back(report);
    }
  }
  return reports;
}

// Both on their lanes at 3 m/s; `x_of` may change agent 1's progress.
Vector2 onLane(int id, double t_s) { return {3.0 * t_s, id == 1 ? 0.0 : 20.0}; }

TEST(CollisionScoreTest, BothPastTheEndAndApartSucceeds) {
  const ScenarioSettings scenario = twoLanes();
  std::vector<AgentStepReport> reports = series(120, onLane);  // to 11.9 s: x = 35.7 m
  reports[7].fallback = true;
  const CollisionRunScore score = scoreCollisionRun(scenario, reports);
  EXPECT_TRUE(score.success);
  EXPECT_TRUE(score.separated);
  EXPECT_FALSE(score.deep_intrusion);
  EXPECT_DOUBLE_EQ(score.min_separation_m, 20.0);
  EXPECT_EQ(score.scored_agents, (std::vector<int>{1, 2}));
  EXPECT_EQ(score.at_goal_at_end, 2);
  EXPECT_EQ(score.never_reached, 0);
  // Within 2 m of the end at x >= 28 m: the first step at or after 28 / 3 s is 9.4 s.
  ASSERT_EQ(score.goal_time_s.size(), 2u);
  EXPECT_NEAR(score.goal_time_s[0], 9.4, 1e-9);
  EXPECT_NEAR(score.straight_line_time_s[0], 10.0, 1e-12);
  EXPECT_NEAR(score.goal_time_ratio_mean, 0.94, 1e-9);
  EXPECT_EQ(score.solves, 240);
  EXPECT_EQ(score.fallbacks, 1);
  EXPECT_NEAR(score.step_cpu_s, 2.4, 1e-9);
  EXPECT_NEAR(score.sim_duration_s, 12.0, 1e-9);
}

TEST(CollisionScoreTest, APairAtFourMetresWithFiveMetresRMinFails) {
  const ScenarioSettings scenario = twoLanes();
  const auto dip_to = [](double lane_y_m) {
    return [lane_y_m](int id, double t_s) {
      Vector2 p = onLane(id, t_s);
      if (id == 2 && std::abs(t_s - 5.0) < 1e-6) p.y() = lane_y_m;  // one step at 4 m
      return p;
    };
  };
  const CollisionRunScore at_four = scoreCollisionRun(scenario, series(120, dip_to(4.0)));
  EXPECT_FALSE(at_four.separated);
  EXPECT_FALSE(at_four.success);
  EXPECT_FALSE(at_four.deep_intrusion) << "4 m is not inside 0.8 R_min = 4 m";
  EXPECT_DOUBLE_EQ(at_four.min_separation_m, 4.0);
  EXPECT_NEAR(at_four.min_separation_time_s, 5.0, 1e-9);
  EXPECT_EQ(at_four.min_separation_pair[0], 1);
  EXPECT_EQ(at_four.min_separation_pair[1], 2);
  EXPECT_EQ(at_four.at_goal_at_end, 2) << "both still got there";

  const CollisionRunScore deep = scoreCollisionRun(scenario, series(120, dip_to(3.9)));
  EXPECT_TRUE(deep.deep_intrusion);
  EXPECT_FALSE(deep.success);

  const CollisionRunScore at_r_min = scoreCollisionRun(scenario, series(120, dip_to(5.0)));
  EXPECT_TRUE(at_r_min.separated) << "exactly R_min is not closer than R_min";
  EXPECT_TRUE(at_r_min.success);
}

TEST(CollisionScoreTest, AnAgentThreeMetresShortOfTheEndFails) {
  const CollisionRunScore score =
      scoreCollisionRun(twoLanes(), series(120, [](int id, double t_s) {
                          Vector2 p = onLane(id, t_s);
                          if (id == 1) p.x() = std::min(p.x(), 27.0);
                          return p;
                        }));
  EXPECT_TRUE(score.separated);
  EXPECT_FALSE(score.success);
  EXPECT_EQ(score.at_goal_at_end, 1);
  EXPECT_EQ(score.never_reached, 1);
  EXPECT_TRUE(std::isnan(score.goal_time_s[0]));
  EXPECT_NEAR(score.goal_time_ratio_mean, 0.94, 1e-9) << "agent 2's only";
}

TEST(CollisionScoreTest, WithinTwoMetresOrPastTheEndSucceeds) {
  const auto stop_at = [](double x_m, double y_m) {
    return [x_m, y_m](int id, double t_s) {
      Vector2 p = onLane(id, t_s);
      if (id == 1 && p.x() >= x_m) p = Vector2(x_m, y_m);
      return p;
    };
  };
  // 1.5 m short: within the 2 m tolerance.
  EXPECT_TRUE(scoreCollisionRun(twoLanes(), series(120, stop_at(28.5, 0.0))).success);
  // Past the end along the segment's direction, a metre off the line.
  EXPECT_TRUE(scoreCollisionRun(twoLanes(), series(120, stop_at(33.0, 1.0))).success);
  // 2.5 m short and 1 m to the side: neither.
  EXPECT_FALSE(scoreCollisionRun(twoLanes(), series(120, stop_at(27.5, 1.0))).success);
}

TEST(CollisionScoreTest, ReachingTheGoalAndLeavingItAgainFailsAtTheEnd) {
  const CollisionRunScore score =
      scoreCollisionRun(twoLanes(), series(120, [](int id, double t_s) {
                          Vector2 p = onLane(id, t_s);
                          if (id == 1 && t_s > 10.0) p.x() = 20.0;  // back to 10 m short
                          return p;
                        }));
  EXPECT_FALSE(score.success);
  EXPECT_EQ(score.never_reached, 0);
  EXPECT_NEAR(score.goal_time_s[0], 9.4, 1e-9);
  EXPECT_EQ(score.at_goal_at_end, 1);
}

TEST(CollisionScoreTest, DefaultRadiusGrowsWithTheAgentCount) {
  EXPECT_EQ(defaultCrossingRadius_m(2), 30.0);
  EXPECT_EQ(defaultCrossingRadius_m(4), 30.0);
  EXPECT_EQ(defaultCrossingRadius_m(5), 40.0);
  EXPECT_EQ(defaultCrossingRadius_m(8), 40.0);
  EXPECT_EQ(defaultCrossingRadius_m(9), 50.0);
  EXPECT_EQ(defaultCrossingRadius_m(16), 50.0);
}

// --- The program -------------------------------------------------------------------------------

int runBench(const std::string& arguments, std::string* out, std::string* err) {
  // One file per process and call: ctest runs the tests of this file as parallel processes.
  static int calls = 0;
  const std::string err_path = ::testing::TempDir() + "collision_bench_stderr_" +
                               std::to_string(getpid()) + "_" + std::to_string(++calls) + ".txt";
  FILE* pipe = popen(("cd '" + sourceDir() + "' && " DNMPC_BENCH_EXECUTABLE " " + arguments +
                      " 2>'" + err_path + "'")
                         .c_str(),
                     "r");
  if (pipe == nullptr) return -1;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) out->append(buffer);
  const int status = pclose(pipe);
  std::ifstream file(err_path);
  err->assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  std::remove(err_path.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

nlohmann::json readJson(const std::string& path) {
  std::ifstream file(path);
  return nlohmann::json::parse(file);
}

TEST(CollisionBenchTest, WritesEveryRunAndTheSummaryTheSameWithForkedWorkers) {
  // Two agents on an 8 m circle (straight line about 5.3 s), 8 s, two seeds.
  const std::string arguments =
      "collision --agents 2 --radius-m 8 --seeds 2 --modes potential --duration-s 8";
  const std::string serial_path = ::testing::TempDir() + "collision_serial.json";
  const std::string forked_path = ::testing::TempDir() + "collision_forked.json";
  std::string out, err;
  ASSERT_EQ(runBench(arguments + " --json " + serial_path, &out, &err), 0) << out << err;
  EXPECT_NE(out.find("| N | R m | mode | runs | success |"), std::string::npos) << out;
  EXPECT_NE(out.find("| 2 | 8 | potential | 2 |"), std::string::npos) << out;
  EXPECT_NE(err.find("N=2 potential seed 1: min separation"), std::string::npos) << err;
  EXPECT_NE(err.find("N=2 potential seed 2: min separation"), std::string::npos) << err;
  std::string forked_out, forked_err;
  ASSERT_EQ(runBench(arguments + " --jobs 2 --json " + forked_path, &forked_out, &forked_err), 0)
      << forked_out << forked_err;

  const nlohmann::json serial = readJson(serial_path);
  const nlohmann::json forked = readJson(forked_path);
  ASSERT_EQ(serial.at("runs").size(), 2u) << serial.dump(1);
  ASSERT_EQ(forked.at("runs").size(), 2u) << forked.dump(1);
  for (std::size_t i = 0; i < 2; ++i) {
    const nlohmann::json& row = serial["runs"][i];
    for (const char* field :
         {"agents", "radius_m", "mode", "seed", "scenario", "duration_s", "safety_radius_m",
          "min_separation_m", "min_separation_pair", "min_separation_time_s", "separated",
          "deep_intrusion", "scored_agents", "straight_line_time_s", "goal_time_s",
          "at_goal_at_end", "never_reached", "goal_time_ratio_mean", "success", "solves",
          "fallbacks", "step_cpu_s", "sim_duration_s", "cpu_s_per_sim_s", "wall_time_s"}) {
      EXPECT_TRUE(row.contains(field)) << field;
    }
    EXPECT_EQ(row["seed"], i + 1);
    EXPECT_EQ(row["agents"], 2);
    EXPECT_EQ(row["mode"], "potential");
    EXPECT_EQ(row["solves"], 2 * 80) << "2 agents, 80 steps of 0.1 s";
    EXPECT_EQ(row["success"].get<bool>(),
              row["separated"].get<bool>() && row["at_goal_at_end"].get<int>() == 2);
    EXPECT_EQ(row["separated"].get<bool>(),
              row["min_separation_m"].get<double>() >= row["safety_radius_m"].get<double>());
    // The deterministic part of a run does not depend on the process it ran in.
    const nlohmann::json& same = forked["runs"][i];
    for (const char* field : {"seed", "min_separation_m", "min_separation_time_s", "goal_time_s",
                              "success", "solves", "fallbacks", "at_goal_at_end"}) {
      EXPECT_EQ(row[field], same[field]) << field << " of run " << i;
    }
  }
  ASSERT_EQ(serial.at("summary").size(), 1u);
  const nlohmann::json& summary = serial["summary"][0];
  EXPECT_EQ(summary["runs"], 2);
  EXPECT_EQ(summary["agent_runs"], 4);
  EXPECT_EQ(summary["solves"], 320);
  const double min_a = serial["runs"][0]["min_separation_m"].get<double>();
  const double min_b = serial["runs"][1]["min_separation_m"].get<double>();
  EXPECT_DOUBLE_EQ(summary["min_separation_min_m"].get<double>(), std::min(min_a, min_b));
  EXPECT_DOUBLE_EQ(summary["min_separation_median_m"].get<double>(), 0.5 * (min_a + min_b));
  int successes = 0;
  for (const nlohmann::json& row : serial["runs"]) successes += row["success"].get<bool>() ? 1 : 0;
  EXPECT_EQ(summary["successes"], successes);
  EXPECT_EQ(forked["summary"][0]["successes"], successes);
}

TEST(CollisionBenchTest, RefusesBadFlagValues) {
  struct Case {
    std::string arguments;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"collision --modes potential,sideways", {"--modes", "sideways", "potential"}},
      {"collision --agents 4,8 --radius-m 30,40,50", {"--radius-m", "3 radii for 2 --agents"}},
      {"collision --agents 40 --radius-m 30 --seeds 1", {"--agents 40", "at most 28 agents"}},
      {"collision --agents 1", {"--agents", "1"}},
      {"collision --jobs 0", {"--jobs", "0"}},
      {"collision --seeds 0", {"--seeds", "0"}},
  };
  for (const Case& bad : cases) {
    std::string out, err;
    EXPECT_EQ(runBench(bad.arguments, &out, &err), 2) << bad.arguments << "\n" << out << err;
    for (const std::string& part : bad.expected) {
      EXPECT_NE(err.find(part), std::string::npos) << bad.arguments << ": no \"" << part
                                                   << "\" in: " << err;
    }
  }
}

}  // namespace
}  // namespace dnmpc::bench
