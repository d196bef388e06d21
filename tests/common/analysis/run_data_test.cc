#include "common/analysis/run_data.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "tests/common/analysis/synthetic_run.h"

namespace dnmpc {
namespace {

using testing::freshDirectory;
using testing::syntheticPairRun;

// The message of the RunDataError fn throws; fails the test when it throws none.
template <typename Function>
std::string errorOf(Function fn) {
  try {
    fn();
  } catch (const RunDataError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no RunDataError";
  return "";
}

TEST(RunDataTest, ReadsBackWhatTheRunWriterWrote) {
  const std::string dir = freshDirectory("run_data_round_trip");
  testing::SyntheticPairRun written = syntheticPairRun();
  written.steps[3].fallback = true;
  written.steps[3].fallback_reason = 1;
  written.steps[3].fallback_plan = 2;
  written.steps[3].solver_status = 2;
  written.steps[3].filter_bound_met = true;
  written.steps[3].potential = 0.25;
  written.steps[3].collision_terms = 1;
  written.steps[3].solver_retries = 1;
  written.steps[3].state(kTheta) = -1.0 / 3.0;
  testing::writeRun(dir, "", written.steps, written.packets);

  const RunData run = readRunDirectory(dir);
  ASSERT_EQ(run.steps.size(), written.steps.size());
  for (std::size_t k = 0; k < run.steps.size(); ++k) {
    const AgentStepReport& a = written.steps[k];
    const AgentStepReport& b = run.steps[k];
    EXPECT_EQ(b.agent_id, a.agent_id);
    EXPECT_EQ(b.stamp_ns, a.stamp_ns);
    // %.12g in the files: 12 significant digits survive.
    EXPECT_LT((b.state - a.state).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_LT((b.input - a.input).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_DOUBLE_EQ(b.cost, a.cost);
    EXPECT_DOUBLE_EQ(b.potential, a.potential);
    EXPECT_EQ(b.solver_status, a.solver_status);
    EXPECT_EQ(b.fallback, a.fallback);
    EXPECT_EQ(b.fallback_reason, a.fallback_reason);
    EXPECT_EQ(b.fallback_plan, a.fallback_plan);
    EXPECT_EQ(b.collision_terms, a.collision_terms);
    EXPECT_EQ(b.solver_retries, a.solver_retries);
    EXPECT_EQ(b.filter_bound_met, a.filter_bound_met);
    EXPECT_NEAR(b.solve_time_s, a.solve_time_s, 1e-12);
    EXPECT_NEAR(b.step_cpu_time_s, a.step_cpu_time_s, 1e-12);
    EXPECT_EQ(b.payload_floats, a.payload_floats);
    EXPECT_EQ(b.overhead_floats, a.overhead_floats);
    EXPECT_EQ(b.wire_bytes, a.wire_bytes);
  }
  ASSERT_EQ(run.packets.size(), written.packets.size());
  const PacketEvent& malformed = run.packets.back();
  EXPECT_EQ(malformed.kind, PacketEventKind::kDropped);
  // The writer replaces commas in reasons; this one has none, so it is unchanged.
  EXPECT_EQ(malformed.reason, "malformed: payload size");
  EXPECT_EQ(malformed.time_ns, testing::nanoseconds(0.9));
  EXPECT_DOUBLE_EQ(run.packets[run.packets.size() - 3].age_s, 0.5);
}

TEST(RunDataTest, ABadNumberNamesFileLineAndColumn) {
  std::istringstream trajectories(std::string(kTrajectoriesHeader) +
                                  "\n0,1,0,0,0,0,0,0,0,0\n0.1,1,0,0,0,0,0,0,0,0\n");
  std::vector<AgentStepReport> reports = readTrajectoriesCsv(trajectories, "t.csv");
  ASSERT_EQ(reports.size(), 2u);
  std::istringstream steps(std::string(kStepsHeader) +
                           "\n0,1,1,0,0,1,1,0,0,0,1,0,0,0,0,0,0,0,0,84,6,413,1\n"
                           "0.1,1,abc,0,0,1,1,0,0,0,1,0,0,0,0,0,0,0,0,84,6,413,1\n");
  EXPECT_EQ(errorOf([&] { readStepsCsv(steps, "steps.csv", &reports); }),
            "steps.csv:3:3: (cost) expected a number, found 'abc'");
}

TEST(RunDataTest, AMissingColumnIsNamed) {
  std::istringstream csv("t_s,agent,x_m,vx_mps,vy_mps,theta_rad,omega_radps,u_right_n,u_left_n\n");
  const std::string message = errorOf([&] { readTrajectoriesCsv(csv, "trajectories.csv"); });
  EXPECT_NE(message.find("trajectories.csv:1:"), std::string::npos) << message;
  EXPECT_NE(message.find("missing column 'y_m'"), std::string::npos) << message;
}

TEST(RunDataTest, WrongFieldCountAndUnknownEventAreRejected) {
  std::istringstream short_row(std::string(kTrajectoriesHeader) + "\n0,1,0,0\n");
  EXPECT_NE(errorOf([&] {
              readTrajectoriesCsv(short_row, "t.csv");
            }).find("t.csv:2: expected 10 comma-separated fields"),
            std::string::npos);
  std::istringstream packets(std::string(kPacketsHeader) + "\n0,lost,1,1,1,0,0,0,413,\n");
  EXPECT_EQ(errorOf([&] { readPacketsCsv(packets, "p.csv"); }),
            "p.csv:2:2: (event) expected sent, relayed, accepted or dropped, found 'lost'");
}

TEST(RunDataTest, StepsMustPairWithTrajectories) {
  std::istringstream trajectories(std::string(kTrajectoriesHeader) + "\n0,1,0,0,0,0,0,0,0,0\n");
  std::vector<AgentStepReport> reports = readTrajectoriesCsv(trajectories, "t.csv");
  std::istringstream other_agent(std::string(kStepsHeader) +
                                 "\n0,2,1,0,0,1,1,0,0,0,1,0,0,0,0,0,0,0,0,84,6,413,1\n");
  EXPECT_EQ(errorOf([&] { readStepsCsv(other_agent, "s.csv", &reports); }),
            "s.csv:2:2: (agent) expected agent 1 as in trajectories.csv, found 2");
  std::istringstream empty(std::string(kStepsHeader) + "\n");
  EXPECT_NE(errorOf([&] {
              readStepsCsv(empty, "s.csv", &reports);
            }).find("has 0 rows but trajectories.csv has 1"),
            std::string::npos);
}

TEST(RunDataTest, AMissingDirectoryIsNamed) {
  const std::string message = errorOf([] { readRunDirectory("/nonexistent/run"); });
  EXPECT_NE(message.find("/nonexistent/run/trajectories.csv: cannot be opened"), std::string::npos)
      << message;
}

TEST(RunDataTest, SecondsRoundToTheNanosecondTheyCameFrom) {
  EXPECT_EQ(secondsToNanoseconds(79.9), 79'900'000'000);
  EXPECT_EQ(secondsToNanoseconds(0.30000000000000004), 300'000'000);
}

// simulator.csv (dnmpc-sim) reads back as SimulatorLogWriter wrote it; a held step has no
// offset, and a row that says otherwise is named.
TEST(RunDataTest, SimulatorRowsReadBackAndAnInconsistentHoldIsNamed) {
  const std::string dir = freshDirectory("run_data_simulator");
  SimulatedVehicleRow commanded;
  commanded.stamp_ns = 300'000'000;
  commanded.agent_id = 4;
  commanded.state << 1.5, 3.0, -2.25, 0.5, 0.125, -0.0625;
  commanded.input << 2.5, -1.0;
  commanded.commands = 2;
  commanded.command_offset_s = 0.0375;
  SimulatedVehicleRow held = commanded;
  held.stamp_ns = 400'000'000;
  held.commands = 0;
  held.command_offset_s = -1.0;
  {
    SimulatorLogWriter writer(dir);
    writer.write(commanded);
    writer.write(held);
  }
  const std::vector<SimulatedVehicleRow> rows = readSimulatorFile(dir);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].stamp_ns, commanded.stamp_ns);
  EXPECT_EQ(rows[0].agent_id, 4);
  EXPECT_EQ(rows[0].state, commanded.state);
  EXPECT_EQ(rows[0].input, commanded.input);
  EXPECT_EQ(rows[0].commands, 2);
  EXPECT_EQ(rows[0].command_offset_s, 0.0375);
  EXPECT_LT(rows[1].command_offset_s, 0.0);
  EXPECT_EQ(rows[1].commands, 0);
  std::istringstream bad(std::string(kSimulatorHeader) + "\n0,1,0,0,0,0,0,0,0,0,1,,0\n");
  EXPECT_EQ(errorOf([&] { readSimulatorCsv(bad, "s.csv"); }),
            "s.csv:2:13: (held) expected 1 exactly when command_offset_s is empty");
}

// daemon.csv's columns as the analyses use them; a negative skip count is named.
TEST(RunDataTest, DaemonRowsReadTheirTimingColumns) {
  const std::string header =
      "t_s,agent,step,mode,tick_lateness_ms,step_wall_ms,overrun,overrun_count,deadline_missed,"
      "delivery_timeouts,silent_neighbours,command_delay_ms,measurement_age_ms,predicted_ms,"
      "skipped_before";
  std::istringstream csv(header + "\n0.5,2,5,realtime,1.5,120,1,1,1,0,3;4,42.5,0,40,2\n");
  const std::vector<DaemonStepRow> rows = readDaemonCsv(csv, "d.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].time_ns, 500'000'000);
  EXPECT_EQ(rows[0].agent_id, 2);
  EXPECT_TRUE(rows[0].real_time);
  EXPECT_DOUBLE_EQ(rows[0].step_wall_s, 0.12);
  EXPECT_TRUE(rows[0].overrun);
  EXPECT_TRUE(rows[0].deadline_missed);
  EXPECT_DOUBLE_EQ(rows[0].command_delay_s, 0.0425);
  EXPECT_DOUBLE_EQ(rows[0].predicted_s, 0.04);
  EXPECT_EQ(rows[0].skipped_before, 2u);
  EXPECT_EQ(rows[0].process_cpu_s, -1.0) << "no process_cpu_s column: unknown";
  std::istringstream bad(header + "\n0.5,2,5,realtime,1.5,120,1,1,1,0,,42.5,0,40,-1\n");
  EXPECT_EQ(errorOf([&] { readDaemonCsv(bad, "d.csv"); }),
            "d.csv:2:15: (skipped_before) expected a step count >= 0");
  std::istringstream with_cpu(header +
                              ",process_cpu_s\n0.5,2,5,realtime,1.5,120,1,1,1,0,,42.5,0,40,2,"
                              "3.25\n");
  EXPECT_EQ(readDaemonCsv(with_cpu, "d.csv").at(0).process_cpu_s, 3.25);
  std::istringstream empty_cpu(header +
                               ",process_cpu_s\n0.5,2,5,realtime,1.5,120,1,1,1,0,,42.5,0,40,2,\n");
  EXPECT_EQ(readDaemonCsv(empty_cpu, "d.csv").at(0).process_cpu_s, -1.0) << "empty: unknown";
  std::istringstream negative_cpu(
      header + ",process_cpu_s\n0.5,2,5,realtime,1.5,120,1,1,1,0,,42.5,0,40,2,-1\n");
  EXPECT_EQ(errorOf([&] { readDaemonCsv(negative_cpu, "d.csv"); }),
            "d.csv:2:16: (process_cpu_s) expected a CPU time >= 0");
  std::istringstream nan_cpu(header +
                             ",process_cpu_s\n0.5,2,5,realtime,1.5,120,1,1,1,0,,42.5,0,40,2,nan\n");
  EXPECT_EQ(errorOf([&] { readDaemonCsv(nan_cpu, "d.csv"); }),
            "d.csv:2:16: (process_cpu_s) expected a finite number, found 'nan'");
}

}  // namespace
}  // namespace dnmpc
