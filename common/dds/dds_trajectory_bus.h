// The trajectory bus over Fast DDS for one agent (STYLE.md 2; the in-memory bus is the other
// implementation). publish() writes a TrajectoryPacket on topic dnmpc/trajectory; receive()
// returns what arrived since the last call from the agent's in-neighbours (their own plans
// and the copies they relay), oldest first.
//
// The topology is enforced on the DDS side twice:
// - by matching: every agent writes its plans (own and relayed) in a partition of its own,
//   planPartition(P, id) under the run's partition P, and reads in its in-neighbours'
//   partitions only, so a writer matches the readers of its out-neighbours and nobody
//   else's (with 50 agents: about 2 matched readers per plan writer instead of 50, the
//   traffic and the acknowledgements with it);
// - by content: the reader's filter (common/dds/sender_filter.h) keeps only samples whose
//   sender_id is an in-neighbour, for a writer that is in one of those partitions but
//   claims another sender (a participant may write in any partition: a wildcard "P/*"
//   matches them all). The reader evaluates it: such packets arrive and never reach the
//   queue. (Fast DDS could evaluate it on the writer side, but its 2.9 writer-side filtering
//   races with readers leaving and can crash the writer: common/dds/topic_qos.cc.)
// An agent with no in-neighbours (a leader) creates no reader at all.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/bus/trajectory_bus.h"
#include "common/dds/endpoints.h"
#include "common/dds/participant.h"

namespace dnmpc {

class DdsTrajectoryBus final : public TrajectoryBus {
 public:
  // Throws std::invalid_argument for negative or repeated ids, the agent listed as its own
  // in-neighbour, or more in-neighbours than a filter takes parameters. `delivery` is the
  // reader's (the writer is RELIABLE and serves both kinds of reader: topic_qos.h).
  DdsTrajectoryBus(DdsParticipant& participant, std::int32_t agent_id,
                   const std::vector<std::int32_t>& in_neighbour_ids,
                   PlanDelivery delivery = PlanDelivery::kReliable);

  // Throws std::invalid_argument when packet.sender_id is not this agent: the filter trusts
  // sender_id, so a bus never speaks for another agent.
  void publish(const TrajectoryPacket& packet) override;
  void receive(std::vector<TrajectoryPacket>* packets) override;

  std::int32_t agentId() const { return agent_id_; }
  const std::vector<std::int32_t>& inNeighbourIds() const { return in_neighbour_ids_; }

  // Matched trajectory readers (one per agent that hears this one, daemon_protocol.h
  // trajectoryReaderCount); blocks up to the timeout until `expected` matched and returns
  // the count.
  int waitForMatchedReaders(int expected, std::chrono::nanoseconds timeout) const;
  // Matched trajectory writers of this agent's reader: its in-neighbours' writers (0 when
  // the agent has no in-neighbours, hence no reader).
  int waitForMatchedWriters(int expected, std::chrono::nanoseconds timeout) const;
  // True once every matched reliable reader acknowledged all packets published so far (before
  // a copy that could replace an unacknowledged one: topic_qos.h); a best-effort reader counts
  // as acknowledged once a packet is sent to it.
  bool waitForDelivery(std::chrono::nanoseconds timeout);
  // Blocks until a received packet is waiting for receive() or the timeout passes (false at
  // once without in-neighbours).
  bool waitForPackets(std::chrono::nanoseconds timeout) const;
  // Packets Fast DDS refused to write, and received packets dropped on queue overflow.
  std::uint64_t publishFailureCount() const { return publish_failure_count_; }
  std::uint64_t droppedCount() const;

  // The partition agent `sender_id` writes its plans in, under the participant's partition
  // (e.g. "run7/plans_from_3"; "plans_from_3" in the default partition).
  static std::string planPartition(const std::string& partition, std::int32_t sender_id);

  // The content filter of an agent's reader: sender_id among its in-neighbours, with the
  // filter class of common/dds/sender_filter.h (exposed for tests and logs).
  static ContentFilter inNeighbourFilter(std::int32_t agent_id,
                                         const std::vector<std::int32_t>& in_neighbour_ids);

 private:
  std::int32_t agent_id_;
  std::vector<std::int32_t> in_neighbour_ids_;
  DdsWriter<TrajectoryPacket> writer_;
  std::unique_ptr<DdsReader<TrajectoryPacket>> reader_;  // null without in-neighbours
  std::atomic<std::uint64_t> publish_failure_count_{0};
};

}  // namespace dnmpc
