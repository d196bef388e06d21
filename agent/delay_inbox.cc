#include "agent/delay_inbox.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "common/codec/codec_size.h"

namespace dnmpc {

DelayInbox::DelayInbox(int receiver_id, const DelayModel& model)
    : receiver_id_(receiver_id), model_(model) {}

bool DelayInbox::accept(const TrajectoryPacket& packet) {
  const double delay_s =
      model_.hopDelay_s(packet.origin_id, packet.sender_id, receiver_id_, packet.sequence);
  const std::int64_t release_ns = packet.sent_ns + std::llround(delay_s * 1e9);
  const double age_s = static_cast<double>(release_ns - packet.trajectory.stamp_ns) * 1e-9;
  if (age_s > model_.lossThreshold_s()) {
    ++dropped_late_;
    PacketEvent event;
    event.kind = PacketEventKind::kDropped;
    event.time_ns = release_ns;
    event.agent_id = receiver_id_;
    event.origin_id = packet.origin_id;
    event.sender_id = packet.sender_id;
    event.sequence = packet.sequence;
    event.hop_count = packet.hop_count;
    event.age_s = age_s;
    event.wire_bytes = wireBytes(packet.trajectory);
    event.reason = "late";
    drop_events_.push_back(std::move(event));
    return false;
  }
  pending_.push_back({release_ns, packet});
  return true;
}

void DelayInbox::release(std::int64_t now_ns, std::vector<TrajectoryPacket>* out) {
  const auto due = std::stable_partition(pending_.begin(), pending_.end(),
                                         [&](const Pending& p) { return p.release_ns > now_ns; });
  std::sort(due, pending_.end(), [](const Pending& a, const Pending& b) {
    return std::tie(a.release_ns, a.packet.origin_id, a.packet.sequence, a.packet.sender_id) <
           std::tie(b.release_ns, b.packet.origin_id, b.packet.sequence, b.packet.sender_id);
  });
  for (auto it = due; it != pending_.end(); ++it) out->push_back(std::move(it->packet));
  pending_.erase(due, pending_.end());
}

void DelayInbox::takeDropEvents(std::vector<PacketEvent>* out) {
  for (PacketEvent& e : drop_events_) out->push_back(std::move(e));
  drop_events_.clear();
}

}  // namespace dnmpc
