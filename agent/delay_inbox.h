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

  // Takes a packet from the bus (whenever it physically arrived) at the receiver's time now_ns.
  // Returns false if it is dropped at once: "bad_stamp" (stampProblem), "late" because it
  // would be released past the loss threshold, or "inbox_full" when kMaxPendingPerOrigin
  // packets of its origin are already waiting (a flood from one origin cannot grow the inbox
  // without bound, nor crowd out the others).
  bool accept(const TrajectoryPacket& packet, std::int64_t now_ns);
  // Why a packet's stamps cannot be genuine at the receiver's time now_ns, or nullptr: the send
  // time more than the loss threshold away from now (either way: a packet from the future would
  // otherwise wait in the inbox for ever), or the plan stamped after its send time or more than
  // the loss threshold before it. Overflow-safe for any int64 stamps.
  const char* stampProblem(const TrajectoryPacket& packet, std::int64_t now_ns) const;
  // Moves every packet due at or before now_ns to out, ordered by (release time, origin,
  // sequence, sender), so the order never depends on arrival order.
  void release(std::int64_t now_ns, std::vector<TrajectoryPacket>* out);

  // A genuine origin has at most one plan per step and sender in flight, for at most the loss
  // threshold: 1.5 s / 0.1 s x (direct + two relays) ~ 45 with the defaults.
  static constexpr std::size_t kMaxPendingPerOrigin = 64;

  std::size_t pending() const { return pending_.size(); }
  std::uint64_t droppedFull() const { return dropped_full_; }
  std::uint64_t droppedLate() const { return dropped_late_; }
  std::uint64_t droppedBadStamp() const { return dropped_bad_stamp_; }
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
  std::uint64_t dropped_bad_stamp_ = 0;
  std::uint64_t dropped_full_ = 0;
};

}  // namespace dnmpc
