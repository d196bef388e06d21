// Messages between the agent daemons and the recorder that common/bus/packets.h does not
// have: the per-step log record and the real-time start. Plain value types (no Fast DDS type),
// beside packets.h; common/dds/conversions.h maps them onto idl/dnmpc.idl.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "common/bus/packets.h"
#include "common/codec/encoded_trajectory.h"

namespace dnmpc {

// Lockstep: StepDone{id, kReadyStep} says "agent id discovered its peers and is ready for
// tick 0" (StepDone has no other field to say it, and no step can have this index).
inline constexpr std::uint64_t kReadyStep = std::numeric_limits<std::uint64_t>::max();

enum class DaemonMode : std::uint8_t { kLockstep = 0, kRealTime = 1 };

// Everything the recorder writes about one agent's step, as one sample so that it arrives
// whole. The closed loop writes, per step n: every agent's step events, then every agent's
// inbox drops of the packets sent at n; here the drops come with the next record (n + 1) or
// with the final record, whose step is the number of steps run.
struct AgentStepLog {
  std::int32_t agent_id = 0;
  std::uint64_t step = 0;
  bool final_record = false;  // only arrival_drops is meaningful
  AgentStepReport report;
  std::vector<PacketEvent> events;         // AgentStepOutput::events of this step
  std::vector<PacketEvent> arrival_drops;  // DelayInbox drops of packets sent at step - 1
  bool has_plan = false;                   // plan holds the raw plan (every n-th step)
  PlannedTrajectory plan;
  std::vector<NeighbourPlanBelief> neighbour_plans;  // with the plan: AgentCore's beliefs
  DaemonMode mode = DaemonMode::kLockstep;
  double tick_lateness_s = 0.0;   // real time: step start minus its nominal tick
  double step_wall_time_s = 0.0;  // tick to packets delivered (wall clock)
  // Real time: the nominal tick to the command being ready (wall clock). The vehicle keeps the
  // previous command for this long (all step if >= T): VehicleSimulator::stepHeld. 0 in lockstep.
  double command_delay_s = 0.0;
  // How old the measurement the step planned from was (--external-vehicle: step time minus its
  // stamp; 0 for the own plant), and how far latency compensation predicted it (0: off).
  double measurement_age_s = 0.0;
  double predicted_s = 0.0;
  // Real time. An overrun is a step that took longer than T (from its start); a missed
  // deadline is one that ended after the next tick, also because it started late after an
  // overrun (the agent then runs late, never skips, until it has caught up).
  bool overrun = false;
  std::uint64_t overrun_count = 0;  // so far, this one included
  bool deadline_missed = false;
  // Real time: steps skipped just before this one. A step that ends later than one period after
  // the next tick makes the agent go on at the current step, not run every late one.
  std::uint64_t skipped_before = 0;
  std::uint64_t delivery_timeout_count = 0;     // lockstep: expected samples not arrived in time
  std::vector<std::int32_t> silent_neighbours;  // in-neighbours unheard for > loss threshold
  // The agent process's CPU time (user + system, all its threads: solve, codec, DDS) when it
  // sent this record: the difference between two records is everything the agent cost between.
  double process_cpu_s = 0.0;
};

// Real time: the shared wall-clock start of step 0, chosen by the leader.
struct RunStart {
  std::int64_t start_unix_ns = 0;  // CLOCK_REALTIME
  std::int32_t leader_id = 0;
  // When the leader chose it, having seen every agent's participant: a process created after
  // that cannot be one it waited for (it is a restarted one, joining a run under way).
  std::int64_t chosen_unix_ns = 0;
};

// Real time: where an agent's earlier process left its vehicle (the recorder's last record of
// it), for the agent restarted with --rejoin (daemon_protocol.h: resumeState).
struct ResumePoint {
  std::int32_t agent_id = 0;
  bool recorded = false;           // false: no step recorded, resume from the initial state
  std::uint64_t step = 0;          // last recorded step k
  State state = State::Zero();     // at k T
  Input input = Input::Zero();     // applied over [k T, (k + 1) T)
  std::int64_t start_unix_ns = 0;  // CLOCK_REALTIME of step 0; 0: not known
};

}  // namespace dnmpc
