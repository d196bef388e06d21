// The command-line convention of docs/cli.md (tools/cli/command_line.h), checked on every built
// program as a user runs it: --version prints "PROGRAM VERSION (git REVISION)" and exits 0,
// --help (of the program and of each subcommand) ends with the exit codes, an unknown option
// exits 2 with a message on stderr prefixed with the program's name, a bad scenario exits 2
// before anything runs, and dnmpc-launch refuses options that do not apply to the chosen run,
// naming both.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tools/cli/version.h"

namespace {

namespace fs = std::filesystem;

std::string sourceDir() {
  const char* root = std::getenv("DNMPC_SOURCE_DIR");
  return root != nullptr ? root : ".";
}

std::string readFile(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// A directory of its own for each call (ctest runs the cases as parallel processes).
std::string freshDirectory(const std::string& name) {
  static int calls = 0;
  const std::string path = ::testing::TempDir() + "cli_convention_" + name + "_" +
                           std::to_string(getpid()) + "_" + std::to_string(++calls);
  fs::remove_all(path);
  fs::create_directories(path);
  return path;
}

struct Outcome {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs bin/PROGRAM ARGUMENTS from the source directory; stdout and stderr apart.
Outcome run(const std::string& program, const std::string& arguments) {
  const std::string directory = freshDirectory("run");
  const std::string command = "cd '" + sourceDir() + "' && '" DNMPC_BIN_DIR "/" + program + "' " +
                              arguments + " >'" + directory + "/out' 2>'" + directory +
                              "/err' </dev/null";
  const int status = std::system(command.c_str());
  Outcome outcome;
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  outcome.out = readFile(directory + "/out");
  outcome.err = readFile(directory + "/err");
  fs::remove_all(directory);
  return outcome;
}

bool startsWith(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

// A scenario that loads as YAML but fails validation: duration_s must be > 0.
std::string badScenario() {
  const std::string path = freshDirectory("scenario") + "/bad.yaml";
  std::ofstream(path) << "name: bad\nduration_s: -3\n";
  return path;
}

struct Program {
  std::string name;
  std::vector<std::string> subcommands;
  // The arguments with which it reads the scenario BAD (a word replaced by badScenario()) and
  // the directory OUT (a fresh one), empty when the program takes no scenario.
  std::string bad_scenario_arguments;
};

void PrintTo(const Program& program, std::ostream* out) { *out << program.name; }

std::vector<Program> programs() {
  return {
      {"dnmpc-agent", {}, "--scenario BAD --id 1"},
      {"dnmpc-launch", {}, "BAD --out OUT/run --no-report"},
      {"dnmpc-record", {}, "--scenario BAD --out OUT/run"},
      {"dnmpc-sim", {}, "--scenario BAD"},
      {"dnmpc-mission", {}, "--scenario BAD --timeout-s 1"},
      {"dnmpc-profile", {}, ""},
      {"dnmpc-report", {}, "OUT --scenario BAD --no-plots"},
      {"dnmpc-bench",
       {"codec", "nmpc", "collision", "frame", "kkt-capture", "ldlt-order", "model-crossing"},
       "nmpc BAD"},
      {"dnmpc-experiment",
       {"filters", "codecs", "delays", "wire", "disturbances", "latency"},
       "--out OUT --no-plots wire --scenario BAD"},
      {"dnmpc-scenario",
       {"random-crossing", "formation", "transform", "models"},
       "transform --base BAD"},
      {"dnmpc-keys", {"init", "export"}, "init OUT/keystore --scenario BAD"},
      {"dnmpc-driver-example", {}, ""},
      {"dnmpc-monitor", {}, "--scenario BAD"},
  };
}

class CliConventionTest : public ::testing::TestWithParam<Program> {};

TEST_P(CliConventionTest, VersionIsTheProjectsWithTheGitRevision) {
  const Program& program = GetParam();
  const Outcome outcome = run(program.name, "--version");
  EXPECT_EQ(outcome.exit_code, 0) << outcome.err;
  EXPECT_EQ(outcome.out, dnmpc::versionLine(program.name) + "\n");
  EXPECT_TRUE(startsWith(outcome.out, program.name + " " DNMPC_PROJECT_VERSION " (git "))
      << outcome.out;
  EXPECT_STRNE(dnmpc::gitRevision(), "");
  EXPECT_EQ(outcome.err, "");
}

TEST_P(CliConventionTest, HelpEndsWithTheExitCodes) {
  const Program& program = GetParam();
  std::vector<std::string> commands{""};
  for (const std::string& subcommand : program.subcommands) commands.push_back(subcommand + " ");
  for (const std::string& command : commands) {
    const Outcome outcome = run(program.name, command + "--help");
    EXPECT_EQ(outcome.exit_code, 0) << command << outcome.err;
    const std::size_t footer = outcome.out.find("Exit codes:\n  0  success");
    ASSERT_NE(footer, std::string::npos) << command << outcome.out;
    const std::string codes = outcome.out.substr(footer);
    EXPECT_NE(codes.find("\n  1  the run failed"), std::string::npos) << codes;
    EXPECT_NE(codes.find("\n  2  bad usage or bad input"), std::string::npos) << codes;
    if (command.empty()) {
      EXPECT_NE(outcome.out.find("--version"), std::string::npos);
    }
  }
}

TEST_P(CliConventionTest, AnUnknownOptionExitsTwoNamingTheProgram) {
  const Program& program = GetParam();
  std::vector<std::string> commands{""};
  for (const std::string& subcommand : program.subcommands) commands.push_back(subcommand + " ");
  for (const std::string& command : commands) {
    const Outcome outcome = run(program.name, command + "--no-such-option");
    EXPECT_EQ(outcome.exit_code, 2) << command << outcome.err;
    EXPECT_TRUE(startsWith(outcome.err, program.name + ": ")) << command << outcome.err;
    EXPECT_EQ(outcome.out, "") << command;
  }
}

TEST_P(CliConventionTest, ABadScenarioExitsTwoBeforeAnythingRuns) {
  const Program& program = GetParam();
  if (program.bad_scenario_arguments.empty()) GTEST_SKIP() << program.name << " takes no scenario";
  const std::string scenario = badScenario();
  const std::string out = freshDirectory("out");
  std::string arguments = program.bad_scenario_arguments;
  arguments.replace(arguments.find("BAD"), 3, scenario);
  if (arguments.find("OUT") != std::string::npos) arguments.replace(arguments.find("OUT"), 3, out);
  const Outcome outcome = run(program.name, arguments);
  EXPECT_EQ(outcome.exit_code, 2) << arguments << "\n" << outcome.err;
  EXPECT_TRUE(startsWith(outcome.err, program.name + ": ")) << outcome.err;
  EXPECT_NE(outcome.err.find("duration_s"), std::string::npos) << outcome.err;
  // Nothing was made: no run directory, no keystore.
  EXPECT_FALSE(fs::exists(out + "/run"));
  EXPECT_FALSE(fs::exists(out + "/keystore"));
}

INSTANTIATE_TEST_SUITE_P(EveryProgram, CliConventionTest, ::testing::ValuesIn(programs()),
                         [](const ::testing::TestParamInfo<Program>& info) {
                           std::string name = info.param.name.substr(6);  // after "dnmpc-"
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

// dnmpc-launch refuses, before it makes a run directory, an option that means nothing for the
// run chosen, naming the option and what it conflicts with.
TEST(LaunchOptionsTest, OptionsThatDoNotApplyAreRefusedNamingBoth) {
  const std::string keystore = freshDirectory("keystore");
  struct Case {
    std::string arguments;
    std::string option;
    std::string context;
  };
  const std::vector<Case> cases{
      {"--in-process --mode realtime", "--mode realtime", "--in-process"},
      {"--in-process --mode lockstep", "--mode lockstep", "--in-process"},
      {"--in-process --secure", "--secure", "--in-process"},
      {"--in-process --discovery server", "--discovery", "--in-process"},
      {"--in-process --domain 7", "--domain", "--in-process"},
      {"--in-process --partition p", "--partition", "--in-process"},
      {"--in-process --simulator", "--simulator", "--in-process"},
      {"--in-process --max-solve-time-s 1", "--max-solve-time-s", "--in-process"},
      {"--in-process --keystore " + keystore, "--keystore", "--in-process"},
      {"--compensate-latency", "--compensate-latency", "--mode lockstep"},
      {"--added-compute-delay-ms 20", "--added-compute-delay-ms", "--mode lockstep"},
      {"--plan-delivery best-effort", "--plan-delivery best-effort", "--mode lockstep"},
      {"--secure --keystore " + keystore, "--secure", "--keystore"},
  };
  for (const Case& c : cases) {
    const std::string runs = freshDirectory("runs");
    const Outcome outcome =
        run("dnmpc-launch",
            "scenarios/paper_weak.yaml --no-report --runs-dir " + runs + " " + c.arguments);
    EXPECT_EQ(outcome.exit_code, 2) << c.arguments << "\n" << outcome.err;
    EXPECT_TRUE(
        startsWith(outcome.err, "dnmpc-launch: " + c.option + " does not apply with " + c.context))
        << c.arguments << "\n"
        << outcome.err;
    EXPECT_TRUE(fs::is_empty(runs)) << c.arguments << ": a run directory was made";
  }
}

// tools/run-main.sh passes its arguments to dnmpc-launch as they are: the scenario may stand
// anywhere among them (here last, after options with values). In process: no DDS.
TEST(LaunchOptionsTest, TheScenarioMayStandAnywhereAmongTheArguments) {
  const std::string out = freshDirectory("anywhere") + "/run";
  const Outcome outcome =
      run("dnmpc-launch", "--in-process --quiet --no-report --duration-s 0.2 --out " + out +
                              " scenarios/crossing.yaml");
  ASSERT_EQ(outcome.exit_code, 0) << outcome.err;
  EXPECT_NE(readFile(out + "/scenario.yaml").find("name: \"crossing\""), std::string::npos)
      << readFile(out + "/scenario.yaml").substr(0, 300);
}

// Secure by default off loopback (docs/security.md): with a Fast DDS profile that reaches
// beyond loopback (dnmpc-profile's for a LAN address) and no --keystore, every program that
// joins a fleet refuses to start, exit 2, naming the profile, what reaches beyond and
// --insecure. The refusal comes before any participant exists: nothing is sent anywhere. The
// driver template refuses any profile without a keystore.
TEST(SecureByDefaultTest, OffLoopbackWithoutAKeystoreEveryFleetProgramRefusesToStart) {
  const std::string directory = freshDirectory("lan");
  const std::string profile = directory + "/lan.xml";
  const Outcome written =
      run("dnmpc-profile", "--address 10.0.0.2 --peer 10.0.0.3 --out " + profile);
  ASSERT_EQ(written.exit_code, 0) << written.err;
  ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", profile.c_str(), 1);
  const std::vector<std::pair<std::string, std::string>> programs = {
      {"dnmpc-agent", "--scenario scenarios/paper_weak.yaml --id 2"},
      {"dnmpc-record", "--scenario scenarios/paper_weak.yaml --out " + directory + "/run"},
      {"dnmpc-sim", "--scenario scenarios/paper_weak.yaml"},
      {"dnmpc-mission", "--scenario scenarios/paper_weak.yaml --timeout-s 1"},
      {"dnmpc-monitor", "--scenario scenarios/paper_weak.yaml --wait-s 1 --plain"},
  };
  for (const auto& [program, arguments] : programs) {
    const Outcome outcome = run(program, arguments);
    EXPECT_EQ(outcome.exit_code, 2) << program << "\n" << outcome.err;
    EXPECT_TRUE(startsWith(outcome.err, program + ": participant '")) << outcome.err;
    EXPECT_NE(outcome.err.find("the Fast DDS profile " + profile +
                               " reaches beyond loopback (a UDP or TCP transport whitelisted to "
                               "10.0.0.2) and no keystore was given"),
              std::string::npos)
        << program << "\n" << outcome.err;
    EXPECT_NE(outcome.err.find("--insecure"), std::string::npos) << outcome.err;
  }
  // The driver template does the same, for any profile it is given.
  const Outcome driver = run("dnmpc-driver-example", "--vehicle 2");
  EXPECT_EQ(driver.exit_code, 2) << driver.err;
  EXPECT_NE(driver.err.find("dnmpc-driver-example: FASTRTPS_DEFAULT_PROFILES_FILE=" + profile +
                            " puts the driver on a network and no --keystore was given"),
            std::string::npos)
      << driver.err;
  EXPECT_NE(driver.err.find("--insecure"), std::string::npos) << driver.err;
  ::unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  EXPECT_FALSE(fs::exists(directory + "/run"));
}

}  // namespace
