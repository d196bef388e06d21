// The receiver's side of the simulated network: holds each packet until its copy's send time
// plus the drawn hop delay, and drops packets that would be older than the loss threshold
// (the paper's Delta_bar: "a packet delayed by more than a threshold is deemed lost").
#pragma once

#include <cstdint>
#include <vector>

#include "agent/delay_model.h"
#include "common/bus/packets.h"

namespace dnmpc {

class DelayInbox {
 public:
  DelayInbox(int receiver_id, const DelayModel& model);

  // Takes a packet from the bus (whenever it physically arrived). Returns false if it is
  // dropped at once because it would be released past the loss threshold.
  bool accept(const TrajectoryPacket& packet);
  // Moves every packet due at or before now_ns to out, ordered by (release time, origin,
  // sequence, sender), so the order never depends on arrival order.
  void release(std::int64_t now_ns, std::vector<TrajectoryPacket>* out);

  std::size_t pending() const { return pending_.size(); }
  std::uint64_t droppedLate() const { return dropped_late_; }
  // Drops recorded since the last call (for the packet log).
  void takeDropEvents(std::vector<PacketEvent>* out);

 private:
  struct Pending {
    std::int64_t release_ns;
    TrajectoryPacket packet;
  };
  int receiver_id_;
  const DelayModel& model_;
  std::vector<Pending> pending_;
  std::vector<PacketEvent> drop_events_;
  std::uint64_t dropped_late_ = 0;
};

}  // namespace dnmpc
