#include "common/dds/dds_trajectory_bus.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "common/dds/sender_filter.h"
#include "common/dds/topic_qos.h"

namespace dnmpc {
namespace {

// Fast DDS's default limit on expression parameters of a content filter.
constexpr std::size_t kMaxFilterParameters = 100;

std::vector<std::int32_t> checkedInNeighbours(std::int32_t agent_id,
                                              std::vector<std::int32_t> in_neighbour_ids) {
  if (agent_id < 0) {
    throw std::invalid_argument("trajectory bus: agent id " + std::to_string(agent_id) +
                                " is negative; expected an id >= 0");
  }
  std::sort(in_neighbour_ids.begin(), in_neighbour_ids.end());
  for (std::size_t i = 0; i < in_neighbour_ids.size(); ++i) {
    const std::int32_t id = in_neighbour_ids[i];
    if (id < 0 || id == agent_id || (i > 0 && id == in_neighbour_ids[i - 1])) {
      throw std::invalid_argument("trajectory bus of agent " + std::to_string(agent_id) +
                                  ": in-neighbour id " + std::to_string(id) +
                                  " is negative, repeated or the agent itself; expected "
                                  "distinct ids >= 0 of other agents");
    }
  }
  if (in_neighbour_ids.size() > kMaxFilterParameters) {
    throw std::invalid_argument("trajectory bus of agent " + std::to_string(agent_id) + ": " +
                                std::to_string(in_neighbour_ids.size()) +
                                " in-neighbours; the DDS content filter takes at most " +
                                std::to_string(kMaxFilterParameters));
  }
  return in_neighbour_ids;
}

}  // namespace

ContentFilter DdsTrajectoryBus::inNeighbourFilter(
    std::int32_t agent_id, const std::vector<std::int32_t>& in_neighbour_ids) {
  ContentFilter filter;
  filter.topic_name = std::string(TopicTraits<TrajectoryPacket>::kTopicName) + "/to_agent_" +
                      std::to_string(agent_id);
  filter.filter_class = kSenderFilterClass;
  filter.expression = kSenderFilterExpression;
  for (const std::int32_t id : in_neighbour_ids) filter.parameters.push_back(std::to_string(id));
  return filter;
}

std::string DdsTrajectoryBus::planPartition(const std::string& partition, std::int32_t sender_id) {
  return (partition.empty() ? std::string() : partition + "/") + "plans_from_" +
         std::to_string(sender_id);
}

DdsTrajectoryBus::DdsTrajectoryBus(DdsParticipant& participant, std::int32_t agent_id,
                                   const std::vector<std::int32_t>& in_neighbour_ids,
                                   PlanDelivery delivery)
    : agent_id_(agent_id),
      in_neighbour_ids_(checkedInNeighbours(agent_id, in_neighbour_ids)),
      writer_(participant, TopicTraits<TrajectoryPacket>::writerQos(),
              participant.publisherIn({planPartition(participant.options().partition, agent_id)})) {
  if (!in_neighbour_ids_.empty()) {
    std::vector<std::string> partitions;
    for (const std::int32_t id : in_neighbour_ids_) {
      partitions.push_back(planPartition(participant.options().partition, id));
    }
    reader_ = std::make_unique<DdsReader<TrajectoryPacket>>(
        participant,
        delivery == PlanDelivery::kBestEffort ? realTimeTrajectoryReaderQos()
                                              : TopicTraits<TrajectoryPacket>::readerQos(),
        inNeighbourFilter(agent_id_, in_neighbour_ids_), participant.subscriberIn(partitions));
  }
}

void DdsTrajectoryBus::publish(const TrajectoryPacket& packet) {
  if (packet.sender_id != agent_id_) {
    throw std::invalid_argument("trajectory bus of agent " + std::to_string(agent_id_) +
                                " asked to publish a packet with sender_id " +
                                std::to_string(packet.sender_id) + "; expected " +
                                std::to_string(agent_id_));
  }
  if (!writer_.write(packet)) ++publish_failure_count_;
}

void DdsTrajectoryBus::receive(std::vector<TrajectoryPacket>* packets) {
  if (reader_ != nullptr) reader_->take(packets);
}

int DdsTrajectoryBus::waitForMatchedReaders(int expected, std::chrono::nanoseconds timeout) const {
  return writer_.waitForMatchedReaders(expected, timeout);
}

int DdsTrajectoryBus::waitForMatchedWriters(int expected, std::chrono::nanoseconds timeout) const {
  return reader_ == nullptr ? 0 : reader_->waitForMatchedWriters(expected, timeout);
}

bool DdsTrajectoryBus::waitForDelivery(std::chrono::nanoseconds timeout) {
  return writer_.waitForAcknowledgments(timeout);
}

bool DdsTrajectoryBus::waitForPackets(std::chrono::nanoseconds timeout) const {
  return reader_ != nullptr && reader_->waitForMessages(timeout);
}

std::uint64_t DdsTrajectoryBus::droppedCount() const {
  return reader_ == nullptr ? 0 : reader_->droppedCount();
}

}  // namespace dnmpc
