#include "tests/tools/launch/plain_dds_driver.h"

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

PlainDdsDriver::PlainDdsDriver(int domain_id, const std::string& partition) {
  DomainParticipantQos qos = plainLoopbackQos("vehicle_driver");
  participant_ = DomainParticipantFactory::get_instance()->create_participant(
      static_cast<DomainId_t>(domain_id), qos);
  if (participant_ == nullptr) throw std::runtime_error("driver: no participant");

  TypeSupport measurement_type(new dnmpc_idl::VehicleMeasurementPubSubType());
  TypeSupport command_type(new dnmpc_idl::VehicleCommandPubSubType());
  measurement_type.register_type(participant_);
  command_type.register_type(participant_);
  Topic* measurements = participant_->create_topic(
      "dnmpc/vehicle_measurement", measurement_type.get_type_name(), TOPIC_QOS_DEFAULT);
  Topic* commands = participant_->create_topic("dnmpc/vehicle_command",
                                               command_type.get_type_name(), TOPIC_QOS_DEFAULT);
  PublisherQos publisher_qos;
  publisher_qos.partition().push_back(partition.c_str());
  SubscriberQos subscriber_qos;
  subscriber_qos.partition().push_back(partition.c_str());
  Publisher* publisher = participant_->create_publisher(publisher_qos);
  Subscriber* subscriber = participant_->create_subscriber(subscriber_qos);

  DataWriterQos writer_qos = DATAWRITER_QOS_DEFAULT;
  writer_qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  writer_qos.durability().kind = VOLATILE_DURABILITY_QOS;
  writer_qos.history().kind = KEEP_LAST_HISTORY_QOS;
  writer_qos.history().depth = 2;
  DataReaderQos reader_qos = DATAREADER_QOS_DEFAULT;
  reader_qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  reader_qos.durability().kind = VOLATILE_DURABILITY_QOS;
  reader_qos.history().kind = KEEP_LAST_HISTORY_QOS;
  reader_qos.history().depth = 2;
  if (measurements == nullptr || commands == nullptr || publisher == nullptr ||
      subscriber == nullptr) {
    throw std::runtime_error("driver: an entity could not be created");
  }
  measurement_writer_ = publisher->create_datawriter(measurements, writer_qos);
  command_reader_ = subscriber->create_datareader(commands, reader_qos);
  if (measurement_writer_ == nullptr || command_reader_ == nullptr) {
    throw std::runtime_error("driver: an endpoint could not be created");
  }
}

PlainDdsDriver::~PlainDdsDriver() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

int PlainDdsDriver::measurementReaders() const {
  PublicationMatchedStatus status;
  measurement_writer_->get_publication_matched_status(status);
  return status.current_count;
}

int PlainDdsDriver::commandWriters() const {
  SubscriptionMatchedStatus status;
  command_reader_->get_subscription_matched_status(status);
  return status.current_count;
}

bool PlainDdsDriver::writeMeasurement(const dnmpc_idl::VehicleMeasurement& measurement) {
  dnmpc_idl::VehicleMeasurement sample = measurement;
  return measurement_writer_->write(&sample);
}

std::vector<dnmpc_idl::VehicleCommand> PlainDdsDriver::takeCommands(
    std::chrono::milliseconds timeout) {
  std::vector<dnmpc_idl::VehicleCommand> taken;
  const eprosima::fastrtps::Duration_t wait(0, static_cast<std::uint32_t>(timeout.count() * 1'000'000));
  if (!command_reader_->wait_for_unread_message(wait)) return taken;
  dnmpc_idl::VehicleCommand command;
  SampleInfo info;
  while (command_reader_->take_next_sample(&command, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) taken.push_back(command);
  }
  return taken;
}

}  // namespace dnmpc::testing
