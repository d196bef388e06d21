#include "agent/delay_inbox.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "common/codec/codec_size.h"
#include "common/core/time_arithmetic.h"

namespace dnmpc {

DelayInbox::DelayInbox(int receiver_id, const DelayModel& model)
    : receiver_id_(receiver_id), model_(model) {}

const char* DelayInbox::stampProblem(const TrajectoryPacket& packet, std::int64_t now_ns) const {
  const double window_s = model_.lossThreshold_s();
  if (std::abs(elapsed_s(packet.sent_ns, now_ns)) > window_s) return "bad_stamp";
  const double in_flight_s = elapsed_s(packet.sent_ns, packet.trajectory.stamp_ns);
  if (in_flight_s < 0.0 || in_flight_s > window_s) return "bad_stamp";
  return nullptr;
}

bool DelayInbox::accept(const TrajectoryPacket& packet, std::int64_t now_ns) {
  const auto drop = [&](std::int64_t time_ns, double age_s, const char* reason) {
    PacketEvent event;
    event.kind = PacketEventKind::kDropped;
    event.time_ns = time_ns;
    event.agent_id = receiver_id_;
    event.origin_id = packet.origin_id;
    event.sender_id = packet.sender_id;
    event.sequence = packet.sequence;
    event.hop_count = packet.hop_count;
    event.age_s = age_s;
    event.wire_bytes = wireBytes(packet.trajectory);
    event.reason = reason;
    drop_events_.push_back(std::move(event));
    return false;
  };
  if (const char* problem = stampProblem(packet, now_ns)) {
    ++dropped_bad_stamp_;
    return drop(now_ns, elapsed_s(now_ns, packet.trajectory.stamp_ns), problem);
  }
  // Within the window: the sums below cannot overflow.
  const double delay_s =
      model_.hopDelay_s(packet.origin_id, packet.sender_id, receiver_id_, packet.sequence);
  const std::int64_t release_ns = packet.sent_ns + std::llround(delay_s * 1e9);
  const double age_s = static_cast<double>(release_ns - packet.trajectory.stamp_ns) * 1e-9;
  if (age_s > model_.lossThreshold_s()) {
    ++dropped_late_;
    return drop(release_ns, age_s, "late");
  }
  const auto same_origin = std::count_if(pending_.begin(), pending_.end(), [&](const Pending& p) {
    return p.packet.origin_id == packet.origin_id;
  });
  if (static_cast<std::size_t>(same_origin) >= kMaxPendingPerOrigin) {
    ++dropped_full_;
    return drop(now_ns, age_s, "inbox_full");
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
