// The recorder writes step logs that arrive in any order in the in-process closed loop's
// order, waits for the records a step needs, and loses nothing when agents die.
#include "tools/record/recording_assembler.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace dnmpc {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

int lineCount(const std::string& path) {
  const std::string text = readFile(path);
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("dnmpc_assembler_" + std::to_string(::getpid()) + "_" + name)) {
    std::filesystem::remove_all(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

PacketEvent event(PacketEventKind kind, int agent, int origin, std::uint64_t sequence,
                  std::int64_t time_ns, const std::string& reason = "") {
  PacketEvent e;
  e.kind = kind;
  e.agent_id = agent;
  e.origin_id = origin;
  e.sender_id = origin;
  e.sequence = sequence;
  e.time_ns = time_ns;
  e.age_s = 0.25;
  e.wire_bytes = 424;
  e.reason = reason;
  return e;
}

// A record as a daemon would send it: a sent event, an accepted one from the other agent,
// a plan on even steps, and a late drop of the other agent's previous packet.
AgentStepLog makeLog(int agent, int other, std::uint64_t step) {
  const std::int64_t now_ns = static_cast<std::int64_t>(step) * 100'000'000;
  AgentStepLog log;
  log.agent_id = agent;
  log.step = step;
  log.report.agent_id = agent;
  log.report.stamp_ns = now_ns;
  log.report.state << agent, step, -agent, 0.5, 0.1 * agent, 0.0;
  log.report.input << 1.0 + agent, -1.0;
  log.report.cost = 10.0 * agent + step;
  if (step > 0) {
    log.events.push_back(event(PacketEventKind::kAccepted, agent, other, step - 1, now_ns));
    log.arrival_drops.push_back(
        event(PacketEventKind::kDropped, agent, other, step - 1, now_ns + 50'000'000, "late"));
  }
  log.events.push_back(event(PacketEventKind::kSent, agent, agent, step, now_ns));
  log.has_plan = step % 2 == 0;
  if (log.has_plan) {
    log.plan.stamp_ns = now_ns;
    log.plan.states = StateSamples::Constant(kStateSize, 3, agent + 0.5 * step);
  }
  log.mode = DaemonMode::kRealTime;
  log.overrun = step == 1;
  log.overrun_count = step >= 1 ? 1 : 0;
  return log;
}

AgentStepLog makeFinal(int agent, int other, std::uint64_t steps) {
  AgentStepLog log;
  log.agent_id = agent;
  log.step = steps;
  log.final_record = true;
  log.arrival_drops.push_back(event(PacketEventKind::kDropped, agent, other, steps - 1,
                                    static_cast<std::int64_t>(steps) * 100'000'000, "late"));
  return log;
}

// The closed loop's order: per step, every agent's events, report and plan, then every
// agent's drops of the packets sent at that step.
void writeReference(const std::string& directory, const std::vector<int>& ids,
                    std::uint64_t steps) {
  RunWriter writer(directory, 2);
  for (std::uint64_t n = 0; n < steps; ++n) {
    for (int id : ids) {
      const AgentStepLog log = makeLog(id, id == ids[0] ? ids[1] : ids[0], n);
      for (const PacketEvent& e : log.events) writer.writePacketEvent(e);
      writer.writeStep(log.report);
      if (log.has_plan) writer.writePlan(id, n, log.plan);
    }
    for (int id : ids) {
      const int other = id == ids[0] ? ids[1] : ids[0];
      const AgentStepLog next =
          n + 1 < steps ? makeLog(id, other, n + 1) : makeFinal(id, other, steps);
      for (const PacketEvent& e : next.arrival_drops) writer.writePacketEvent(e);
    }
  }
  writer.flush();
}

TEST(RecordingAssembler, ShuffledRecordsGiveTheClosedLoopsFiles) {
  const std::vector<int> ids = {7, 3};  // scenario order, not id order
  const std::uint64_t steps = 4;
  TempDir expected("expected");
  writeReference(expected.path(), ids, steps);

  std::vector<AgentStepLog> logs;
  for (std::uint64_t n = 0; n < steps; ++n) {
    logs.push_back(makeLog(7, 3, n));
    logs.back().process_cpu_s = 0.125 * static_cast<double>(n + 1);
    logs.push_back(makeLog(3, 7, n));
    // A CPU time that cannot be one is written empty (unknown).
    logs.back().process_cpu_s = n == 1 ? std::numeric_limits<double>::quiet_NaN() : -1.0;
  }
  logs.push_back(makeFinal(7, 3, steps));
  logs.push_back(makeFinal(3, 7, steps));
  std::mt19937 random(42);
  std::shuffle(logs.begin(), logs.end(), random);

  TempDir actual("shuffled");
  {
    RunWriter writer(actual.path(), 2);
    std::ofstream daemon_csv(actual.path() + "/daemon.csv");
    RecordingAssembler assembler(ids, &writer, &daemon_csv);
    for (AgentStepLog& log : logs) {
      assembler.add(std::move(log));
      assembler.writeComplete();
    }
    EXPECT_TRUE(assembler.allFinished());
    EXPECT_EQ(assembler.nextStep(), steps);  // every step block written before writeAll
    assembler.writeAll();
    EXPECT_EQ(assembler.stats().records, 2 * steps);
    EXPECT_EQ(assembler.stats().final_records, 2u);
    EXPECT_EQ(assembler.stats().steps_written, steps);
    EXPECT_EQ(assembler.stats().real_time_steps, 2 * steps);
    EXPECT_EQ(assembler.stats().overrun_steps, 2u);
    EXPECT_EQ(assembler.stats().late_records, 0u);
  }
  for (const char* file : {"trajectories.csv", "steps.csv", "packets.csv", "plans.csv"}) {
    EXPECT_EQ(readFile(actual.path() + "/" + file), readFile(expected.path() + "/" + file)) << file;
  }
  // daemon.csv: header and one row per step record, overrun flag of step 1 set.
  EXPECT_EQ(lineCount(actual.path() + "/daemon.csv"), 1 + 2 * static_cast<int>(steps));
  const std::string daemon = readFile(actual.path() + "/daemon.csv");
  EXPECT_NE(daemon.find(",7,1,realtime,"), std::string::npos);
  // The agent's process CPU is the last column, on its own row: agent 7 sent 0.125 (n + 1) s at
  // step n; agent 3's NaN and -1 are left empty.
  EXPECT_EQ(daemon.substr(0, daemon.find('\n')), kDaemonStepsHeader);
  std::istringstream lines(daemon);
  std::string line;
  int rows_of_7 = 0;
  int rows_of_3 = 0;
  std::getline(lines, line);  // the header
  while (std::getline(lines, line)) {
    std::vector<std::string> fields;
    std::istringstream row(line);
    for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
    if (line.back() == ',') fields.push_back("");  // getline drops an empty last field
    ASSERT_GE(fields.size(), 3u) << line;
    const std::string& cpu = fields.back();
    if (fields[1] == "7") {
      ++rows_of_7;
      ASSERT_FALSE(cpu.empty()) << line;
      EXPECT_EQ(std::stod(cpu), 0.125 * (std::stod(fields[2]) + 1.0)) << line;
    } else {
      ++rows_of_3;
      EXPECT_EQ(cpu, "") << line;
    }
  }
  EXPECT_EQ(rows_of_7, static_cast<int>(steps));
  EXPECT_EQ(rows_of_3, static_cast<int>(steps));
}

TEST(RecordingAssembler, AStepWaitsForEveryAgentAndForTheDropsOfTheNextRecord) {
  TempDir directory("waits");
  RunWriter writer(directory.path(), 2);
  RecordingAssembler assembler({1, 2}, &writer, nullptr);
  assembler.add(makeLog(1, 2, 0));
  assembler.writeComplete();
  EXPECT_EQ(assembler.nextStep(), 0u);  // agent 2's step 0 missing
  assembler.add(makeLog(2, 1, 0));
  assembler.add(makeLog(1, 2, 1));
  assembler.writeComplete();
  EXPECT_EQ(assembler.nextStep(), 0u);  // agent 2's step 1 (its drops of step 0) missing
  assembler.add(makeLog(2, 1, 1));
  assembler.writeComplete();
  EXPECT_EQ(assembler.nextStep(), 1u);
  writer.flush();
  EXPECT_EQ(lineCount(directory.path() + "/trajectories.csv"), 1 + 2);
}

TEST(RecordingAssembler, AGoneAgentIsNoLongerWaitedForAndNothingReceivedIsLost) {
  TempDir directory("gone");
  RunWriter writer(directory.path(), 2);
  RecordingAssembler assembler({1, 2}, &writer, nullptr);
  for (std::uint64_t n = 0; n < 3; ++n) assembler.add(makeLog(1, 2, n));
  assembler.add(makeLog(2, 1, 0));  // then agent 2 dies
  assembler.writeComplete();
  EXPECT_EQ(assembler.nextStep(), 0u);
  assembler.markGone(2);
  EXPECT_TRUE(assembler.isGone(2));
  assembler.writeComplete();
  EXPECT_EQ(assembler.nextStep(), 2u);  // steps 0 and 1 (step 2 waits for agent 1's drops)
  EXPECT_FALSE(assembler.allFinished());
  assembler.add(makeFinal(1, 2, 3));
  EXPECT_TRUE(assembler.allFinished());
  // A record of the dead agent that arrives after its step was written is still written.
  assembler.add(makeLog(2, 1, 1));
  EXPECT_EQ(assembler.stats().late_records, 1u);
  assembler.add(makeLog(2, 1, 1));
  EXPECT_EQ(assembler.stats().duplicate_records, 1u);
  assembler.writeAll();
  EXPECT_EQ(lineCount(directory.path() + "/trajectories.csv"), 1 + 3 + 2);
  EXPECT_EQ(assembler.stats().records_per_agent.at(1), 3u);
  EXPECT_EQ(assembler.stats().records_per_agent.at(2), 2u);
  EXPECT_EQ(assembler.stats().last_step_per_agent.at(2), 1u);
}

TEST(RecordingAssembler, ARejoinedAgentIsWaitedForAgainFromItsRejoinStepOnly) {
  TempDir directory("rejoined");
  RunWriter writer(directory.path(), 2);
  RecordingAssembler assembler({1, 2}, &writer, nullptr);
  assembler.add(makeLog(1, 2, 0));
  assembler.add(makeLog(2, 1, 0));  // agent 2 dies after step 0 ...
  assembler.markGone(2);
  for (std::uint64_t n = 1; n < 4; ++n) assembler.add(makeLog(1, 2, n));
  assembler.writeComplete();
  EXPECT_EQ(assembler.nextStep(), 3u);  // step 3 waits for agent 1's step 4 (its drops)
  // ... and its restarted process is back from step 4: step 3 is not waited for, step 4 is.
  assembler.markBack(2, 4);
  EXPECT_FALSE(assembler.isGone(2));
  assembler.add(makeLog(1, 2, 4));
  assembler.writeComplete();
  EXPECT_EQ(assembler.nextStep(), 4u);
  assembler.add(makeLog(1, 2, 5));
  assembler.writeComplete();
  EXPECT_EQ(assembler.nextStep(), 4u);  // agent 2's step 4 missing
  assembler.add(makeLog(2, 1, 4));
  assembler.add(makeLog(2, 1, 5));
  assembler.writeComplete();
  EXPECT_EQ(assembler.nextStep(), 5u);
  assembler.add(makeFinal(1, 2, 6));
  assembler.add(makeFinal(2, 1, 6));
  EXPECT_TRUE(assembler.allFinished());
  assembler.writeAll();
  EXPECT_EQ(assembler.stats().late_records, 0u);
  EXPECT_EQ(assembler.stats().records_per_agent.at(2), 3u);  // steps 0, 4 and 5
  EXPECT_EQ(lineCount(directory.path() + "/trajectories.csv"), 1 + 6 + 3);
}

// A real-time agent more than a step behind skips the late steps and says so in its next
// record: those steps are written without it as soon as that record is in, its drops of the
// packets it sent before the gap (carried by that record) are written, and nothing waits for
// the steps it never ran.
TEST(RecordingAssembler, StepsAnAgentSkippedAreNotWaitedFor) {
  TempDir directory("skipped");
  RunWriter writer(directory.path(), 2);
  std::ostringstream daemon_csv;
  RecordingAssembler assembler({1, 2}, &writer, &daemon_csv);
  for (std::uint64_t n = 0; n < 6; ++n) assembler.add(makeLog(1, 2, n));
  assembler.add(makeLog(2, 1, 0));
  assembler.add(makeLog(2, 1, 1));
  assembler.writeComplete();
  EXPECT_EQ(assembler.nextStep(), 1u);  // step 1 waits for agent 2's next record
  AgentStepLog after_gap = makeLog(2, 1, 4);  // steps 2 and 3 skipped
  after_gap.skipped_before = 2;
  assembler.add(after_gap);
  assembler.writeComplete();
  EXPECT_EQ(assembler.nextStep(), 4u);  // 1, 2, 3 written; 4 waits for agent 2's step 5
  assembler.add(makeLog(2, 1, 5));
  assembler.add(makeFinal(1, 2, 6));
  assembler.add(makeFinal(2, 1, 6));
  assembler.writeComplete();
  EXPECT_EQ(assembler.nextStep(), 6u);
  EXPECT_EQ(assembler.stats().skipped_steps, 2u);
  EXPECT_EQ(assembler.stats().late_records, 0u);
  writer.flush();
  EXPECT_EQ(lineCount(directory.path() + "/trajectories.csv"), 1 + 6 + 4);
  // The drops the step-4 record carries (of the packets before the gap) are in packets.csv.
  const std::string packets = readFile(directory.path() + "/packets.csv");
  EXPECT_NE(packets.find("0.45,dropped,2,1,1,3,0,0.25,424,late"), std::string::npos) << packets;
  // skipped_before of step 4, then its process CPU (0: not set here)
  EXPECT_NE(daemon_csv.str().find(",2,0\n"), std::string::npos) << daemon_csv.str();
}

TEST(RecordingAssembler, WriteAllWritesIncompleteStepsInOrder) {
  TempDir directory("incomplete");
  RunWriter writer(directory.path(), 2);
  RecordingAssembler assembler({1, 2}, &writer, nullptr);
  assembler.add(makeLog(2, 1, 1));
  assembler.add(makeLog(1, 2, 0));
  assembler.add(makeLog(1, 2, 2));
  assembler.writeAll();
  const std::string trajectories = readFile(directory.path() + "/trajectories.csv");
  const std::size_t step0 = trajectories.find("\n0,1,");
  const std::size_t step1 = trajectories.find("\n0.1,2,");
  const std::size_t step2 = trajectories.find("\n0.2,1,");
  ASSERT_NE(step0, std::string::npos);
  ASSERT_NE(step1, std::string::npos);
  ASSERT_NE(step2, std::string::npos);
  EXPECT_LT(step0, step1);
  EXPECT_LT(step1, step2);
}

TEST(RecordingAssembler, RecordsOfUnknownAgentsAreIgnored) {
  TempDir directory("unknown");
  RunWriter writer(directory.path(), 2);
  RecordingAssembler assembler({1, 2}, &writer, nullptr);
  assembler.add(makeLog(9, 1, 0));
  EXPECT_EQ(assembler.stats().records, 0u);
  assembler.writeAll();
  EXPECT_EQ(lineCount(directory.path() + "/trajectories.csv"), 1);
}

}  // namespace
}  // namespace dnmpc
