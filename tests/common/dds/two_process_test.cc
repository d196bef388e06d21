// Two agents in two processes (dds_discovery_peer) find each other over loopback and
// exchange trajectory packets, started together and with one joining 0.5 s late. The
// discovery times are recorded as test properties, not asserted (speed is for benchmarks).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <string>

#include "tests/common/dds/dds_test_support.h"

namespace dnmpc {
namespace {

struct PeerRun {
  FILE* pipe = nullptr;
  std::string output;
  int exit_code = -1;
};

PeerRun startPeer(int agent_id, int peer_id, int start_delay_ms) {
  const std::string command =
      std::string(DNMPC_DDS_PEER_PATH) + " " + std::to_string(testing::testDomainId()) + " " +
      testing::testPartition() + " " + std::to_string(agent_id) + " " + std::to_string(peer_id) +
      " " + std::to_string(start_delay_ms) + " 8000";
  PeerRun run;
  run.pipe = ::popen(command.c_str(), "r");
  return run;
}

void finish(PeerRun* run) {
  ASSERT_NE(run->pipe, nullptr);
  char buffer[256];
  while (std::fgets(buffer, sizeof(buffer), run->pipe) != nullptr) run->output += buffer;
  const int status = ::pclose(run->pipe);
  run->exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void runPair(int late_start_ms, const std::string& label) {
  PeerRun early = startPeer(1, 2, 0);
  PeerRun late = startPeer(2, 1, late_start_ms);
  finish(&early);
  finish(&late);
  EXPECT_EQ(early.exit_code, 0) << early.output;
  EXPECT_EQ(late.exit_code, 0) << late.output;
  ::testing::Test::RecordProperty(label + "_first_process", early.output);
  ::testing::Test::RecordProperty(label + "_second_process", late.output);
  std::printf("%s: first process %s%s: second process %s", label.c_str(), early.output.c_str(),
              label.c_str(), late.output.c_str());
}

TEST(TwoProcesses, StartedTogetherTheyDiscoverAndExchangePackets) { runPair(0, "together"); }

TEST(TwoProcesses, ALateJoinerDiscoversAndExchangesPackets) { runPair(500, "late_500ms"); }

}  // namespace
}  // namespace dnmpc
