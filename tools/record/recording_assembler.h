// Puts the agents' step logs, arriving in any order from separate processes, into a run
// directory in the order of the in-process closed loop (agent/closed_loop.cc), so that a
// lockstep DDS run writes byte-identical trajectories.csv, packets.csv and plans.csv.
//
// Step n is written as one block: every agent's step-n events, report and plan, in scenario
// order, then every agent's inbox drops of the packets sent at n, which travel in its step
// n + 1 (or final) record. A block waits until every agent still expected has both records;
// an agent stops being expected once it is marked gone (it died or timed out) or after its
// final record, and expected again from the step its restarted process rejoined at (markBack);
// a real-time agent that skipped late steps says so in its next record (skipped_before), and
// is not expected at those steps (the drops of its last packets come with that record).
// Nothing received is lost: writeAll() writes incomplete blocks in order, and
// a record for a block already written (it arrived after its agent was given up) is written
// at once, out of order, and counted.
//
// Besides RunWriter's files it writes daemon.csv: per agent and step, the daemon's timing
// (real-time lateness, overruns), delivery timeouts and silent in-neighbours.
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/bus/daemon_messages.h"
#include "common/rundir/run_writer.h"

namespace dnmpc {

inline constexpr const char* kDaemonStepsHeader =
    "t_s,agent,step,mode,tick_lateness_ms,step_wall_ms,overrun,overrun_count,deadline_missed,"
    "delivery_timeouts,silent_neighbours,command_delay_ms,measurement_age_ms,predicted_ms,"
    "skipped_before,process_cpu_s";

struct RecordingStats {
  std::uint64_t records = 0;  // step records (final ones not counted)
  std::uint64_t final_records = 0;
  std::uint64_t late_records = 0;         // arrived after their block was written
  std::uint64_t duplicate_records = 0;    // ignored
  std::uint64_t steps_written = 0;        // blocks with at least one step record
  std::uint64_t real_time_steps = 0;      // step records made in real-time mode
  std::uint64_t overrun_steps = 0;        // of which took longer than T
  std::uint64_t deadline_miss_steps = 0;  // of which ended after the next tick
  std::uint64_t skipped_steps = 0;        // real time: late steps the agents did not run
  double worst_step_wall_s = 0.0;         // real-time steps, tick to packets published
  double total_step_wall_s = 0.0;
  std::uint64_t delivery_timeouts = 0;  // the agents' last counts, summed
  double worst_solve_s = 0.0;
  std::map<int, std::uint64_t> records_per_agent;
  std::map<int, std::uint64_t> last_step_per_agent;  // of the step records
};

class RecordingAssembler {
 public:
  // agent_ids in scenario order; the writer (and daemon_csv, may be null) outlive this.
  RecordingAssembler(std::vector<int> agent_ids, RunWriter* writer, std::ostream* daemon_csv);

  // Takes a record; records of agents not in the scenario and repeats are ignored.
  void add(AgentStepLog log);
  // The agent sends nothing more that is worth waiting for.
  void markGone(int agent_id);
  // The agent's restarted process is expected again from step from_step on (it rejoined);
  // the steps between its last record and from_step stay without it.
  void markBack(int agent_id, std::uint64_t from_step);
  bool isGone(int agent_id) const { return gone_.count(agent_id) > 0; }
  bool hasFinal(int agent_id) const { return final_step_.count(agent_id) > 0; }
  // Every agent has sent its final record or is gone.
  bool allFinished() const;

  // Writes the complete blocks from the next unwritten step on.
  void writeComplete();
  // Writes everything held, complete or not, in step order.
  void writeAll();

  std::uint64_t nextStep() const { return next_step_; }
  const RecordingStats& stats() const { return stats_; }

 private:
  struct Held {
    AgentStepLog log;
    bool drops_written = false;
  };
  bool expected(int agent_id, std::uint64_t step) const;
  // The step of the agent's record after `step` (past the steps it said it skipped).
  std::uint64_t nextRecordStep(int agent_id, std::uint64_t step) const;
  bool blockComplete(std::uint64_t step) const;
  void writeBlock(std::uint64_t step);
  void writeStepRecord(const AgentStepLog& log);
  void writeDrops(Held* held);

  std::vector<int> agent_ids_;
  RunWriter* writer_;
  std::ostream* daemon_csv_;
  std::map<std::uint64_t, std::map<int, Held>> held_;  // step -> agent -> record
  std::set<std::pair<int, std::uint64_t>> seen_;       // (agent, step) of records taken
  std::set<int> gone_;
  std::map<int, std::uint64_t> back_from_;  // rejoined agents: expected from this step
  std::map<int, std::uint64_t> final_step_;
  std::set<std::pair<int, std::uint64_t>> skipped_;  // (agent, step) a real-time agent skipped
  std::uint64_t next_step_ = 0;
  RecordingStats stats_;
};

}  // namespace dnmpc
