// dnmpc-bench nmpc: counts in its JSON agree with the run (solves = agents x steps, statuses sum
// to the solves), the chosen linear solver is the one reported, bad values are refused.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace {

std::string sourceDir() {
  const char* root = std::getenv("DNMPC_SOURCE_DIR");
  return root != nullptr ? root : ".";
}

int runBench(const std::string& arguments, std::string* output) {
  FILE* pipe =
      popen((std::string(DNMPC_BENCH_EXECUTABLE) + " " + arguments + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output->append(buffer);
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int jsonInt(const std::string& json, const std::string& key) {
  std::smatch match;
  const std::regex pattern("\"" + key + "\":([0-9]+)");
  return std::regex_search(json, match, pattern) ? std::stoi(match[1]) : -1;
}

class BenchTest : public ::testing::TestWithParam<const char*> {};

TEST_P(BenchTest, NmpcReportsTheRunItTimed) {
  const std::string solver = GetParam();
  const std::string json_path = ::testing::TempDir() + "bench_" + solver + ".json";
  std::string output;
  ASSERT_EQ(runBench("nmpc " + sourceDir() + "/scenarios/paper_weak.yaml --duration-s 1" +
                         " --linear-solver " + solver + " --json " + json_path,
                     &output),
            0)
      << output;
  std::ifstream file(json_path);
  ASSERT_TRUE(file) << json_path;
  std::stringstream buffer;
  buffer << file.rdbuf();
  const std::string json = buffer.str();
  EXPECT_NE(json.find("\"linear_solver\":\"" + solver + "\""), std::string::npos) << json;
  EXPECT_EQ(jsonInt(json, "agents"), 5);
  EXPECT_EQ(jsonInt(json, "solves"), 5 * 10) << "5 agents, 10 steps of 0.1 s";
  const std::size_t statuses = json.find("\"statuses\":{");
  ASSERT_NE(statuses, std::string::npos);
  int total = 0;
  const std::regex count("\"[a-z_]+\":([0-9]+)");
  const std::string tail = json.substr(statuses + 12);
  for (std::sregex_iterator it(tail.begin(), tail.end(), count), end; it != end; ++it) {
    total += std::stoi((*it)[1]);
  }
  EXPECT_EQ(total, 50) << json;
  EXPECT_NE(output.find("linear solver " + solver), std::string::npos) << output;
}

INSTANTIATE_TEST_SUITE_P(EachLinearSolver, BenchTest, ::testing::Values("ldlt", "mumps"));

TEST(BenchCommandLineTest, RefusesAnUnknownLinearSolver) {
  std::string output;
  EXPECT_NE(runBench("nmpc --linear-solver ma57", &output), 0);
  EXPECT_NE(output.find("--linear-solver"), std::string::npos) << output;
  EXPECT_NE(output.find("ma57"), std::string::npos) << output;
}

}  // namespace
