// The driver template (dnmpc-driver-example) in real time against the agent's side of the
// vehicle interface (the project's endpoints in vehicle 4's partition, as dnmpc-agent
// --external-vehicle has them): it writes measurement k at the start + k T, applies the
// commands as they arrive, and its command watchdog applies zero thrust once no command came
// for --command-timeout-s, says so, and lets go at the next command.
// Network safety: loopback only (the template's default transport, the test's participant).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "agent/daemon_protocol.h"
#include "common/dds/endpoints.h"
#include "common/dds/participant.h"
#include "tests/common/dds/dds_test_support.h"
#include "tests/support/run_files.h"
#include "tools/launch/child_process.h"

namespace dnmpc {
namespace {

using testing::readFile;
using testing::testPartition;

constexpr std::int64_t kStep_ns = 100'000'000;

// The seconds after "marker" in `log` ("... at 0.712 s ..."), or -1.
double secondsAfter(const std::string& log, const std::string& marker) {
  const std::size_t at = log.find(marker);
  if (at == std::string::npos) return -1.0;
  return std::stod(log.substr(at + marker.size()));
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++count;
  }
  return count;
}

// Commands of (2, 2) N for steps 0..4, then none until step 15's (1, 1) N, then none. With a
// 0.3 s timeout the watchdog engages between 0.7 s (the step 4 command's arrival, plus 0.3 s)
// and step 10; from the step after it, the measured speed falls every step (damping alone),
// where the held 4 N would have kept it rising; step 15's command releases it, and 0.3 s after
// that one it engages again: two stops.
TEST(DriverTemplate, TheWatchdogStopsTheVehicleWhenCommandsStop) {
  const std::string log_path = ::testing::TempDir() + "/dnmpc_driver_template_" +
                               std::to_string(::getpid()) + ".log";
  ParticipantOptions options = testing::testParticipantOptions("agent_side");
  DdsParticipant agent(options);
  const std::vector<std::string> vehicle = {vehiclePartition(testPartition(), 4)};
  DdsReader<VehicleMeasurement> measurements(agent, TopicTraits<VehicleMeasurement>::readerQos(),
                                             std::nullopt, agent.subscriberIn(vehicle));
  DdsWriter<VehicleCommand> commands(agent, TopicTraits<VehicleCommand>::writerQos(),
                                     agent.publisherIn(vehicle));
  const std::int64_t start_ns = unixNow_ns() + 1'500'000'000;
  ChildSpec spec;
  spec.name = "driver template";
  spec.argv = {DNMPC_DRIVER_EXAMPLE_PATH, "--vehicle", "4", "--domain",
               std::to_string(testing::testDomainId()), "--partition", testPartition(),
               "--mode", "realtime", "--start-at-unix-ns", std::to_string(start_ns),
               "--duration-s", "2.5", "--command-timeout-s", "0.3", "--discovery-timeout-s", "20"};
  spec.output_path = log_path;
  ChildProcess driver(spec);
  std::map<std::int64_t, VehicleMeasurement> measured;  // by step
  std::vector<VehicleMeasurement> taken;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (driver.running()) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << readFile(log_path);
    measurements.waitForMessages(std::chrono::milliseconds(20));
    taken.clear();
    measurements.take(&taken);
    for (const VehicleMeasurement& measurement : taken) {
      EXPECT_EQ(measurement.agent_id, 4);
      EXPECT_EQ(measurement.stamp_ns % kStep_ns, 0);
      const std::int64_t k = measurement.stamp_ns / kStep_ns;
      measured[k] = measurement;
      if (k <= 4 || k == 15) {
        VehicleCommand command;
        command.agent_id = 4;
        command.stamp_ns = measurement.stamp_ns;
        command.measurement_stamp_ns = measurement.stamp_ns;
        command.apply_at_ns = measurement.stamp_ns;
        command.input = k == 15 ? Input(1.0, 1.0) : Input(2.0, 2.0);
        EXPECT_TRUE(commands.write(command));
      }
    }
  }
  // What was still on its way when the driver ended (it waits for the acknowledgements).
  measurements.waitForMessages(std::chrono::milliseconds(200));
  taken.clear();
  measurements.take(&taken);
  for (const VehicleMeasurement& measurement : taken) measured[measurement.stamp_ns / kStep_ns] = measurement;
  const std::string log = readFile(log_path);
  ASSERT_EQ(driver.exitCode(), 0) << log;
  EXPECT_EQ(occurrences(log, "watchdog: no command for"), 2u) << log;
  const double engaged_s = secondsAfter(log, " s at ");
  EXPECT_GE(engaged_s, 0.7) << log;
  EXPECT_LT(engaged_s, 1.0) << log;
  const std::string released = "watchdog: a command again at ";
  const double released_s = secondsAfter(log, released);
  EXPECT_GE(released_s, 1.5) << log;
  const std::size_t after_release = log.find(released);
  ASSERT_NE(after_release, std::string::npos) << log;
  EXPECT_GE(secondsAfter(log.substr(after_release), " s at "), released_s + 0.3) << log;
  EXPECT_NE(log.find("done: 25 measurements written, 6 commands taken, 0 dropped, 2 watchdog "
                     "stops"),
            std::string::npos)
      << log;
  ASSERT_EQ(measured.size(), 25u) << log;
  auto speed = [&](std::int64_t k) {
    return std::hypot(measured.at(k).state(kVx), measured.at(k).state(kVy));
  };
  // Thrust held up to the stop: rising; from the step after it to the release: falling.
  EXPECT_GT(speed(6), speed(5));
  EXPECT_GT(speed(7), speed(6));
  const auto first_stopped = static_cast<std::int64_t>(std::ceil(engaged_s * 10.0)) + 1;
  for (std::int64_t k = first_stopped; k <= 15; ++k) {
    EXPECT_LT(speed(k), speed(k - 1)) << "step " << k << "\n" << log;
  }
  std::filesystem::remove(log_path);
}

}  // namespace
}  // namespace dnmpc
