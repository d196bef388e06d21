// The in-process trajectory bus: a hub that hands every published packet to the agents that
// listen to its sender (the topology's out-neighbours), as the DDS content filter does.
#pragma once

#include <map>
#include <memory>
#include <vector>

#include "common/bus/trajectory_bus.h"
#include "common/graph/topology.h"

namespace dnmpc {

class InMemoryHub {
 public:
  explicit InMemoryHub(const Topology& topology);
  // One endpoint per agent; the hub must outlive its endpoints.
  std::unique_ptr<TrajectoryBus> endpoint(int agent_id);

 private:
  friend class InMemoryEndpoint;
  void deliver(const TrajectoryPacket& packet);
  Topology topology_;
  std::map<int, std::vector<TrajectoryPacket>> queues_;
};

}  // namespace dnmpc
