#include "common/analysis/real_time_timing.h"

#include <gtest/gtest.h>

#include <sstream>

namespace dnmpc {
namespace {

std::vector<DaemonStepRow> rowsOf(const std::string& body) {
  std::istringstream csv(
      "t_s,agent,step,mode,tick_lateness_ms,step_wall_ms,overrun,overrun_count,deadline_missed,"
      "delivery_timeouts,silent_neighbours,command_delay_ms,measurement_age_ms,predicted_ms,"
      "skipped_before\n" +
      body);
  return readDaemonCsv(csv, "daemon.csv");
}

TEST(RealTimeTiming, CountsTheRealTimeStepsFromTheWindowOn) {
  const std::vector<DaemonStepRow> rows = rowsOf(
      // before 5 s: left out, overruns and skips included
      "4.9,1,49,realtime,0,150,1,1,1,0,,150,0,0,3\n"
      "4.9,2,49,realtime,0,20,0,0,0,0,,20,0,0,0\n"
      // from 5 s: 4 steps, one overrun that also missed its deadline, one late start
      "5,1,50,realtime,0,120,1,2,1,0,,120,0,0,0\n"
      "5,2,50,realtime,90,30,0,0,1,0,,30,0,0,0\n"
      "5.1,1,51,realtime,0,10,0,2,0,0,,10,0,2,2\n"
      "5.1,2,51,realtime,0,40,0,0,0,0,,40,0,0,0\n");
  const RealTimeTiming timing = realTimeTiming(rows, kRealTimeSettledAfterS);
  EXPECT_EQ(timing.agent_steps, 4u);
  EXPECT_EQ(timing.overruns, 1u);
  EXPECT_EQ(timing.deadline_misses, 2u);
  EXPECT_EQ(timing.skipped_steps, 2u);
  EXPECT_DOUBLE_EQ(timing.overrun_rate, 0.25);
  EXPECT_DOUBLE_EQ(timing.deadline_miss_rate, 0.5);
  EXPECT_DOUBLE_EQ(timing.mean_command_delay_ms, 50.0);
  EXPECT_DOUBLE_EQ(timing.max_command_delay_ms, 120.0);
  EXPECT_DOUBLE_EQ(timing.mean_predicted_ms, 0.5);
}

// The agent processes' CPU from the window on: each agent's CPU between its first and last
// record there over the simulated time between them, summed over the agents; an agent whose CPU
// time falls (a restarted process) or with one record only is left out.
TEST(RealTimeTiming, AgentProcessCpuPerSimulatedSecondFromTheWindowOn) {
  std::istringstream csv(
      "t_s,agent,step,mode,tick_lateness_ms,step_wall_ms,overrun,overrun_count,deadline_missed,"
      "delivery_timeouts,silent_neighbours,command_delay_ms,measurement_age_ms,predicted_ms,"
      "skipped_before,process_cpu_s\n"
      "4.0,1,40,realtime,0,10,0,0,0,0,,10,0,0,0,0.5\n"  // before the window: not counted
      "5.0,1,50,realtime,0,10,0,0,0,0,,10,0,0,0,1.0\n"
      "5.0,2,50,realtime,0,10,0,0,0,0,,10,0,0,0,2.0\n"
      "6.0,1,60,realtime,0,10,0,0,0,0,,10,0,0,0,1.02\n"
      "6.0,2,60,realtime,0,10,0,0,0,0,,10,0,0,0,0.01\n"  // agent 2 restarted: left out
      "7.0,1,70,realtime,0,10,0,0,0,0,,10,0,0,0,1.06\n"
      "7.0,2,70,realtime,0,10,0,0,0,0,,10,0,0,0,0.04\n"
      "7.0,3,70,realtime,0,10,0,0,0,0,,10,0,0,0,9.0\n");  // one record: no interval
  const RealTimeTiming timing = realTimeTiming(readDaemonCsv(csv, "daemon.csv"), 5.0);
  EXPECT_EQ(timing.agent_steps, 7u);
  EXPECT_EQ(timing.cpu_agents, 1);
  // agent 1: 0.06 CPU s in 2 s
  EXPECT_NEAR(timing.cpu_s_per_sim_s_per_agent, 0.03, 1e-12);
}

TEST(RealTimeTiming, ADaemonCsvWithoutProcessCpuHasNoCpuFigure) {
  const RealTimeTiming timing = realTimeTiming(
      rowsOf("5,1,50,realtime,0,10,0,0,0,0,,10,0,0,0\n6,1,60,realtime,0,10,0,0,0,0,,10,0,0,0\n"),
      5.0);
  EXPECT_EQ(timing.agent_steps, 2u);
  EXPECT_EQ(timing.cpu_agents, 0);
  EXPECT_EQ(timing.cpu_s_per_sim_s_per_agent, 0.0);
}

TEST(RealTimeTiming, LockstepRowsAndAnEmptyWindowGiveNoSteps) {
  const RealTimeTiming lockstep =
      realTimeTiming(rowsOf("6,1,60,lockstep,0,1,0,0,0,0,,0,0,0,0\n"), 5.0);
  EXPECT_EQ(lockstep.agent_steps, 0u);
  EXPECT_EQ(lockstep.overrun_rate, 0.0);
  const RealTimeTiming early =
      realTimeTiming(rowsOf("1,1,10,realtime,0,200,1,1,1,0,,200,0,0,0\n"), 5.0);
  EXPECT_EQ(early.agent_steps, 0u);
  EXPECT_EQ(early.overruns, 0u);
}

}  // namespace
}  // namespace dnmpc
