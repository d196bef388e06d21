// One agent's endpoint on the trajectory bus (STYLE.md 2: one bus, several implementations):
// in-memory for the single-process closed loop and unit tests, Fast DDS for the daemons.
// The bus only moves packets; delays, loss and validation are the receiver's inbox's job.
#pragma once

#include <vector>

#include "common/bus/packets.h"

namespace dnmpc {

// How an agent receives its in-neighbours' plans over a network bus (the in-memory bus loses
// nothing). kReliable: a lost plan is repaired, which lockstep needs (determinism). kBestEffort:
// a lost plan stays lost and the next step's replaces it, which real time can afford: a repair
// comes after a heartbeat and an acknowledgement, a datagram each per plan and receiver (with
// 50 agents on 2 cores about 70 000 of 180 000 datagrams of a 22 s run, docs/measurements/
// 2026-12-22-fleet-of-50.md).
enum class PlanDelivery { kReliable, kBestEffort };

class TrajectoryBus {
 public:
  virtual ~TrajectoryBus() = default;
  // Sends a packet to the agents that listen to packet.sender_id.
  virtual void publish(const TrajectoryPacket& packet) = 0;
  // Appends the packets that arrived since the last call; never blocks.
  virtual void receive(std::vector<TrajectoryPacket>* packets) = 0;
};

}  // namespace dnmpc
