#include "tests/tools/launch/plain_dds_intruder.h"

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <memory>
#include <stdexcept>

#include "idl/dnmpcPubSubTypes.h"
#include "tests/tools/launch/plain_dds_loopback.h"

namespace dnmpc::testing {

using namespace eprosima::fastdds::dds;

PlainDdsIntruder::PlainDdsIntruder(
    int domain_id, const std::string& partition,
    const std::vector<std::pair<std::string, std::string>>& security_properties,
    const std::string& name) {
  DomainParticipantQos qos = plainLoopbackQos(name);
  for (const auto& [name, value] : security_properties) {
    qos.properties().properties().emplace_back(name, value);
  }
  participant_ = DomainParticipantFactory::get_instance()->create_participant(
      static_cast<DomainId_t>(domain_id), qos);
  if (participant_ == nullptr) throw std::runtime_error("intruder: no participant");

  TypeSupport plan_type(new dnmpc_idl::TrajectoryPacketPubSubType());
  TypeSupport tick_type(new dnmpc_idl::ClockTickPubSubType());
  plan_type.register_type(participant_);
  tick_type.register_type(participant_);
  plan_topic_ = participant_->create_topic("dnmpc/trajectory", plan_type.get_type_name(),
                                           TOPIC_QOS_DEFAULT);
  tick_topic_ = participant_->create_topic("dnmpc/clock_tick", tick_type.get_type_name(),
                                           TOPIC_QOS_DEFAULT);

  // The run's partition and, by wildcard, every partition under it: the agents' plans travel
  // in per-sender partitions (P/plans_from_<id>), and a participant may join any of them.
  const std::string every_below = partition + "/*";
  PublisherQos publisher_qos;
  publisher_qos.partition().push_back(partition.c_str());
  publisher_qos.partition().push_back(every_below.c_str());
  SubscriberQos subscriber_qos;
  subscriber_qos.partition().push_back(partition.c_str());
  subscriber_qos.partition().push_back(every_below.c_str());
  publisher_ = participant_->create_publisher(publisher_qos);
  subscriber_ = participant_->create_subscriber(subscriber_qos);

  // Stock QoS apart from what matching needs: reliable (the agents' readers are), volatile.
  DataWriterQos writer_qos = DATAWRITER_QOS_DEFAULT;
  writer_qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  writer_qos.durability().kind = VOLATILE_DURABILITY_QOS;
  plan_writer_ = publisher_->create_datawriter(plan_topic_, writer_qos);
  tick_writer_ = publisher_->create_datawriter(tick_topic_, writer_qos);
  TypeSupport request_type(new dnmpc_idl::MissionRequestPubSubType());
  request_type.register_type(participant_);
  request_topic_ = participant_->create_topic("dnmpc/mission_request",
                                              request_type.get_type_name(), TOPIC_QOS_DEFAULT);
  if (request_topic_ != nullptr) {
    DataWriterQos request_qos = writer_qos;
    request_qos.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
    request_writer_ = publisher_->create_datawriter(request_topic_, request_qos);
  }
  DataReaderQos reader_qos = DATAREADER_QOS_DEFAULT;
  reader_qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  reader_qos.durability().kind = VOLATILE_DURABILITY_QOS;
  plan_reader_ = subscriber_->create_datareader(plan_topic_, reader_qos);
  const bool ticks_allowed = security_properties.empty();
  if (plan_topic_ == nullptr || tick_topic_ == nullptr || plan_writer_ == nullptr ||
      (tick_writer_ == nullptr && ticks_allowed) || plan_reader_ == nullptr) {
    throw std::runtime_error("intruder: an entity could not be created");
  }
}

PlainDdsIntruder::~PlainDdsIntruder() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

int PlainDdsIntruder::planReaders() const {
  PublicationMatchedStatus status;
  plan_writer_->get_publication_matched_status(status);
  return status.current_count;
}

int PlainDdsIntruder::tickReaders() const {
  if (tick_writer_ == nullptr) return 0;
  PublicationMatchedStatus status;
  tick_writer_->get_publication_matched_status(status);
  return status.current_count;
}

std::optional<dnmpc_idl::TrajectoryPacket> PlainDdsIntruder::newestDirectPlan(int origin_id) {
  dnmpc_idl::TrajectoryPacket sample;
  SampleInfo info;
  while (plan_reader_->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data || sample.hop_count() != 0) continue;
    if (info.sample_identity.writer_guid() == plan_writer_->guid()) continue;  // our own forgery
    auto& newest = newest_[sample.origin_id()];
    if (sample.sequence_number() >= newest.sequence_number()) newest = sample;
  }
  const auto found = newest_.find(origin_id);
  if (found == newest_.end() || found->second.sequence_number() == 0) return std::nullopt;
  return found->second;
}

bool PlainDdsIntruder::writeMissionRequest(const dnmpc_idl::MissionRequest& request) {
  if (request_writer_ == nullptr) return false;
  dnmpc_idl::MissionRequest copy = request;
  return request_writer_->write(&copy);
}

int PlainDdsIntruder::missionRequestReaders() const {
  if (request_writer_ == nullptr) return 0;
  PublicationMatchedStatus status;
  request_writer_->get_publication_matched_status(status);
  return status.current_count;
}

bool PlainDdsIntruder::writePlan(dnmpc_idl::TrajectoryPacket packet) {
  return plan_writer_->write(&packet);
}

void PlainDdsIntruder::addStubbornReaders() {
  const std::vector<std::pair<const char*, TypeSupport>> topics = {
      {"dnmpc/trajectory", TypeSupport(new dnmpc_idl::TrajectoryPacketPubSubType())},
      {"dnmpc/vehicle_state", TypeSupport(new dnmpc_idl::VehicleStateSamplePubSubType())},
      {"dnmpc/clock_tick", TypeSupport(new dnmpc_idl::ClockTickPubSubType())},
      {"dnmpc/step_done", TypeSupport(new dnmpc_idl::StepDonePubSubType())},
      {"dnmpc/agent_step_log", TypeSupport(new dnmpc_idl::AgentStepLogPubSubType())},
      {"dnmpc/mission", TypeSupport(new dnmpc_idl::MissionMessagePubSubType())},
  };
  DataReaderQos qos = DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = VOLATILE_DURABILITY_QOS;
  qos.history().kind = KEEP_ALL_HISTORY_QOS;
  qos.resource_limits().max_samples = 1;
  qos.resource_limits().max_instances = 1;
  qos.resource_limits().max_samples_per_instance = 1;
  qos.resource_limits().allocated_samples = 1;
  for (const auto& [name, type] : topics) {
    TypeSupport support = type;
    support.register_type(participant_);  // a type already registered stays as it is
    TopicDescription* topic = participant_->lookup_topicdescription(name);
    if (topic == nullptr) topic = participant_->create_topic(name, support.get_type_name(), TOPIC_QOS_DEFAULT);
    DataReader* reader = topic == nullptr ? nullptr : subscriber_->create_datareader(topic, qos);
    if (reader == nullptr) throw std::runtime_error(std::string("intruder: no stubborn reader on ") + name);
    stubborn_readers_.push_back(reader);
  }
}

int PlainDdsIntruder::stubbornMatches() const {
  int matched = 0;
  for (DataReader* reader : stubborn_readers_) {
    SubscriptionMatchedStatus status;
    reader->get_subscription_matched_status(status);
    matched += status.current_count;
  }
  return matched;
}

bool PlainDdsIntruder::writeTick(const dnmpc_idl::ClockTick& tick) {
  if (tick_writer_ == nullptr) return false;
  dnmpc_idl::ClockTick copy = tick;
  return tick_writer_->write(&copy);
}

}  // namespace dnmpc::testing
