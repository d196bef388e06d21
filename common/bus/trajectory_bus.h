// One agent's endpoint on the trajectory bus (STYLE.md 2: one bus, several implementations):
// in-memory for the single-process closed loop and unit tests, Fast DDS for the daemons.
// The bus only moves packets; delays, loss and validation are the receiver's inbox's job.
#pragma once

#include <vector>

#include "common/bus/packets.h"

namespace dnmpc {

class TrajectoryBus {
 public:
  virtual ~TrajectoryBus() = default;
  // Sends a packet to the agents that listen to packet.sender_id.
  virtual void publish(const TrajectoryPacket& packet) = 0;
  // Appends the packets that arrived since the last call; never blocks.
  virtual void receive(std::vector<TrajectoryPacket>* packets) = 0;
};

}  // namespace dnmpc
