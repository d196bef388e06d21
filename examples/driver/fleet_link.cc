#include "examples/driver/fleet_link.h"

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
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "idl/dnmpcPubSubTypes.h"

namespace dnmpc_driver {
namespace {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

Locator_t loopback() {
  Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(locator, 127, 0, 0, 1);
  return locator;
}

// UDPv4 on 127.0.0.1 only: unicast discovery locators and peers, no multicast, nothing on
// another interface. Up to 64 participants on the host find each other.
DomainParticipantQos loopbackQos() {
  DomainParticipantQos qos;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {"127.0.0.1"};
  udp->maxInitialPeersRange = 64;
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.push_back(udp);
  auto& builtin = qos.wire_protocol().builtin;
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(loopback());
  builtin.initialPeersList.clear();
  builtin.initialPeersList.push_back(loopback());
  qos.wire_protocol().default_multicast_locator_list.clear();
  qos.wire_protocol().default_unicast_locator_list.clear();
  qos.wire_protocol().default_unicast_locator_list.push_back(loopback());
  // Announce often at first, so that the agents meet the driver in well under a second.
  builtin.discovery_config.initial_announcements.count = 30;
  builtin.discovery_config.initial_announcements.period = eprosima::fastrtps::Duration_t(0, 100'000'000);
  return qos;
}

// DDS Security with Fast DDS's builtin plugins from a keystore made by dnmpc-keys init.
void addSecurity(const std::string& keystore, const std::string& identity,
                 DomainParticipantQos* qos) {
  auto file = [&](const std::string& relative) {
    const std::filesystem::path path = std::filesystem::absolute(keystore + "/" + relative);
    if (!std::filesystem::is_regular_file(path)) {
      throw std::runtime_error("keystore: " + path.string() + " does not exist (a keystore of " +
                               "dnmpc-keys init, with the identity " + identity + "?)");
    }
    return "file://" + path.string();
  };
  auto& properties = qos->properties().properties();
  properties.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  properties.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file("identity_ca.pem"));
  properties.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate",
                          file(identity + "/cert.pem"));
  properties.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(identity + "/key.pem"));
  properties.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  properties.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca",
                          file("permissions_ca.pem"));
  properties.emplace_back("dds.sec.access.builtin.Access-Permissions.governance",
                          file("governance.p7s"));
  properties.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions",
                          file(identity + "/permissions.p7s"));
  properties.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

// Reliable, `durability`, keep last `depth`; no data sharing (the transport alone carries the
// samples).
template <typename Qos>
Qos endpointQos(Qos qos, DurabilityQosPolicyKind durability, int depth) {
  qos.reliability().kind = RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = durability;
  qos.history().kind = KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  qos.data_sharing().off();
  return qos;
}

}  // namespace

std::string FleetLink::vehiclePartition(const std::string& partition, int vehicle_id) {
  return (partition.empty() ? std::string() : partition + "/") + "vehicle_" +
         std::to_string(vehicle_id);
}

FleetLink::FleetLink(const FleetLinkOptions& options) {
  DomainParticipantFactory* factory = DomainParticipantFactory::get_instance();
  DomainParticipantQos qos;
  const char* profiles_file = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  if (profiles_file != nullptr && *profiles_file != '\0') {
    if (options.keystore.empty() && !options.insecure) {
      throw std::invalid_argument(
          std::string("FASTRTPS_DEFAULT_PROFILES_FILE=") + profiles_file +
          " puts the driver on a network and no --keystore was given, so anyone on it could "
          "command this vehicle; give --keystore DIR (with driver_" +
          std::to_string(options.vehicle_id) + "), or --insecure to run without DDS Security");
    }
    if (options.keystore.empty()) {
      std::fprintf(stderr, "WARNING: dnmpc-driver-example %d runs WITHOUT DDS Security "
                           "(--insecure) with the profile %s\n",
                   options.vehicle_id, profiles_file);
    }
    // The host's profile (its default participant profile): dnmpc-profile writes one.
    factory->load_profiles();
    qos = factory->get_default_participant_qos();
  } else {
    qos = loopbackQos();
  }
  const std::string identity = "driver_" + std::to_string(options.vehicle_id);
  qos.name("dnmpc_" + identity + (options.partition.empty() ? "" : "@" + options.partition));
  if (!options.keystore.empty()) addSecurity(options.keystore, identity, &qos);
  participant_ = factory->create_participant(static_cast<DomainId_t>(options.domain_id), qos);
  if (participant_ == nullptr) {
    throw std::runtime_error("Fast DDS refused the participant" +
                             std::string(options.keystore.empty()
                                             ? ""
                                             : " (is " + options.keystore +
                                                   " a keystore of dnmpc-keys init?)"));
  }
  TypeSupport measurement_type(new dnmpc_idl::VehicleMeasurementPubSubType());
  TypeSupport command_type(new dnmpc_idl::VehicleCommandPubSubType());
  TypeSupport start_type(new dnmpc_idl::RunStartPubSubType());
  measurement_type.register_type(participant_);
  command_type.register_type(participant_);
  start_type.register_type(participant_);
  Topic* measurements = participant_->create_topic(
      "dnmpc/vehicle_measurement", measurement_type.get_type_name(), TOPIC_QOS_DEFAULT);
  Topic* commands = participant_->create_topic("dnmpc/vehicle_command",
                                               command_type.get_type_name(), TOPIC_QOS_DEFAULT);
  if (measurements == nullptr || commands == nullptr) {
    throw std::runtime_error("Fast DDS refused the vehicle topics");
  }
  const std::string vehicle = vehiclePartition(options.partition, options.vehicle_id);
  PublisherQos publisher_qos;
  publisher_qos.partition().push_back(vehicle.c_str());
  SubscriberQos subscriber_qos;
  subscriber_qos.partition().push_back(vehicle.c_str());
  Publisher* publisher = participant_->create_publisher(publisher_qos);
  Subscriber* subscriber = participant_->create_subscriber(subscriber_qos);
  if (publisher == nullptr || subscriber == nullptr) {
    throw std::runtime_error("Fast DDS refused a publisher or subscriber in partition " + vehicle);
  }
  measurement_writer_ = publisher->create_datawriter(
      measurements, endpointQos(DATAWRITER_QOS_DEFAULT, VOLATILE_DURABILITY_QOS, 2));
  command_reader_ = subscriber->create_datareader(
      commands, endpointQos(DATAREADER_QOS_DEFAULT, VOLATILE_DURABILITY_QOS, 2));
  if (measurement_writer_ == nullptr || command_reader_ == nullptr) {
    throw std::runtime_error("Fast DDS refused the measurement writer or the command reader in "
                             "partition " + vehicle +
                             (options.keystore.empty()
                                  ? std::string()
                                  : " (the keystore's " + identity +
                                        " may use vehicle " + std::to_string(options.vehicle_id) +
                                        "'s topics only: a keystore of this fleet?)"));
  }
  if (options.read_run_start) {
    Topic* start = participant_->create_topic("dnmpc/run_start", start_type.get_type_name(),
                                              TOPIC_QOS_DEFAULT);
    SubscriberQos fleet_qos;
    if (!options.partition.empty()) fleet_qos.partition().push_back(options.partition.c_str());
    Subscriber* fleet = participant_->create_subscriber(fleet_qos);
    if (start == nullptr || fleet == nullptr) throw std::runtime_error("no run_start topic");
    start_reader_ = fleet->create_datareader(
        start, endpointQos(DATAREADER_QOS_DEFAULT, TRANSIENT_LOCAL_DURABILITY_QOS, 1));
    if (start_reader_ == nullptr) throw std::runtime_error("Fast DDS refused the run_start reader");
  }
}

FleetLink::~FleetLink() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

bool FleetLink::agentMatched() const {
  PublicationMatchedStatus publication;
  measurement_writer_->get_publication_matched_status(publication);
  SubscriptionMatchedStatus subscription;
  command_reader_->get_subscription_matched_status(subscription);
  return publication.current_count > 0 && subscription.current_count > 0;
}

bool FleetLink::agentLeft() {
  SubscriptionMatchedStatus subscription;
  command_reader_->get_subscription_matched_status(subscription);
  if (subscription.current_count > 0) matched_once_ = true;
  return matched_once_ && subscription.current_count == 0;
}

bool FleetLink::writeMeasurement(const dnmpc_idl::VehicleMeasurement& measurement) {
  dnmpc_idl::VehicleMeasurement sample = measurement;
  return measurement_writer_->write(&sample);
}

void FleetLink::flush(std::chrono::milliseconds timeout) {
  measurement_writer_->wait_for_acknowledgments(
      eprosima::fastrtps::Duration_t(static_cast<double>(timeout.count()) * 1e-3));
}

std::vector<dnmpc_idl::VehicleCommand> FleetLink::takeCommands(std::chrono::microseconds timeout) {
  std::vector<dnmpc_idl::VehicleCommand> taken;
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(timeout);
  const eprosima::fastrtps::Duration_t wait(
      static_cast<std::int32_t>(seconds.count()),
      static_cast<std::uint32_t>(std::chrono::nanoseconds(timeout - seconds).count()));
  if (!command_reader_->wait_for_unread_message(wait)) return taken;
  dnmpc_idl::VehicleCommand command;
  SampleInfo info;
  while (command_reader_->take_next_sample(&command, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) taken.push_back(command);
  }
  return taken;
}

std::optional<std::int64_t> FleetLink::runStart_unix_ns() {
  if (start_unix_ns_ || start_reader_ == nullptr) return start_unix_ns_;
  dnmpc_idl::RunStart start;
  SampleInfo info;
  while (start_reader_->take_next_sample(&start, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) start_unix_ns_ = start.start_unix_ns();
  }
  return start_unix_ns_;
}

}  // namespace dnmpc_driver
