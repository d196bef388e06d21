// Run directories named after the scenario (README "The two commands"): the stem, two launches
// in the same second, and dnmpc-launch itself without --out.
#include "tools/launch/run_directory.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>

#include "tests/support/run_files.h"
#include "tools/launch/child_process.h"

namespace dnmpc {
namespace {

namespace fs = std::filesystem;

std::string freshParent(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("dnmpc_rundir_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir.string();
}

std::set<std::string> entries(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename());
  return names;
}

TEST(RunDirectoryTest, StemKeepsFileNameCharactersOnly) {
  EXPECT_EQ(runDirectoryStem("paper_weak"), "paper_weak");
  EXPECT_EQ(runDirectoryStem("formation_wedge_k-nearest_n8_s7"), "formation_wedge_k-nearest_n8_s7");
  EXPECT_EQ(runDirectoryStem("my run/../x y"), "my_run_.._x_y");
  EXPECT_EQ(runDirectoryStem(""), "run");
  EXPECT_EQ(runDirectoryStem(".."), "run");
}

TEST(RunDirectoryTest, NamedAfterTheScenarioAndNeverSharedWithinASecond) {
  const std::string parent = freshParent("same_second");
  std::tm when{};
  when.tm_year = 2026 - 1900;
  when.tm_mon = 11;
  when.tm_mday = 18;
  when.tm_hour = 9;
  when.tm_min = 5;
  when.tm_sec = 7;
  when.tm_isdst = -1;
  const std::time_t now = std::mktime(&when);  // local time, as the directory names use
  const std::string first = createRunDirectory(parent, "crossing", now);
  const std::string second = createRunDirectory(parent, "crossing", now);
  const std::string third = createRunDirectory(parent, "crossing", now);
  EXPECT_EQ(fs::path(first).filename(), "crossing-20261218-090507");
  EXPECT_EQ(fs::path(second).filename(), "crossing-20261218-090507-2");
  EXPECT_EQ(fs::path(third).filename(), "crossing-20261218-090507-3");
  for (const std::string& dir : {first, second, third}) EXPECT_TRUE(fs::is_directory(dir)) << dir;
  fs::remove_all(parent);
}

TEST(RunDirectoryTest, AParentThatIsAFileIsNamed) {
  const std::string parent = freshParent("file_parent");
  fs::create_directories(fs::path(parent).parent_path());
  { std::ofstream(parent) << "not a directory"; }
  try {
    createRunDirectory(parent, "x", std::time(nullptr));
    ADD_FAILURE() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(parent), std::string::npos) << e.what();
  }
  fs::remove(parent);
}

// Two launches without --out: two directories named after the scenario, each a run.
TEST(RunDirectoryTest, LaunchWithoutOutMakesANewDirectoryPerRun) {
  const std::string parent = freshParent("launch");
  const std::string scenario =
      std::string(std::getenv("DNMPC_SOURCE_DIR") != nullptr ? std::getenv("DNMPC_SOURCE_DIR")
                                                             : DNMPC_SOURCE_DIR_FALLBACK) +
      "/scenarios/paper_weak.yaml";
  for (int run = 0; run < 2; ++run) {
    ChildProcess launch(ChildSpec{"dnmpc-launch",
                                  {DNMPC_LAUNCH_PATH, scenario, "--runs-dir", parent,
                                   "--in-process", "--duration-s", "0.2", "--no-report", "--quiet"},
                                  parent + ".log" + std::to_string(run),
                                  false,
                                  {}});
    ASSERT_TRUE(launch.waitFor(std::chrono::minutes(2)));
    ASSERT_EQ(launch.exitCode(), 0) << testing::readFile(parent + ".log" + std::to_string(run));
  }
  const std::set<std::string> made = entries(parent);
  ASSERT_EQ(made.size(), 2u);
  for (const std::string& name : made) {
    EXPECT_EQ(name.rfind("paper_weak-", 0), 0u) << name;
    EXPECT_TRUE(fs::is_regular_file(fs::path(parent) / name / "trajectories.csv")) << name;
    // The launcher names the directory it made, first and last.
    const std::string log0 = testing::readFile(parent + ".log0");
    const std::string log1 = testing::readFile(parent + ".log1");
    EXPECT_NE((log0 + log1).find("run directory: " + (fs::path(parent) / name).string()),
              std::string::npos);
  }
  // --out and --runs-dir together are refused.
  ChildProcess both(ChildSpec{
      "dnmpc-launch",
      {DNMPC_LAUNCH_PATH, scenario, "--runs-dir", parent, "--out", parent + "/x", "--in-process"},
      parent + ".log_both",
      false,
      {}});
  ASSERT_TRUE(both.waitFor(std::chrono::seconds(30)));
  EXPECT_NE(both.exitCode(), 0);
  EXPECT_NE(testing::readFile(parent + ".log_both").find("--runs-dir"), std::string::npos);
  fs::remove_all(parent);
  for (const char* suffix : {".log0", ".log1", ".log_both"}) fs::remove(parent + suffix);
}

}  // namespace
}  // namespace dnmpc
