#include "agent/delay_inbox.h"

#include <gtest/gtest.h>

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
  bad.distribution = "gaussian";
  EXPECT_THROW(DelayModel{bad}, std::invalid_argument);
  bad = paperDelays();
  bad.max_delay_s = 0.05;
  EXPECT_THROW(DelayModel{bad}, std::invalid_argument);
}

TEST(DelayInboxTest, ReleasesAtSendTimePlusDelayInAFixedOrder) {
  const DelayModel model(paperDelays());
  DelayInbox inbox(2, model);
  // Accepted in reverse order of sequence: released by release time, not arrival.
  for (int seq = 9; seq >= 0; --seq) {
    const std::int64_t t = seq * 100'000'000LL;
    ASSERT_TRUE(inbox.accept(packet(1, 1, seq, t, t)));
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
  EXPECT_FALSE(inbox.accept(packet(1, 3, 5, 0, 450'000'000LL)));
  EXPECT_EQ(inbox.droppedLate(), 1u);
  std::vector<PacketEvent> events;
  inbox.takeDropEvents(&events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, PacketEventKind::kDropped);
  EXPECT_EQ(events[0].reason, "late");
  EXPECT_GT(events[0].age_s, 0.5);
  EXPECT_EQ(inbox.pending(), 0u);
}

}  // namespace
}  // namespace dnmpc
