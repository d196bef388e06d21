// A DDS domain participant that keeps every byte on this machine unless the user says
// otherwise (DESIGN.md "Network safety"), as an RAII wrapper (STYLE.md 8).
//
// By default the participant QoS is built in code: UDPv4 only, whitelisted to 127.0.0.1, with
// unicast metatraffic/user locators and unicast initial peers at 127.0.0.1, so nothing is
// multicast and nothing is sent on another interface. With a profiles file (the ecosystem
// habit: FASTRTPS_DEFAULT_PROFILES_FILE, see participantOptionsFromEnvironment) the file's
// default participant profile is used instead, e.g. a LAN set-up copied from
// scenarios/fastdds_loopback.xml.
#pragma once

#include <fastdds/rtps/common/Locator.h>

#include <chrono>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace dnmpc {

// Highest DDS domain id whose well-known UDP ports fit in 16 bits (7400 + 250 d + ...).
inline constexpr int kDdsMaxDomainId = 232;
// Participants per host that meet over loopback: Fast DDS sends its announcements to this
// many well-known ports (participant ids); the default of 4 leaves agents 5+ unmatched.
inline constexpr std::uint32_t kDdsMaxParticipantsPerHost = 64;
// Discovery tuning: 30 initial announcements 100 ms apart, then one every 0.5 s, so that a
// participant joining late is matched in well under a second (default period: 3 s).
inline constexpr std::uint32_t kDdsInitialAnnouncementCount = 30;
inline constexpr std::chrono::milliseconds kDdsInitialAnnouncementPeriod{100};
inline constexpr std::chrono::milliseconds kDdsAnnouncementPeriod{500};
// A participant unheard of for this long is removed (10 missed announcements).
inline constexpr std::chrono::seconds kDdsLeaseDuration{5};

// Environment variable naming an XML profiles file (Fast DDS's own convention).
inline constexpr const char* kDdsProfilesFileVariable = "FASTRTPS_DEFAULT_PROFILES_FILE";

struct ParticipantOptions {
  int domain_id = 0;           // DDS domain, 0..kDdsMaxDomainId
  std::string name = "dnmpc";  // participant name the others see in discovery
  // Empty: the loopback-only QoS built in code. Otherwise an XML profiles file whose default
  // participant profile (is_default_profile="true") sets the transports and discovery.
  std::string profiles_file;
  // Publisher/subscriber partition; endpoints in different partitions never match, which
  // keeps two runs on one machine and domain apart. Empty: the default partition.
  std::string partition;
  // DDS Security (common/dds/security.h): empty keystore, none. Otherwise the participant
  // authenticates as `identity` of that keystore, may do what its permissions allow, and
  // meets only participants certified by the same identity CA.
  std::string keystore;
  std::string identity;
  // A QoS that reaches beyond loopback (reachBeyondLoopback) without a keystore is refused,
  // unless this is set (--insecure): then the participant warns on stderr as it starts.
  bool insecure = false;
};

// The partition vehicle `vehicle_id`'s measurements and commands travel in, under the run's
// partition P ("P/vehicle_3"; "vehicle_3" in the default partition): its agent and its driver
// meet there and nobody else's, so a keystore's permissions can give driver_3 exactly vehicle
// 3's topics (tools/keys/keystore.h). vehiclePartition("*", 3) is the permissions' pattern.
std::string vehiclePartition(const std::string& partition, int vehicle_id);

// Options with profiles_file taken from FASTRTPS_DEFAULT_PROFILES_FILE when it is set.
ParticipantOptions participantOptionsFromEnvironment(int domain_id, const std::string& name);

// The loopback-only participant QoS (UDPv4 on 127.0.0.1, unicast discovery, tuned periods).
eprosima::fastdds::dds::DomainParticipantQos loopbackParticipantQos(const std::string& name);

// What of a participant QoS reaches beyond this host's loopback, e.g. "the builtin transports
// (every interface, multicast discovery)", "a UDP or TCP transport whitelisted to 10.0.0.2",
// "initial peer 10.0.0.3"; empty when everything stays on 127.0.0.0/8 (or ::1, or shared
// memory).
std::string reachBeyondLoopback(const eprosima::fastdds::dds::DomainParticipantQos& qos);

// What DdsParticipant's constructor checks first, for a program to refuse before it makes
// anything: throws std::invalid_argument when the participant of `options` would reach beyond
// loopback without a keystore and without `insecure` (secure by default off loopback).
void checkSecurityOffLoopback(const ParticipantOptions& options);

// What a remote participant announced about itself in discovery.
struct DiscoveredParticipant {
  std::string name;
  std::string guid_prefix;
  std::vector<eprosima::fastrtps::rtps::Locator_t> metatraffic_unicast_locators;
  std::vector<eprosima::fastrtps::rtps::Locator_t> metatraffic_multicast_locators;
  std::vector<eprosima::fastrtps::rtps::Locator_t> default_unicast_locators;
  std::vector<eprosima::fastrtps::rtps::Locator_t> default_multicast_locators;
};

// One DomainParticipant with one publisher and one subscriber. Every entity is checked on
// creation (DdsError on failure). Teardown: delete_contained_entities(), then
// delete_participant(), never from a listener callback. Writers and readers made on it
// (endpoints.h) must be destroyed before it.
class DdsParticipant {
 public:
  explicit DdsParticipant(const ParticipantOptions& options);
  ~DdsParticipant();
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  const ParticipantOptions& options() const { return options_; }

  // A publisher or subscriber in exactly these partitions (full names), created on first use
  // and owned by the participant: endpoints on it match only endpoints sharing a partition
  // (the plans' per-sender partitions, common/dds/dds_trajectory_bus.h).
  eprosima::fastdds::dds::Publisher* publisherIn(const std::vector<std::string>& partitions);
  eprosima::fastdds::dds::Subscriber* subscriberIn(const std::vector<std::string>& partitions);

  // The topic of that name, created (and its type registered) on first use.
  eprosima::fastdds::dds::Topic* topic(const std::string& topic_name,
                                       const eprosima::fastdds::dds::TypeSupport& type);

  // A content-filtered view of `topic`: DDS-SQL, or the registered filter class
  // `filter_class` (common/dds/sender_filter.h); throws DdsError when Fast DDS rejects the
  // expression or the name is taken. Delete it with deleteContentFilteredTopic.
  eprosima::fastdds::dds::ContentFilteredTopic* createContentFilteredTopic(
      const std::string& name, eprosima::fastdds::dds::Topic* topic, const std::string& expression,
      const std::vector<std::string>& parameters, const std::string& filter_class = "");
  void deleteContentFilteredTopic(eprosima::fastdds::dds::ContentFilteredTopic* filtered_topic);

  // Remote participants discovered and not (yet) removed, in discovery order.
  std::vector<DiscoveredParticipant> discoveredParticipants() const;
  // True once a remote participant with this one's name was discovered (even if it left
  // since). Lock-free and allocation-free: cheap enough to ask every control step.
  bool namesakeDiscovered() const;
  // Blocks until every named participant is discovered or the timeout passes; returns the
  // names still missing (empty: all there), so a daemon can say which agents it waits for.
  std::vector<std::string> waitForParticipants(const std::vector<std::string>& names,
                                               std::chrono::nanoseconds timeout) const;

  // Bookkeeping for endpoints.h: a participant outliving no endpoint is asserted.
  void addEndpoint();
  void removeEndpoint();

 private:
  class DiscoveryListener;

  ParticipantOptions options_;
  std::unique_ptr<DiscoveryListener> listener_;  // outlives participant_ (declared first)
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex topics_mutex_;
  std::map<std::vector<std::string>, eprosima::fastdds::dds::Publisher*> partition_publishers_;
  std::map<std::vector<std::string>, eprosima::fastdds::dds::Subscriber*> partition_subscribers_;
  int endpoint_count_ = 0;
};

}  // namespace dnmpc
