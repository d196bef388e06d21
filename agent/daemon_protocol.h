// The rules the agent daemons, the recorder/clock and the launcher agree on, without DDS:
// participant names, the number of steps of a run, the mission check, the order in which a
// lockstep agent takes in packets (so that its log matches the in-process closed loop), and
// which in-neighbours have gone silent.
//
// Lockstep protocol (agent/closed_loop.cc is the reference):
//   1. every agent waits for its peers by discovery, then sends StepDone{id, kReadyStep};
//   2. the clock (dnmpc-record --clock) sends ClockTick{n, n T} once every agent is ready
//      (n = 0) or has sent StepDone{id, n - 1} and its AgentStepLog for n - 1; the tick lists
//      those agents with what each StepDone said it wrote in step n - 1;
//   3. at tick n an agent first waits (up to its delivery timeout, then counts a timeout) until
//      that has arrived: each listed in-neighbour's packets sent at (n - 1) T and, when
//      sensing, each listed agent's vehicle state stamped (n - 1) T; then it takes in the
//      packets sent before n T (DelayInbox::accept, in the in-memory bus's order), releases
//      what is due at n T, runs AgentCore sense (when AgentCore::sensingEnabled: every vehicle
//      state received), receive and step, publishes its packets (and its vehicle state of n T),
//      its AgentStepLog, and StepDone{id, n, packets written, states written};
//   4. after the last step the clock sends ClockTick{steps, steps T, stop = true}, listing the
//      last step's writes as every tick does; every agent waits for them, takes in the last
//      packets, publishes its final AgentStepLog (the inbox drops) and exits.
//   Receivers wait for the samples they expect, writers never wait for acknowledgements (but
//   before a third copy of one origin in a step: topic_qos.h), so a matched reader that never
//   acknowledges delays no one. An agent whose participant leaves discovery (clean exit, or its
//   lease of 5 s expiring after a crash) or that has not finished a step step_timeout_s after
//   its tick is removed from the clock's wait set and from the ticks; the others carry on.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/bus/packets.h"
#include "common/core/types.h"
#include "common/bus/daemon_messages.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc {

// "dnmpc_agent_<id>", "dnmpc_record" and "dnmpc_sim", suffixed "@<partition>" when there is
// one, so that runs sharing a domain (in different partitions) never answer for each other in
// discovery.
std::string agentParticipantName(int agent_id, const std::string& partition);
std::string recorderParticipantName(const std::string& partition);
std::string simulatorParticipantName(const std::string& partition);
std::string missionToolParticipantName(const std::string& partition);  // "dnmpc_mission"

// Wall time (CLOCK_REALTIME) in nanoseconds: the clock a real-time run's start is agreed on.
std::int64_t unixNow_ns();

// Steps of a run of duration_s (< 0: the scenario's), as agent/closed_loop.cc counts them.
std::uint64_t runStepCount(const ScenarioSettings& scenario, double duration_s);
std::int64_t sampleTimeNs(const ScenarioSettings& scenario);

// Trajectory readers agent `agent_id`'s writer must match: one per agent that hears it (plans
// travel in per-sender partitions, common/dds/dds_trajectory_bus.h, so a writer matches the
// readers of its out-neighbours only, and a reader the writers of its in-neighbours).
int trajectoryReaderCount(const ScenarioSettings& scenario, int agent_id);

// The leader's mission as it publishes it: leader id, cruise speed, waypoints, agent ids in
// scenario order and their formation offsets. Throws std::invalid_argument without a leader.
MissionMessage missionFromScenario(const ScenarioSettings& scenario);
// Empty when equal (exactly: both come from the same YAML numbers), else a message naming the
// first field that differs, for a follower whose scenario file is not the leader's.
std::string missionMismatch(const MissionMessage& expected, const MissionMessage& received);

// A live mission change (dnmpc-mission) against the mission in force: empty when the leader may
// take it up, else why not, naming the field: a mission_id not above the current one, another
// leader or another set of agents, offsets not one per agent, no waypoint, a coordinate or
// offset that is not finite, or another cruise speed (the controllers' terminal ingredients
// are designed at it).
std::string missionChangeProblem(const MissionMessage& current, const MissionMessage& change);
// The formation offsets of a mission by agent id.
std::map<int, Vector2> offsetsById(const MissionMessage& mission);

// Rejoin: the state at step `step` of agent_id's vehicle, whose earlier process was last
// recorded at point.step (it applied point.input over that step) and has applied no input since:
// the vehicle drifts (the plant, agent/vehicle_simulator.h, under zero thrust: wind included)
// until its restarted process takes over. Without a recorded step, it drifts from the scenario's initial state at step 0. Throws
// std::invalid_argument for an agent not in the scenario or a step not after the point's.
State resumeState(const ScenarioSettings& scenario, const ResumePoint& point, std::uint64_t step);

// Orders packets that arrived in one step as the in-memory bus hands them over: senders in
// scenario order, each sender's relayed copies (in sequence order) before its own packet.
// Only the order of the inbox's drop events depends on it, but that makes packets.csv match.
void sortAsInMemoryBus(const std::vector<int>& scenario_order,
                       std::vector<TrajectoryPacket>* packets);

// Which in-neighbours this agent has not heard from (no packet accepted or dropped with that
// sender) for longer than a threshold: a dead neighbour's plan only ages in AgentCore.
class NeighbourWatch {
 public:
  NeighbourWatch(std::vector<int> in_neighbours, double silence_threshold_s);
  // The events of one step (AgentStepOutput::events) at now_ns.
  void observe(const std::vector<PacketEvent>& events);
  // Silent in-neighbours at now_ns, in in-neighbour order.
  std::vector<std::int32_t> silent(std::int64_t now_ns) const;
  // Neighbours that turned silent or were heard again since the last call (for the log).
  struct Change {
    int neighbour_id;
    bool silent;
    double unheard_s;
  };
  std::vector<Change> changes(std::int64_t now_ns);

 private:
  std::vector<int> in_neighbours_;
  std::int64_t threshold_ns_;
  std::map<int, std::int64_t> last_heard_ns_;  // 0 before the first packet (run start)
  std::map<int, bool> reported_silent_;
};

}  // namespace dnmpc
