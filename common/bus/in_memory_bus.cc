#include "common/bus/in_memory_bus.h"

#include <utility>

namespace dnmpc {

class InMemoryEndpoint final : public TrajectoryBus {
 public:
  InMemoryEndpoint(InMemoryHub* hub, int agent_id) : hub_(hub), agent_id_(agent_id) {}
  void publish(const TrajectoryPacket& packet) override { hub_->deliver(packet); }
  void receive(std::vector<TrajectoryPacket>* packets) override {
    std::vector<TrajectoryPacket>& queue = hub_->queues_[agent_id_];
    for (TrajectoryPacket& p : queue) packets->push_back(std::move(p));
    queue.clear();
  }

 private:
  InMemoryHub* hub_;
  int agent_id_;
};

InMemoryHub::InMemoryHub(const Topology& topology) : topology_(topology) {
  for (int id : topology_.ids()) queues_[id];
}

std::unique_ptr<TrajectoryBus> InMemoryHub::endpoint(int agent_id) {
  topology_.indexOf(agent_id);  // throws for an unknown id
  return std::make_unique<InMemoryEndpoint>(this, agent_id);
}

void InMemoryHub::deliver(const TrajectoryPacket& packet) {
  if (!topology_.contains(packet.sender_id)) return;  // nobody listens to an unknown sender
  for (int receiver : topology_.outNeighbours(packet.sender_id)) {
    queues_[receiver].push_back(packet);
  }
}

}  // namespace dnmpc
