#include "agent/delay_inbox.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

namespace dnmpc {
namespace {

DelaySettings paperDelays() {
  DelaySettings d;
  d.min_delay_s = 0.1;
  d.max_delay_s = 0.6;
  d.loss_threshold_s = 1.5;
  d.seed = 7;
  return d;
}

TrajectoryPacket packet(int origin, int sender, std::uint64_t sequence, std::int64_t stamp_ns,
                        std::int64_t sent_ns) {
  TrajectoryPacket p;
  p.origin_id = origin;
  p.sender_id = sender;
  p.sequence = sequence;
  p.sent_ns = sent_ns;
  p.trajectory.stamp_ns = stamp_ns;
  p.trajectory.codec = CodecKind::kRaw;
  return p;
}

TEST(DelayModelTest, DrawsAreUniformInBoundsAndKeyedNotOrdered) {
  const DelayModel model(paperDelays());
  double lowest = 1.0, highest = 0.0, sum = 0.0;
  std::set<double> distinct;
  for (std::uint64_t seq = 0; seq < 2000; ++seq) {
    const double d = model.hopDelay_s(1, 1, 2, seq);
    lowest = std::min(lowest, d);
    highest = std::max(highest, d);
    sum += d;
    distinct.insert(d);
  }
  EXPECT_GE(lowest, 0.1);
  EXPECT_LE(highest, 0.6);
  EXPECT_LT(lowest, 0.11);
  EXPECT_GT(highest, 0.59);
  EXPECT_NEAR(sum / 2000.0, 0.35, 0.02);
  EXPECT_EQ(distinct.size(), 2000u);
  // The same key gives the same draw whenever it is asked; another key another draw.
  EXPECT_EQ(model.hopDelay_s(1, 1, 2, 42), model.hopDelay_s(1, 1, 2, 42));
  EXPECT_NE(model.hopDelay_s(1, 1, 2, 42), model.hopDelay_s(1, 1, 3, 42));
  DelaySettings other_seed = paperDelays();
  other_seed.seed = 8;
  EXPECT_NE(DelayModel(other_seed).hopDelay_s(1, 1, 2, 42), model.hopDelay_s(1, 1, 2, 42));
}

TEST(DelayModelTest, RejectsBadSettings) {
  DelaySettings bad = paperDelays();
  bad.max_delay_s = 0.05;
  EXPECT_THROW(DelayModel{bad}, std::invalid_argument);
}

TEST(DelayInboxTest, ReleasesAtSendTimePlusDelayInAFixedOrder) {
  const DelayModel model(paperDelays());
  DelayInbox inbox(2, model);
  // Accepted in reverse order of sequence: released by release time, not arrival.
  for (int seq = 9; seq >= 0; --seq) {
    const std::int64_t t = seq * 100'000'000LL;
    ASSERT_TRUE(inbox.accept(packet(1, 1, seq, t, t), 900'000'000LL));
  }
  std::vector<TrajectoryPacket> out;
  std::int64_t previous_release = -1;
  for (std::int64_t now = 0; now <= 2'000'000'000LL; now += 100'000'000LL) {
    out.clear();
    inbox.release(now, &out);
    for (const TrajectoryPacket& p : out) {
      const std::int64_t release =
          p.sent_ns + std::llround(model.hopDelay_s(1, 1, 2, p.sequence) * 1e9);
      EXPECT_LE(release, now);
      EXPECT_GT(release, now - 100'000'000LL) << "released at the first step after it was due";
      EXPECT_GE(release, previous_release);
      previous_release = release;
    }
  }
  EXPECT_EQ(inbox.pending(), 0u);
}

TEST(DelayInboxTest, DropsPacketsPastTheLossThreshold) {
  DelaySettings settings = paperDelays();
  settings.loss_threshold_s = 0.5;
  const DelayModel model(settings);
  DelayInbox inbox(2, model);
  // A relayed copy sent 0.45 s after its stamp: any hop delay >= 0.1 s makes it older than 0.5 s.
  EXPECT_FALSE(inbox.accept(packet(1, 3, 5, 0, 450'000'000LL), 450'000'000LL));
  EXPECT_EQ(inbox.droppedLate(), 1u);
  std::vector<PacketEvent> events;
  inbox.takeDropEvents(&events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, PacketEventKind::kDropped);
  EXPECT_EQ(events[0].reason, "late");
  EXPECT_GT(events[0].age_s, 0.5);
  EXPECT_EQ(inbox.pending(), 0u);
}

// Stamps from a hostile participant: anything outside the loss threshold around the receiver's
// clock, or a plan stamped after its send time, is dropped and logged at once as bad_stamp,
// never queued (a packet stamped an hour ahead used to wait in the inbox for ever) and never
// overflows (INT64_MIN gave an age of -9.2e9 s that passed).
TEST(DelayInboxTest, DropsImpossibleStampsAtOnce) {
  const DelayModel model(paperDelays());
  DelayInbox inbox(2, model);
  const std::int64_t now = 10'000'000'000LL;
  const std::int64_t hour = 3'600'000'000'000LL;
  constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  const std::vector<TrajectoryPacket> hostile = {
      packet(1, 1, 1, kMin, now),            // plan from the beginning of time
      packet(1, 1, 2, kMin, kMin),           // both stamps
      packet(1, 1, 3, now + hour, now + hour),  // an hour ahead
      packet(1, 1, 4, kMax, kMax),
      packet(1, 1, 5, now, now - 2 * hour),  // sent before it was planned
      packet(1, 1, 6, now - hour, now),      // planned an hour before it was sent
  };
  for (const TrajectoryPacket& p : hostile) {
    EXPECT_EQ(inbox.stampProblem(p, now), std::string("bad_stamp")) << p.sequence;
    EXPECT_FALSE(inbox.accept(p, now)) << p.sequence;
  }
  EXPECT_EQ(inbox.pending(), 0u);
  EXPECT_EQ(inbox.droppedBadStamp(), hostile.size());
  std::vector<PacketEvent> events;
  inbox.takeDropEvents(&events);
  ASSERT_EQ(events.size(), hostile.size());
  for (const PacketEvent& e : events) {
    EXPECT_EQ(e.reason, "bad_stamp");
    EXPECT_TRUE(std::isfinite(e.age_s));
    EXPECT_EQ(e.time_ns, now);
  }
  // A genuine packet sent just now, or by an agent a step ahead (real time), is kept.
  EXPECT_EQ(inbox.stampProblem(packet(1, 1, 7, now - 300'000'000LL, now), now), nullptr);
  EXPECT_EQ(inbox.stampProblem(packet(1, 1, 8, now + 100'000'000LL, now + 100'000'000LL), now),
            nullptr);
}

// A flood from one origin fills only its own share of the inbox; the others still get in.
TEST(DelayInboxTest, BoundsThePacketsWaitingPerOrigin) {
  const DelayModel model(paperDelays());
  DelayInbox inbox(2, model);
  const std::int64_t now = 10'000'000'000LL;
  const std::size_t flood = DelayInbox::kMaxPendingPerOrigin + 36;
  std::size_t accepted = 0;
  for (std::uint64_t seq = 0; seq < flood; ++seq) accepted += inbox.accept(packet(3, 3, seq, now, now), now);
  EXPECT_EQ(accepted, DelayInbox::kMaxPendingPerOrigin);
  EXPECT_EQ(inbox.droppedFull(), flood - DelayInbox::kMaxPendingPerOrigin);
  EXPECT_TRUE(inbox.accept(packet(1, 1, 0, now, now), now)) << "another origin still gets in";
  std::vector<PacketEvent> events;
  inbox.takeDropEvents(&events);
  ASSERT_EQ(events.size(), flood - DelayInbox::kMaxPendingPerOrigin);
  EXPECT_EQ(events.front().reason, "inbox_full");
  // Released packets free their places.
  std::vector<TrajectoryPacket> out;
  inbox.release(now + 1'000'000'000LL, &out);
  EXPECT_EQ(out.size(), DelayInbox::kMaxPendingPerOrigin + 1);
  EXPECT_TRUE(inbox.accept(packet(3, 3, flood, now, now), now));
}

}  // namespace
}  // namespace dnmpc
