// The DDS trajectory bus between participants on loopback: neighbours receive, the content
// filter drops packets from non-neighbours, relayed copies arrive, bad use throws.
#include "common/dds/dds_trajectory_bus.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <thread>

#include "common/dds/sender_filter.h"
#include "tests/common/dds/dds_test_support.h"

namespace dnmpc {
namespace {

using testing::kDiscoveryTimeout;
using testing::testParticipantOptions;

TrajectoryPacket planOf(std::int32_t origin_id, std::int32_t sender_id, std::uint64_t sequence) {
  TrajectoryPacket packet;
  packet.origin_id = origin_id;
  packet.sender_id = sender_id;
  packet.hop_count = origin_id == sender_id ? 0 : 1;
  packet.sequence = sequence;
  packet.trajectory.codec = CodecKind::kChebyshev;
  packet.trajectory.stamp_ns = static_cast<std::int64_t>(sequence) * 100'000'000;
  packet.trajectory.horizon_steps = 50;
  packet.trajectory.payload.assign(84, static_cast<float>(origin_id));
  packet.trajectory.normalisation.assign(12, 1.0f);
  return packet;
}

// (origin, sender) pairs of the packets.
std::vector<std::pair<std::int32_t, std::int32_t>> routes(
    const std::vector<TrajectoryPacket>& packets) {
  std::vector<std::pair<std::int32_t, std::int32_t>> result;
  for (const TrajectoryPacket& packet : packets)
    result.emplace_back(packet.origin_id, packet.sender_id);
  std::sort(result.begin(), result.end());
  return result;
}

std::vector<TrajectoryPacket> receiveUntilCount(DdsTrajectoryBus& bus, std::size_t count) {
  std::vector<TrajectoryPacket> packets;
  const auto deadline = std::chrono::steady_clock::now() + kDiscoveryTimeout;
  while (packets.size() < count && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // polling, as the agent does
    bus.receive(&packets);
  }
  return packets;
}

TEST(DdsTrajectoryBus, FilterExpressionListsTheInNeighbours) {
  const ContentFilter filter = DdsTrajectoryBus::inNeighbourFilter(4, {2, 3});
  EXPECT_EQ(filter.filter_class, kSenderFilterClass);
  EXPECT_EQ(filter.expression, "sender_id");
  EXPECT_EQ(filter.parameters, (std::vector<std::string>{"2", "3"}));
  EXPECT_NE(filter.topic_name.find("4"), std::string::npos);
}

// The paper's topology: leader 1 -> 2, 3; 2 -> 3 and relays 1 to 4; 3 -> 4 (and 4 hears 1
// only through the relay). Agents live in two participants, as in two daemons' processes.
TEST(DdsTrajectoryBus, NeighboursReceiveAndTheFilterDropsNonNeighbours) {
  DdsParticipant left(testParticipantOptions("bus_left"));
  DdsParticipant right(testParticipantOptions("bus_right"));
  DdsTrajectoryBus agent1(left, 1, {});
  DdsTrajectoryBus agent2(left, 2, {1});
  DdsTrajectoryBus agent3(right, 3, {1, 2});
  DdsTrajectoryBus agent4(right, 4, {3, 2});

  // Plans travel in per-sender partitions: a writer matches the readers of the agents that
  // hear it (1 -> 2, 3; 2 -> 3, 4; 3 -> 4; 4 -> nobody), a reader its in-neighbours' writers.
  const std::map<std::int32_t, int> readers = {{1, 2}, {2, 2}, {3, 1}, {4, 0}};
  const std::map<std::int32_t, int> writers = {{2, 1}, {3, 2}, {4, 2}};
  for (DdsTrajectoryBus* bus : {&agent1, &agent2, &agent3, &agent4}) {
    const int expected = readers.at(bus->agentId());
    ASSERT_EQ(bus->waitForMatchedReaders(expected, kDiscoveryTimeout), expected) << bus->agentId();
  }
  for (DdsTrajectoryBus* bus : {&agent2, &agent3, &agent4}) {
    const int expected = writers.at(bus->agentId());
    ASSERT_EQ(bus->waitForMatchedWriters(expected, kDiscoveryTimeout), expected) << bus->agentId();
  }
  // Nothing more matches later (the partitions, not timing).
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(agent4.waitForMatchedReaders(1, std::chrono::milliseconds(0)), 0);
  EXPECT_EQ(agent2.waitForMatchedWriters(2, std::chrono::milliseconds(0)), 1);
  EXPECT_EQ(agent1.waitForMatchedWriters(1, std::chrono::milliseconds(0)), 0);  // no reader

  agent1.publish(planOf(1, 1, 10));
  agent2.publish(planOf(2, 2, 20));
  agent2.publish(planOf(1, 2, 10));  // relay of the leader's plan
  agent3.publish(planOf(3, 3, 30));
  agent4.publish(planOf(4, 4, 40));
  // Every matched reader acknowledged: whatever was
  // going to arrive has arrived, so absences below are the filter's doing, not timing.
  for (DdsTrajectoryBus* bus : {&agent1, &agent2, &agent3, &agent4}) {
    ASSERT_TRUE(bus->waitForDelivery(kDiscoveryTimeout)) << bus->agentId();
  }

  using Routes = std::vector<std::pair<std::int32_t, std::int32_t>>;
  EXPECT_EQ(routes(receiveUntilCount(agent2, 1)), (Routes{{1, 1}}));
  EXPECT_EQ(routes(receiveUntilCount(agent3, 3)), (Routes{{1, 1}, {1, 2}, {2, 2}}));
  EXPECT_EQ(routes(receiveUntilCount(agent4, 3)), (Routes{{1, 2}, {2, 2}, {3, 3}}));
  std::vector<TrajectoryPacket> leader_inbox;
  agent1.receive(&leader_inbox);
  EXPECT_TRUE(leader_inbox.empty());

  // Nothing more trickles in later, and the content survived the trip.
  std::vector<TrajectoryPacket> late;
  agent2.receive(&late);
  EXPECT_TRUE(late.empty());
  agent4.publish(planOf(4, 4, 41));
  ASSERT_TRUE(agent4.waitForDelivery(kDiscoveryTimeout));
  agent3.publish(planOf(3, 3, 31));
  const std::vector<TrajectoryPacket> next = receiveUntilCount(agent4, 1);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_EQ(next[0].sequence, 31u);
  EXPECT_EQ(next[0].trajectory.payload, planOf(3, 3, 31).trajectory.payload);
  EXPECT_EQ(agent4.publishFailureCount(), 0u);
  EXPECT_EQ(agent4.droppedCount(), 0u);
}

// A participant may write in any partition (a wildcard under the run's matches every agent's
// reader), but the content filter still keeps only the senders an agent listens to.
TEST(DdsTrajectoryBus, AWriterInEveryPartitionStillPassesOnlyTheInNeighboursSenders) {
  const testing::IntraprocessDeliveryOff between_processes;
  // Both plan deliveries filter alike (best effort is the real-time default).
  for (const PlanDelivery delivery : {PlanDelivery::kReliable, PlanDelivery::kBestEffort}) {
    SCOPED_TRACE(delivery == PlanDelivery::kReliable ? "reliable" : "best effort");
    DdsParticipant agents(testParticipantOptions("wildcard_agents"));
    DdsParticipant stranger(testParticipantOptions("wildcard_stranger"));
    DdsTrajectoryBus agent2(agents, 2, {1}, delivery);
    DdsWriter<TrajectoryPacket> everywhere(
        stranger, TopicTraits<TrajectoryPacket>::writerQos(),
        stranger.publisherIn({stranger.options().partition + "/*"}));
    ASSERT_EQ(everywhere.waitForMatchedReaders(1, kDiscoveryTimeout), 1);
    ASSERT_EQ(agent2.waitForMatchedWriters(1, kDiscoveryTimeout), 1);
    ASSERT_TRUE(everywhere.write(planOf(5, 5, 50)));  // not agent 2's in-neighbour
    ASSERT_TRUE(everywhere.write(planOf(1, 1, 11)));  // claims to be the leader: passes
    const std::vector<TrajectoryPacket> received = receiveUntilCount(agent2, 1);
    ASSERT_EQ(received.size(), 1u);
    EXPECT_EQ(received[0].sender_id, 1);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::vector<TrajectoryPacket> later;
    agent2.receive(&later);
    EXPECT_TRUE(later.empty());
  }
}

// Agents that leave and join while another writes: Fast DDS 2.9 changes a writer's table of
// content filters from its discovery thread without the writer's lock (writer-side
// filtering), so a write racing a filtered reader's removal could read a freed node and crash
// the writer (it did, once, in CI: an agent of a real-time run died of SIGSEGV while the others
// left). The plan writers filter nothing on the writer side (common/dds/topic_qos.cc), so this
// churn of filtered readers leaves the writer running, and the readers still get what they
// filter for.
TEST(DdsTrajectoryBus, FilteredReadersComingAndGoingDoNotDisturbAWritingAgent) {
  const testing::IntraprocessDeliveryOff between_processes;  // as the agents' daemons are
  DdsParticipant writing(testParticipantOptions("churn_writer"));
  DdsTrajectoryBus agent1(writing, 1, {});
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> written{0};
  std::thread writer([&] {
    std::uint64_t sequence = 0;
    while (!stop) {
      agent1.publish(planOf(1, 1, ++sequence));
      written = sequence;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  constexpr int kRounds = 40;
  int rounds_that_heard = 0;
  for (int round = 0; round < kRounds; ++round) {
    DdsParticipant joining(testParticipantOptions("churn_reader_" + std::to_string(round)));
    // Two filtered readers per participant, one hearing agent 1 and one not.
    DdsTrajectoryBus hears(joining, 2, {1});
    DdsTrajectoryBus deaf(joining, 3, {4});
    if (!receiveUntilCount(hears, 1).empty()) ++rounds_that_heard;
    std::vector<TrajectoryPacket> none;
    deaf.receive(&none);
    EXPECT_TRUE(none.empty()) << round;
  }
  stop = true;
  writer.join();
  EXPECT_EQ(rounds_that_heard, kRounds);
  EXPECT_GT(written.load(), static_cast<std::uint64_t>(kRounds));
  EXPECT_EQ(agent1.publishFailureCount(), 0u);
}

TEST(DdsTrajectoryBus, ConsecutivePlansOfOneOriginAllArriveWhenReceivedInTime) {
  DdsParticipant left(testParticipantOptions("plans_left"));
  DdsParticipant right(testParticipantOptions("plans_right"));
  DdsTrajectoryBus sender(left, 7, {});
  DdsTrajectoryBus receiver(right, 8, {7});
  ASSERT_EQ(sender.waitForMatchedReaders(1, kDiscoveryTimeout), 1);
  std::vector<TrajectoryPacket> received;
  for (std::uint64_t sequence = 1; sequence <= 50; ++sequence) {
    sender.publish(planOf(7, 7, sequence));
    ASSERT_TRUE(sender.waitForDelivery(kDiscoveryTimeout));  // lockstep style
  }
  received = receiveUntilCount(receiver, 50);
  ASSERT_EQ(received.size(), 50u);
  for (std::size_t i = 0; i < received.size(); ++i) EXPECT_EQ(received[i].sequence, i + 1);
}

// Real time receives best effort (PlanDelivery), between processes as the daemons do. The QoS
// is applied: a BEST_EFFORT writer (as any participant may run) matches the best-effort
// receiver and not the reliable one. The plan writer stays RELIABLE and serves both kinds of
// receiver side by side, and its wait for acknowledgements is not held up by the best-effort
// receiver, which sends none.
TEST(DdsTrajectoryBus, ABestEffortReceiverAndAReliableOneBothHearTheReliableWriter) {
  const testing::IntraprocessDeliveryOff between_processes;
  DdsParticipant left(testParticipantOptions("mixed_left"));
  DdsParticipant right(testParticipantOptions("mixed_right"));
  DdsParticipant other(testParticipantOptions("mixed_best_effort_writer"));
  DdsTrajectoryBus sender(left, 7, {});
  DdsTrajectoryBus reliable(right, 8, {7}, PlanDelivery::kReliable);
  DdsTrajectoryBus best_effort(right, 9, {7}, PlanDelivery::kBestEffort);
  eprosima::fastdds::dds::DataWriterQos best_effort_qos =
      TopicTraits<TrajectoryPacket>::writerQos();
  best_effort_qos.reliability().kind = eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS;
  DdsWriter<TrajectoryPacket> unreliable(
      other, best_effort_qos,
      other.publisherIn({DdsTrajectoryBus::planPartition(other.options().partition, 7)}));
  ASSERT_EQ(sender.waitForMatchedReaders(2, kDiscoveryTimeout), 2);
  ASSERT_EQ(best_effort.waitForMatchedWriters(2, kDiscoveryTimeout), 2);
  ASSERT_EQ(unreliable.waitForMatchedReaders(1, kDiscoveryTimeout), 1);
  // (a reliable reader never matches a best-effort writer: FASTDDS-NOTES)
  EXPECT_EQ(reliable.waitForMatchedWriters(2, std::chrono::seconds(1)), 1);
  constexpr std::uint64_t kPlans = 50;
  for (std::uint64_t sequence = 1; sequence <= kPlans; ++sequence) {
    sender.publish(planOf(7, 7, sequence));
    ASSERT_TRUE(sender.waitForDelivery(kDiscoveryTimeout)) << sequence;
  }
  // The reliable receiver gets all of them in order; the best-effort one in order too, each at
  // most once, and all but what the loopback may have dropped (paced by the acknowledgements,
  // nothing fills a socket: in practice all 50).
  const std::vector<TrajectoryPacket> all = receiveUntilCount(reliable, kPlans);
  ASSERT_EQ(all.size(), kPlans);
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i].sequence, i + 1);
  const std::vector<TrajectoryPacket> most = receiveUntilCount(best_effort, kPlans);
  EXPECT_GE(most.size(), kPlans * 9 / 10);
  for (std::size_t i = 1; i < most.size(); ++i) {
    EXPECT_GT(most[i].sequence, most[i - 1].sequence) << i;
  }
}

TEST(DdsTrajectoryBus, RejectsBadTopologyAndForeignSenders) {
  DdsParticipant participant(testParticipantOptions("bus_checks"));
  EXPECT_THROW(DdsTrajectoryBus(participant, 2, {2}), std::invalid_argument);
  EXPECT_THROW(DdsTrajectoryBus(participant, 2, {1, 1}), std::invalid_argument);
  EXPECT_THROW(DdsTrajectoryBus(participant, 2, {-1}), std::invalid_argument);
  EXPECT_THROW(DdsTrajectoryBus(participant, -2, {}), std::invalid_argument);
  DdsTrajectoryBus bus(participant, 2, {1});
  EXPECT_THROW(bus.publish(planOf(1, 1, 1)), std::invalid_argument);
  EXPECT_NO_THROW(bus.publish(planOf(1, 2, 1)));  // relaying is speaking for oneself
}

}  // namespace
}  // namespace dnmpc
