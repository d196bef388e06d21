// Typed endpoints over real DDS on loopback: resource limits (12+ keys), matched-count waits,
// mission durability, lockstep and recorder topics losing nothing, large payloads.
#include "common/dds/endpoints.h"

#include <gtest/gtest.h>

#include <memory>
#include <set>
#include <thread>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstring>
#include <functional>

#include "idl/dnmpcPubSubTypes.h"

#include "common/codec/codec_layout.h"

#include "tests/common/dds/dds_test_support.h"

namespace dnmpc {
namespace {

using testing::kDiscoveryTimeout;
using testing::testParticipantOptions;

TrajectoryPacket packetFrom(std::int32_t origin_id, std::uint64_t sequence, int payload_size = 84) {
  TrajectoryPacket packet;
  packet.origin_id = origin_id;
  packet.sender_id = origin_id;
  packet.sequence = sequence;
  packet.trajectory.codec = CodecKind::kNeuralNetwork;
  packet.trajectory.payload.assign(static_cast<std::size_t>(payload_size), 0.5f);
  packet.trajectory.normalisation.assign(12, 1.0f);
  return packet;
}

// Takes from `reader` until `done` holds for what was taken or the timeout passes.
template <typename Message, typename Done>
std::vector<Message> takeUntil(DdsReader<Message>& reader, Done done,
                               std::chrono::nanoseconds timeout) {
  std::vector<Message> taken;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done(taken) && std::chrono::steady_clock::now() < deadline) {
    reader.waitForMessages(std::chrono::milliseconds(50));
    reader.take(&taken);
  }
  return taken;
}

TEST(DdsEndpoints, OneReaderSeesSixteenKeyedWriters) {
  // Fast DDS's default max_instances (10) would silently keep only 10 of these keys.
  constexpr int kWriterCount = 16;
  DdsParticipant writers_participant(testParticipantOptions("keyed_writers"));
  DdsParticipant reader_participant(testParticipantOptions("keyed_reader"));
  DdsReader<TrajectoryPacket> reader(reader_participant);
  eprosima::fastdds::dds::DataReaderQos default_limits = TopicTraits<TrajectoryPacket>::readerQos();
  default_limits.resource_limits().max_instances = 10;
  default_limits.resource_limits().max_samples = 10 * default_limits.history().depth;
  DdsReader<TrajectoryPacket> reader_with_default_limits(reader_participant, default_limits);

  std::vector<std::unique_ptr<DdsWriter<TrajectoryPacket>>> writers;
  for (int i = 0; i < kWriterCount; ++i) {
    writers.push_back(std::make_unique<DdsWriter<TrajectoryPacket>>(writers_participant));
  }
  ASSERT_EQ(reader.waitForMatchedWriters(kWriterCount, kDiscoveryTimeout), kWriterCount);
  for (auto& writer : writers) ASSERT_EQ(writer->waitForMatchedReaders(2, kDiscoveryTimeout), 2);
  for (int i = 0; i < kWriterCount; ++i) ASSERT_TRUE(writers[i]->write(packetFrom(100 + i, 1)));

  auto origins_of = [](const std::vector<TrajectoryPacket>& packets) {
    std::set<std::int32_t> origins;
    for (const TrajectoryPacket& packet : packets) origins.insert(packet.origin_id);
    return origins;
  };
  const std::vector<TrajectoryPacket> received = takeUntil(
      reader, [&](const auto& taken) { return origins_of(taken).size() == kWriterCount; },
      kDiscoveryTimeout);
  EXPECT_EQ(origins_of(received).size(), static_cast<std::size_t>(kWriterCount));

  // Control: a reader with the default instance limit keeps at most 10 of the 16 keys.
  for (auto& writer : writers) writer->waitForAcknowledgments(std::chrono::milliseconds(200));
  std::vector<TrajectoryPacket> limited;
  reader_with_default_limits.take(&limited);
  EXPECT_LE(origins_of(limited).size(), 10u);
}

TEST(DdsEndpoints, WaitForMatchedReportsHowManyMatched) {
  DdsParticipant participant(testParticipantOptions("matching"));
  DdsWriter<ClockTick> writer(participant);
  EXPECT_EQ(writer.waitForMatchedReaders(1, std::chrono::milliseconds(100)), 0);
  DdsParticipant other(testParticipantOptions("matching_other"));
  DdsReader<ClockTick> first_reader(other);
  DdsReader<ClockTick> second_reader(other);
  EXPECT_EQ(writer.waitForMatchedReaders(2, kDiscoveryTimeout), 2);
  // Asking for more than exist returns the count reached when the timeout passes.
  EXPECT_EQ(writer.waitForMatchedReaders(3, std::chrono::milliseconds(100)), 2);
  EXPECT_EQ(first_reader.waitForMatchedWriters(1, kDiscoveryTimeout), 1);
}

TEST(DdsEndpoints, LateMissionReaderGetsTheMission) {
  DdsParticipant leader(testParticipantOptions("mission_leader"));
  DdsWriter<MissionMessage> writer(leader);
  MissionMessage mission;
  mission.leader_id = 1;
  mission.cruise_speed_mps = 3.0;
  mission.waypoints_m = {Vector2(0, 0), Vector2(50, 0)};
  mission.agent_ids = {1, 2};
  mission.formation_offsets_m = {Vector2(0, 0), Vector2(-5, 5)};
  ASSERT_TRUE(writer.write(mission));  // before anyone listens

  DdsParticipant follower(testParticipantOptions("mission_follower"));
  DdsReader<MissionMessage> reader(follower);
  const std::vector<MissionMessage> received = takeUntil(
      reader, [](const auto& taken) { return !taken.empty(); }, kDiscoveryTimeout);
  ASSERT_EQ(received.size(), 1u);
  EXPECT_EQ(received[0].waypoints_m, mission.waypoints_m);
  EXPECT_EQ(received[0].formation_offsets_m, mission.formation_offsets_m);
}

TEST(DdsEndpoints, LockstepTopicsLoseNothingAndKeepOrder) {
  constexpr std::uint64_t kTickCount = 300;
  DdsParticipant clock(testParticipantOptions("clock"));
  DdsParticipant agent(testParticipantOptions("agent"));
  DdsWriter<ClockTick> tick_writer(clock);
  DdsReader<ClockTick> tick_reader(agent);
  DdsWriter<StepDone> done_writer(agent);
  DdsReader<StepDone> done_reader(clock);
  ASSERT_EQ(tick_writer.waitForMatchedReaders(1, kDiscoveryTimeout), 1);
  ASSERT_EQ(done_writer.waitForMatchedReaders(1, kDiscoveryTimeout), 1);

  // A burst, without waiting between samples: a history of 1024 and reliability keep them all.
  for (std::uint64_t step = 0; step < kTickCount; ++step) {
    ASSERT_TRUE(tick_writer.write(ClockTick{step, static_cast<std::int64_t>(step) * 100, false, {}, {}}));
    ASSERT_TRUE(done_writer.write(StepDone{5, step}));
  }
  const auto ticks = takeUntil(
      tick_reader, [&](const auto& taken) { return taken.size() >= kTickCount; },
      kDiscoveryTimeout);
  const auto dones = takeUntil(
      done_reader, [&](const auto& taken) { return taken.size() >= kTickCount; },
      kDiscoveryTimeout);
  ASSERT_EQ(ticks.size(), kTickCount);
  ASSERT_EQ(dones.size(), kTickCount);
  for (std::uint64_t step = 0; step < kTickCount; ++step) {
    EXPECT_EQ(ticks[step].step, step);
    EXPECT_EQ(dones[step].step, step);
    EXPECT_EQ(dones[step].agent_id, 5);
  }
  EXPECT_EQ(tick_reader.droppedCount(), 0u);
}

TEST(DdsEndpoints, RecorderGetsEveryStepReportOfEveryAgent) {
  constexpr int kAgentCount = 12;
  constexpr int kStepsPerAgent = 50;
  DdsParticipant agents(testParticipantOptions("reporting_agents"));
  DdsParticipant recorder(testParticipantOptions("recorder"));
  DdsReader<AgentStepReport> reader(recorder);
  DdsWriter<AgentStepReport> writer(agents);
  ASSERT_EQ(writer.waitForMatchedReaders(1, kDiscoveryTimeout), 1);
  for (int step = 0; step < kStepsPerAgent; ++step) {
    for (int agent_id = 0; agent_id < kAgentCount; ++agent_id) {
      AgentStepReport report;
      report.agent_id = agent_id;
      report.stamp_ns = step;
      ASSERT_TRUE(writer.write(report));
    }
  }
  const auto reports = takeUntil(
      reader,
      [&](const auto& taken) { return taken.size() >= std::size_t{kAgentCount * kStepsPerAgent}; },
      kDiscoveryTimeout);
  ASSERT_EQ(reports.size(), std::size_t{kAgentCount * kStepsPerAgent});
  std::set<std::pair<int, std::int64_t>> distinct;
  for (const AgentStepReport& report : reports) distinct.insert({report.agent_id, report.stamp_ns});
  EXPECT_EQ(distinct.size(), reports.size());
}

TEST(DdsEndpoints, VehicleStatesOfSixteenAgentsArriveWithTheNewestOfEach) {
  // One instance per agent beyond Fast DDS's default 10; KEEP_LAST 2 may replace an older
  // unacknowledged state, but the newest of every agent arrives.
  constexpr int kAgentCount = 16;
  constexpr int kStepsPerAgent = 5;
  DdsParticipant vehicles(testParticipantOptions("vehicles"));
  DdsParticipant sensing(testParticipantOptions("sensing_agent"));
  DdsWriter<VehicleStateSample> writer(vehicles);
  DdsReader<VehicleStateSample> reader(sensing);
  ASSERT_EQ(writer.waitForMatchedReaders(1, kDiscoveryTimeout), 1);
  ASSERT_EQ(reader.waitForMatchedWriters(1, kDiscoveryTimeout), 1);
  for (int step = 0; step < kStepsPerAgent; ++step) {
    for (int agent_id = 1; agent_id <= kAgentCount; ++agent_id) {
      VehicleStateSample sample;
      sample.agent_id = agent_id;
      sample.stamp_ns = step * 100'000'000ll;
      sample.state << agent_id, step, -agent_id, 0.0, 0.5, 0.0;
      ASSERT_TRUE(writer.write(sample));
    }
  }
  EXPECT_TRUE(writer.waitForAcknowledgments(kDiscoveryTimeout));
  constexpr std::int64_t kLast = (kStepsPerAgent - 1) * 100'000'000ll;
  auto newest_of_each = [&](const std::vector<VehicleStateSample>& taken) {
    std::set<std::int32_t> agents;
    for (const VehicleStateSample& sample : taken) {
      if (sample.stamp_ns == kLast) agents.insert(sample.agent_id);
    }
    return agents.size() == std::size_t{kAgentCount};
  };
  const auto received = takeUntil(reader, newest_of_each, kDiscoveryTimeout);
  EXPECT_TRUE(newest_of_each(received));
  for (const VehicleStateSample& sample : received) {
    EXPECT_EQ(sample.state(kX), sample.agent_id);
    EXPECT_EQ(sample.state(kVx) * 100'000'000.0, static_cast<double>(sample.stamp_ns));
  }
  EXPECT_EQ(reader.droppedCount(), 0u);
}

TEST(DdsEndpoints, APlanAtTheTypesBoundArrivesWhole) {
  DdsParticipant sender(testParticipantOptions("large_sender"));
  DdsParticipant receiver(testParticipantOptions("large_receiver"));
  DdsWriter<TrajectoryPacket> writer(sender);
  DdsReader<TrajectoryPacket> reader(receiver);
  ASSERT_EQ(writer.waitForMatchedReaders(1, kDiscoveryTimeout), 1);
  TrajectoryPacket packet = packetFrom(9, 1, kMaxPayloadFloats);
  packet.trajectory.normalisation.assign(kMaxNormalisationFloats, 2.0f);
  for (std::size_t i = 0; i < packet.trajectory.payload.size(); ++i) {
    packet.trajectory.payload[i] = static_cast<float>(i);
  }
  ASSERT_TRUE(writer.write(packet));
  const auto received = takeUntil(
      reader, [](const auto& taken) { return !taken.empty(); }, kDiscoveryTimeout);
  ASSERT_EQ(received.size(), 1u);
  EXPECT_EQ(received[0].trajectory.payload, packet.trajectory.payload);
  EXPECT_EQ(received[0].trajectory.normalisation, packet.trajectory.normalisation);
}

// A stranger's plan type: the name of dnmpc's, but unbounded, as an older or edited IDL would
// make it. Its samples are CDR bytes prepared by the test; the key is the genuine type's.
struct RawPlan {
  std::vector<char> cdr;  // encapsulation header and body
  eprosima::fastrtps::rtps::InstanceHandle_t key;
};

class UnboundedPlanType : public eprosima::fastdds::dds::TopicDataType {
 public:
  UnboundedPlanType() {
    setName(dnmpc_idl::TrajectoryPacketPubSubType().getName());
    m_typeSize = 64;  // a guess: the stock memory policy grows the buffers
    m_isGetKeyDefined = true;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const RawPlan& plan = *static_cast<RawPlan*>(data);
    if (payload->max_size < plan.cdr.size()) return false;
    std::memcpy(payload->data, plan.cdr.data(), plan.cdr.size());
    payload->length = static_cast<std::uint32_t>(plan.cdr.size());
    payload->encapsulation = plan.cdr[1] == 0 ? CDR_BE : CDR_LE;
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override {
    return false;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    const std::size_t size = static_cast<RawPlan*>(data)->cdr.size();
    return [size] { return static_cast<std::uint32_t>(size); };
  }
  void* createData() override { return new RawPlan(); }
  void deleteData(void* data) override { delete static_cast<RawPlan*>(data); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool /*force_md5*/) override {
    *handle = static_cast<RawPlan*>(data)->key;
    return true;
  }
};

// The CDR bytes of `packet` with the genuine type's layout, however long its sequences.
RawPlan rawPlan(const TrajectoryPacket& packet) {
  dnmpc_idl::TrajectoryPacket idl;
  toIdl(packet, &idl);
  RawPlan plan;
  plan.cdr.resize(4096 + 4 * (idl.payload().size() + idl.normalisation().size()));
  eprosima::fastcdr::FastBuffer buffer(plan.cdr.data(), plan.cdr.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  idl.serialize(cdr);
  plan.cdr.resize(cdr.getSerializedDataLength());
  dnmpc_idl::TrajectoryPacket key_only;
  key_only.origin_id(packet.origin_id);
  dnmpc_idl::TrajectoryPacketPubSubType().getKey(&key_only, &plan.key);
  return plan;
}

// The plan type is bounded (idl/dnmpc.idl), so its serialized size has a maximum that the plan
// readers preallocate (common/dds/topic_qos.cc). The IDL's own type cannot even write a larger
// sample; a stranger with an unbounded type of the same name can, and the reader refuses it
// before it is taken, while the stranger's samples within the bound still arrive.
TEST(DdsEndpoints, APlanLargerThanTheTypesBoundIsRefusedByWriterAndReader) {
  const testing::IntraprocessDeliveryOff between_processes;

  DdsParticipant sender(testParticipantOptions("oversize_sender"));
  DdsParticipant stranger(testParticipantOptions("oversize_stranger"));
  DdsParticipant receiver(testParticipantOptions("oversize_receiver"));
  DdsWriter<TrajectoryPacket> own_writer(sender);
  eprosima::fastdds::dds::TypeSupport unbounded(new UnboundedPlanType());
  eprosima::fastdds::dds::Topic* topic =
      stranger.topic(TopicTraits<TrajectoryPacket>::kTopicName, unbounded);
  eprosima::fastdds::dds::DataWriterQos stock = eprosima::fastdds::dds::DATAWRITER_QOS_DEFAULT;
  stock.reliability().kind = eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  ASSERT_EQ(stock.endpoint().history_memory_policy,
            eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE);
  eprosima::fastdds::dds::DataWriter* stranger_writer =
      stranger.publisher()->create_datawriter(topic, stock);
  ASSERT_NE(stranger_writer, nullptr);
  DdsReader<TrajectoryPacket> reader(receiver);
  ASSERT_EQ(own_writer.waitForMatchedReaders(1, kDiscoveryTimeout), 1);
  ASSERT_EQ(reader.waitForMatchedWriters(2, kDiscoveryTimeout), 2);

  // The bounded type's maximum counts every sequence full (payload, normalisation, the
  // 80-byte signature): beyond it, the own writer refuses.
  TrajectoryPacket beyond = packetFrom(7, 1, kMaxPayloadFloats + 1);
  beyond.trajectory.normalisation.assign(kMaxNormalisationFloats, 1.0f);
  beyond.signature.assign(80, 0x5a);
  EXPECT_FALSE(own_writer.write(beyond));
  RawPlan oversize = rawPlan(packetFrom(8, 1, 100000));  // 400 kB, fragmented
  EXPECT_TRUE(stranger_writer->write(&oversize));
  RawPlan beyond_raw = rawPlan(beyond);
  EXPECT_TRUE(stranger_writer->write(&beyond_raw));
  RawPlan small = rawPlan(packetFrom(9, 1));
  EXPECT_TRUE(stranger_writer->write(&small));
  const auto received = takeUntil(
      reader, [](const auto& taken) { return !taken.empty(); }, kDiscoveryTimeout);
  // Give a refused sample the time the delivered one took to arrive, and some.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::vector<TrajectoryPacket> all = received;
  reader.take(&all);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].origin_id, 9);
  stranger.publisher()->delete_datawriter(stranger_writer);
}

}  // namespace
}  // namespace dnmpc
