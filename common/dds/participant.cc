#include "common/dds/participant.h"

#include <fastdds/rtps/transport/SocketTransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <tinyxml2.h>

#include <algorithm>
#include <atomic>
#include <cassert>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "common/dds/dds_error.h"
#include "common/dds/security.h"
#include "common/dds/sender_filter.h"
#include "idl/dnmpcTypeObject.h"

namespace dnmpc {
namespace {

using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastdds::dds::DomainParticipantQos;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

Duration_t toDuration(std::chrono::nanoseconds duration) {
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(duration);
  return Duration_t(static_cast<std::int32_t>(seconds.count()),
                    static_cast<std::uint32_t>((duration - seconds).count()));
}

// 127.0.0.1 with port 0: Fast DDS fills in the well-known port of the domain and participant
// id (for initial peers: one port per participant id up to maxInitialPeersRange).
Locator_t loopbackLocator() {
  Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(locator, 127, 0, 0, 1);
  locator.port = 0;
  return locator;
}

std::vector<Locator_t> toVector(
    const eprosima::fastrtps::ResourceLimitedVector<Locator_t>& locators) {
  return std::vector<Locator_t>(locators.begin(), locators.end());
}

// The profile_name of the participant profile marked is_default_profile="true" in the file.
// Read from the file itself: Fast DDS's own default is process-wide and would still name a
// profile from a file loaded earlier.
std::string defaultParticipantProfileName(const std::string& profiles_file) {
  tinyxml2::XMLDocument document;
  if (document.LoadFile(profiles_file.c_str()) != tinyxml2::XML_SUCCESS) {
    throw std::invalid_argument("Fast DDS profiles file '" + profiles_file +
                                "' is not well-formed XML (" + document.ErrorStr() +
                                "); expected a <dds><profiles> file like "
                                "scenarios/fastdds_loopback.xml");
  }
  std::vector<std::string> default_profiles;
  // <dds><profiles><participant> or <profiles><participant>.
  const tinyxml2::XMLElement* root = document.RootElement();
  const tinyxml2::XMLElement* profiles =
      root != nullptr && std::string(root->Name()) == "profiles"
          ? root
          : (root != nullptr ? root->FirstChildElement("profiles") : nullptr);
  for (const tinyxml2::XMLElement* participant =
           profiles != nullptr ? profiles->FirstChildElement("participant") : nullptr;
       participant != nullptr; participant = participant->NextSiblingElement("participant")) {
    const char* is_default = participant->Attribute("is_default_profile");
    const char* profile_name = participant->Attribute("profile_name");
    if (is_default != nullptr && std::string(is_default) == "true" && profile_name != nullptr) {
      default_profiles.emplace_back(profile_name);
    }
  }
  if (default_profiles.size() != 1) {
    throw std::invalid_argument(
        "Fast DDS profiles file '" + profiles_file + "' has " +
        std::to_string(default_profiles.size()) +
        " default participant profiles; expected exactly one <participant profile_name=\"...\" "
        "is_default_profile=\"true\">. Refusing to fall back to Fast DDS's built-in set-up, "
        "which multicasts discovery on every interface");
  }
  return default_profiles.front();
}

DomainParticipantQos qosFromProfilesFile(const std::string& profiles_file,
                                         const std::string& name) {
  if (!std::filesystem::is_regular_file(profiles_file)) {
    throw std::invalid_argument("Fast DDS profiles file '" + profiles_file +
                                "' does not exist or is not a file (from " +
                                std::string(kDdsProfilesFileVariable) +
                                " or ParticipantOptions::profiles_file); expected an XML file "
                                "like scenarios/fastdds_loopback.xml");
  }
  const std::string profile_name = defaultParticipantProfileName(profiles_file);
  DomainParticipantFactory* factory = DomainParticipantFactory::get_instance();
  // Loads FASTRTPS_DEFAULT_PROFILES_FILE once per process; a file already parsed is not
  // parsed again, so loading it explicitly below is harmless.
  factory->load_profiles();
  if (factory->load_XML_profiles_file(profiles_file) != ReturnCode::RETCODE_OK) {
    throw std::invalid_argument("Fast DDS rejected the profiles file '" + profiles_file +
                                "' (see its log above); expected valid Fast DDS profiles like "
                                "scenarios/fastdds_loopback.xml");
  }
  DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile_name, qos) != ReturnCode::RETCODE_OK) {
    throw std::invalid_argument("Fast DDS has no participant profile '" + profile_name +
                                "' after loading '" + profiles_file + "'");
  }
  qos.name(name);
  return qos;
}

// The publisher or subscriber of these partitions from *cache, created with `qos` plus the
// partitions on first use; throws DdsError naming `what` when Fast DDS refuses it.
template <typename Entity, typename Qos, typename Create>
Entity* entityInPartitions(std::map<std::vector<std::string>, Entity*>* cache,
                           const std::vector<std::string>& partitions, Qos qos, Create create,
                           const std::string& what) {
  Entity*& entity = (*cache)[partitions];
  if (entity == nullptr) {
    for (const std::string& partition : partitions) qos.partition().push_back(partition.c_str());
    entity = create(qos);
    if (entity == nullptr) {
      cache->erase(partitions);
      throw DdsError("Fast DDS refused a " + what + " in " + std::to_string(partitions.size()) +
                     " partitions");
    }
  }
  return entity;
}

bool loopbackInterface(const std::string& address) {
  return address.rfind("127.", 0) == 0 || address == "::1" || address == "lo" ||
         address == "localhost";
}

// A locator that is not on loopback (an unset address, 0.0.0.0 or ::, binds where the
// transports allow, which reachBeyondLoopback checks on its own).
bool locatorBeyondLoopback(const Locator_t& locator) {
  if (locator.kind == LOCATOR_KIND_SHM) return false;
  if (IPLocator::isMulticast(locator)) return true;
  if (locator.kind == LOCATOR_KIND_UDPv4 || locator.kind == LOCATOR_KIND_TCPv4) {
    const auto* octets = IPLocator::getIPv4(locator);
    const bool unset = octets[0] == 0 && octets[1] == 0 && octets[2] == 0 && octets[3] == 0;
    return !unset && octets[0] != 127;
  }
  if (locator.kind == LOCATOR_KIND_UDPv6 || locator.kind == LOCATOR_KIND_TCPv6) {
    bool unset = true;
    bool loopback = true;  // ::1
    for (int i = 0; i < 16; ++i) {
      unset = unset && locator.address[i] == 0;
      loopback = loopback && locator.address[i] == (i == 15 ? 1 : 0);
    }
    return !unset && !loopback;
  }
  return true;  // a kind this check does not know
}

template <typename List>
std::string firstBeyondLoopback(const List& locators, const std::string& what) {
  for (const Locator_t& locator : locators) {
    if (locatorBeyondLoopback(locator)) {
      std::ostringstream text;
      text << what << " " << IPLocator::ip_to_string(locator);
      return text.str();
    }
  }
  return "";
}

}  // namespace

std::string reachBeyondLoopback(const DomainParticipantQos& qos) {
  if (qos.transport().use_builtin_transports) {
    return "the builtin transports (every interface, multicast discovery)";
  }
  for (const auto& transport : qos.transport().user_transports) {
    if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(
            transport)) {
      continue;
    }
    const auto socket =
        std::dynamic_pointer_cast<eprosima::fastdds::rtps::SocketTransportDescriptor>(transport);
    if (!socket) return "a transport that is neither UDP, TCP nor shared memory";
    if (socket->interfaceWhiteList.empty()) {
      return "a UDP or TCP transport without an interface whitelist (every interface)";
    }
    for (const std::string& address : socket->interfaceWhiteList) {
      if (!loopbackInterface(address)) {
        return "a UDP or TCP transport whitelisted to " + address;
      }
    }
  }
  const auto& builtin = qos.wire_protocol().builtin;
  for (const std::string& found :
       {firstBeyondLoopback(builtin.metatrafficUnicastLocatorList, "metatraffic locator"),
        firstBeyondLoopback(builtin.metatrafficMulticastLocatorList, "metatraffic locator"),
        firstBeyondLoopback(builtin.initialPeersList, "initial peer"),
        firstBeyondLoopback(qos.wire_protocol().default_unicast_locator_list, "locator"),
        firstBeyondLoopback(qos.wire_protocol().default_multicast_locator_list, "locator")}) {
    if (!found.empty()) return found;
  }
  for (const auto& server : builtin.discovery_config.m_DiscoveryServers) {
    const std::string found =
        firstBeyondLoopback(server.metatrafficUnicastLocatorList, "discovery server");
    if (!found.empty()) return found;
  }
  return "";
}

namespace {

// Empty when `qos` stays on loopback or has a keystore; else where it reaches, and throws
// std::invalid_argument unless options.insecure.
std::string offLoopbackWithoutSecurity(const ParticipantOptions& options,
                                       const DomainParticipantQos& qos) {
  if (!options.keystore.empty()) return "";
  const std::string beyond = reachBeyondLoopback(qos);
  if (beyond.empty()) return "";
  const std::string where = "the Fast DDS profile " + options.profiles_file +
                            " reaches beyond loopback (" + beyond + ")";
  if (!options.insecure) {
    throw std::invalid_argument(
        "participant '" + options.name + "': " + where +
        " and no keystore was given, so anyone on that network could write this fleet's plans, "
        "commands and measurements; give --keystore DIR (dnmpc-keys init, or a host's own "
        "directory from dnmpc-keys export), or --insecure to run without DDS Security anyway");
  }
  return where;
}

}  // namespace

void checkSecurityOffLoopback(const ParticipantOptions& options) {
  if (options.keystore.empty()) {
    offLoopbackWithoutSecurity(options, options.profiles_file.empty()
                                            ? loopbackParticipantQos(options.name)
                                            : qosFromProfilesFile(options.profiles_file,
                                                                  options.name));
  }
}

std::string vehiclePartition(const std::string& partition, int vehicle_id) {
  return (partition.empty() ? std::string() : partition + "/") + "vehicle_" +
         std::to_string(vehicle_id);
}

ParticipantOptions participantOptionsFromEnvironment(int domain_id, const std::string& name) {
  ParticipantOptions options;
  options.domain_id = domain_id;
  options.name = name;
  if (const char* profiles_file = std::getenv(kDdsProfilesFileVariable)) {
    options.profiles_file = profiles_file;
  }
  return options;
}

DomainParticipantQos loopbackParticipantQos(const std::string& name) {
  DomainParticipantQos qos;
  qos.name(name);

  // UDPv4 alone, on the loopback interface alone. No shared memory next to it: with both,
  // every sample went over both (FASTDDS-NOTES).
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {"127.0.0.1"};
  udp->maxInitialPeersRange = kDdsMaxParticipantsPerHost;
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.clear();
  qos.transport().user_transports.push_back(udp);

  // Explicit unicast locators: with the lists left empty Fast DDS would add the multicast
  // discovery locator 239.255.0.1. Initial peers replace multicast discovery.
  auto& builtin = qos.wire_protocol().builtin;
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(loopbackLocator());
  builtin.initialPeersList.clear();
  builtin.initialPeersList.push_back(loopbackLocator());
  qos.wire_protocol().default_multicast_locator_list.clear();
  qos.wire_protocol().default_unicast_locator_list.clear();
  qos.wire_protocol().default_unicast_locator_list.push_back(loopbackLocator());

  auto& discovery = builtin.discovery_config;
  discovery.initial_announcements.count = kDdsInitialAnnouncementCount;
  discovery.initial_announcements.period = toDuration(kDdsInitialAnnouncementPeriod);
  discovery.leaseDuration_announcementperiod = toDuration(kDdsAnnouncementPeriod);
  discovery.leaseDuration = toDuration(kDdsLeaseDuration);
  return qos;
}

// Records what remote participants announce. Runs on Fast DDS threads: it only copies data
// under a mutex and never creates or deletes entities.
class DdsParticipant::DiscoveryListener : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  explicit DiscoveryListener(std::string own_name) : own_name_(std::move(own_name)) {}

  void on_participant_discovery(
      eprosima::fastdds::dds::DomainParticipant* participant,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    if (participant != nullptr && info.info.m_guid.guidPrefix == participant->guid().guidPrefix) {
      return;  // ourselves
    }
    std::ostringstream guid_prefix;
    guid_prefix << info.info.m_guid.guidPrefix;
    std::lock_guard<std::mutex> lock(mutex_);
    auto known = std::find_if(participants_.begin(), participants_.end(),
                              [&](const DiscoveredParticipant& participant) {
                                return participant.guid_prefix == guid_prefix.str();
                              });
    if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
      if (known != participants_.end()) participants_.erase(known);
    } else {
      DiscoveredParticipant record;
      record.name = info.info.m_participantName.to_string();
      if (record.name == own_name_) namesake_seen_ = true;
      record.guid_prefix = guid_prefix.str();
      record.metatraffic_unicast_locators = toVector(info.info.metatraffic_locators.unicast);
      record.metatraffic_multicast_locators = toVector(info.info.metatraffic_locators.multicast);
      record.default_unicast_locators = toVector(info.info.default_locators.unicast);
      record.default_multicast_locators = toVector(info.info.default_locators.multicast);
      if (known != participants_.end()) {
        *known = std::move(record);
      } else {
        participants_.push_back(std::move(record));
      }
    }
    changed_.notify_all();
  }

  std::vector<DiscoveredParticipant> participants() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return participants_;
  }

  bool namesakeSeen() const { return namesake_seen_; }

  std::vector<std::string> waitFor(const std::vector<std::string>& names,
                                   std::chrono::nanoseconds timeout) const {
    std::vector<std::string> missing;
    auto find_missing = [&] {
      missing.clear();
      for (const std::string& name : names) {
        const bool found = std::any_of(
            participants_.begin(), participants_.end(),
            [&](const DiscoveredParticipant& participant) { return participant.name == name; });
        if (!found) missing.push_back(name);
      }
      return missing.empty();
    };
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, timeout, find_missing);
    find_missing();
    return missing;
  }

 private:
  const std::string own_name_;
  std::atomic<bool> namesake_seen_{false};
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::vector<DiscoveredParticipant> participants_;
};

DdsParticipant::DdsParticipant(const ParticipantOptions& options)
    : options_(options), listener_(std::make_unique<DiscoveryListener>(options.name)) {
  if (options.domain_id < 0 || options.domain_id > kDdsMaxDomainId) {
    throw std::invalid_argument("DDS domain id " + std::to_string(options.domain_id) +
                                " is out of range; expected 0.." + std::to_string(kDdsMaxDomainId));
  }
  DomainParticipantQos qos = options.profiles_file.empty()
                                 ? loopbackParticipantQos(options.name)
                                 : qosFromProfilesFile(options.profiles_file, options.name);
  if (!options.keystore.empty()) {
    // Throws std::invalid_argument naming a missing or malformed file.
    applySecurity(keystoreFiles(options.keystore, options.identity), &qos);
  } else if (const std::string where = offLoopbackWithoutSecurity(options, qos); !where.empty()) {
    std::fprintf(stderr,
                 "WARNING: participant '%s' runs WITHOUT DDS Security (--insecure): %s, and anyone "
                 "on that network can read and write this fleet's topics\n",
                 options.name.c_str(), where.c_str());
  }

  // The IDL's TypeObjects go into Fast DDS's process-wide TypeObjectFactory before any
  // participant (and so any discovery thread) exists. A remote endpoint that announces a
  // complete TypeObject (stock generated code does) makes the discovery thread build a dynamic
  // type from the factory; while this thread was still registering ours (lazily, at the first
  // topic), that raced and crashed the agent in DynamicType::get_all_members (measured: 1 in 7
  // starts of stress_starts.sh with an outsider joining; the backtrace is in the closing note
  // of issue 11).
  static std::once_flag registered;
  std::call_once(registered, [] { registerdnmpcTypes(); });

  // Only discovery callbacks go to the participant listener; endpoint statuses go to the
  // endpoints' own listeners.
  participant_ = DomainParticipantFactory::get_instance()->create_participant(
      static_cast<eprosima::fastdds::dds::DomainId_t>(options.domain_id), qos, listener_.get(),
      eprosima::fastdds::dds::StatusMask::none());
  if (participant_ == nullptr) {
    throw DdsError("Fast DDS refused to create participant '" + options.name + "' on domain " +
                   std::to_string(options.domain_id) +
                   (options.profiles_file.empty()
                        ? std::string(" (loopback QoS)")
                        : " (profile file " + options.profiles_file + ")") +
                   (options.keystore.empty()
                        ? std::string()
                        : " with identity '" + options.identity + "' of keystore " +
                              options.keystore +
                              " (a certificate or permissions signed by another CA, expired, or "
                              "permissions for another subject?)") +
                   "; see the Fast DDS log above");
  }

  // The plan readers' filter (sender_filter.h), cheaper than DDS-SQL.
  if (participant_->register_content_filter_factory(kSenderFilterClass, &senderFilterFactory()) !=
      ReturnCode::RETCODE_OK) {
    DomainParticipantFactory::get_instance()->delete_participant(participant_);
    throw DdsError("Fast DDS refused to register the content filter class " +
                   std::string(kSenderFilterClass) + " on participant '" + options.name + "'");
  }

  eprosima::fastdds::dds::PublisherQos publisher_qos =
      eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT;
  eprosima::fastdds::dds::SubscriberQos subscriber_qos =
      eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT;
  if (!options.partition.empty()) {
    publisher_qos.partition().push_back(options.partition.c_str());
    subscriber_qos.partition().push_back(options.partition.c_str());
  }
  publisher_ = participant_->create_publisher(publisher_qos);
  subscriber_ = participant_->create_subscriber(subscriber_qos);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    DomainParticipantFactory::get_instance()->delete_participant(participant_);
    throw DdsError("Fast DDS refused to create the publisher or subscriber of participant '" +
                   options.name + "' (partition '" + options.partition + "')");
  }
}

DdsParticipant::~DdsParticipant() {
  assert(endpoint_count_ == 0 && "destroy DdsWriter/DdsReader before their DdsParticipant");
  // delete_participant refuses while entities remain (PRECONDITION_NOT_MET).
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

eprosima::fastdds::dds::Publisher* DdsParticipant::publisherIn(
    const std::vector<std::string>& partitions) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  return entityInPartitions(
      &partition_publishers_, partitions, eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT,
      [&](const auto& qos) { return participant_->create_publisher(qos); },
      "publisher of participant '" + options_.name + "'");
}

eprosima::fastdds::dds::Subscriber* DdsParticipant::subscriberIn(
    const std::vector<std::string>& partitions) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  return entityInPartitions(
      &partition_subscribers_, partitions, eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT,
      [&](const auto& qos) { return participant_->create_subscriber(qos); },
      "subscriber of participant '" + options_.name + "'");
}

eprosima::fastdds::dds::Topic* DdsParticipant::topic(
    const std::string& topic_name, const eprosima::fastdds::dds::TypeSupport& type) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty()) {
    if (type.register_type(participant_) != ReturnCode::RETCODE_OK) {
      throw DdsError("Fast DDS refused to register type '" + type_name + "' on participant '" +
                     options_.name + "'");
    }
  }
  if (auto* existing = participant_->lookup_topicdescription(topic_name)) {
    auto* existing_topic = dynamic_cast<eprosima::fastdds::dds::Topic*>(existing);
    if (existing_topic == nullptr || existing->get_type_name() != type_name) {
      throw DdsError("topic name '" + topic_name + "' is already used for type '" +
                     existing->get_type_name() + "', expected '" + type_name + "'");
    }
    return existing_topic;
  }
  eprosima::fastdds::dds::Topic* created =
      participant_->create_topic(topic_name, type_name, eprosima::fastdds::dds::TOPIC_QOS_DEFAULT);
  if (created == nullptr) {
    throw DdsError("Fast DDS refused to create topic '" + topic_name + "' of type '" + type_name +
                   "'");
  }
  return created;
}

eprosima::fastdds::dds::ContentFilteredTopic* DdsParticipant::createContentFilteredTopic(
    const std::string& name, eprosima::fastdds::dds::Topic* topic, const std::string& expression,
    const std::vector<std::string>& parameters, const std::string& filter_class) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  eprosima::fastdds::dds::ContentFilteredTopic* filtered =
      filter_class.empty()
          ? participant_->create_contentfilteredtopic(name, topic, expression, parameters)
          : participant_->create_contentfilteredtopic(name, topic, expression, parameters,
                                                      filter_class.c_str());
  if (filtered == nullptr) {
    std::string joined;
    for (const std::string& parameter : parameters)
      joined += (joined.empty() ? "" : ", ") + parameter;
    throw DdsError("Fast DDS refused content-filtered topic '" + name + "' with " +
                   (filter_class.empty() ? std::string("DDS-SQL") : "filter class " + filter_class) +
                   " expression '" +
                   expression + "' and parameters [" + joined +
                   "] (name taken, bad DDS-SQL, or no TypeObject registered for the type)");
  }
  return filtered;
}

void DdsParticipant::deleteContentFilteredTopic(
    eprosima::fastdds::dds::ContentFilteredTopic* filtered_topic) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  participant_->delete_contentfilteredtopic(filtered_topic);
}

std::vector<DiscoveredParticipant> DdsParticipant::discoveredParticipants() const {
  return listener_->participants();
}

bool DdsParticipant::namesakeDiscovered() const { return listener_->namesakeSeen(); }

std::vector<std::string> DdsParticipant::waitForParticipants(
    const std::vector<std::string>& names, std::chrono::nanoseconds timeout) const {
  return listener_->waitFor(names, timeout);
}

void DdsParticipant::addEndpoint() {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  ++endpoint_count_;
}

void DdsParticipant::removeEndpoint() {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  --endpoint_count_;
}

}  // namespace dnmpc
