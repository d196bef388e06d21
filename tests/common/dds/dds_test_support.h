// Helpers shared by the DDS tests: a domain id and partition per test process (so parallel
// ctest runs never see each other), and loopback-only participant options.
#pragma once

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>

#include "common/dds/participant.h"

namespace dnmpc::testing {

inline std::mt19937_64& testRandom() {
  static std::mt19937_64 generator(std::random_device{}());
  return generator;
}

// DNMPC_TEST_DDS_DOMAIN if set, else random in 1..100 (never 0; ports stay below the
// ephemeral range 32768+).
inline int testDomainId() {
  static const int domain_id = [] {
    if (const char* value = std::getenv("DNMPC_TEST_DDS_DOMAIN")) return std::atoi(value);
    return static_cast<int>(std::uniform_int_distribution<int>(1, 100)(testRandom()));
  }();
  return domain_id;
}

// Random per process: endpoints of two test processes never match even in the same domain.
inline const std::string& testPartition() {
  static const std::string partition =
      "dnmpc_test_" + std::to_string(std::uniform_int_distribution<std::uint64_t>()(testRandom()));
  return partition;
}

// Programmatic loopback QoS (no profiles file), test domain and partition.
inline ParticipantOptions testParticipantOptions(const std::string& name) {
  ParticipantOptions options;
  options.domain_id = testDomainId();
  options.name = name + "_" + testPartition();
  options.partition = testPartition();
  return options;
}

inline std::string sourcePath(const std::string& relative_path) {
  const char* source_dir = std::getenv("DNMPC_SOURCE_DIR");
  return std::string(source_dir != nullptr ? source_dir : DNMPC_SOURCE_DIR_FALLBACK) + "/" +
         relative_path;
}

inline constexpr std::chrono::seconds kDiscoveryTimeout{5};

// The participant's only transport, which must be UDPv4 with the builtin transports off; null,
// and a test failure, otherwise.
inline std::shared_ptr<eprosima::fastdds::rtps::UDPv4TransportDescriptor> onlyUdpTransport(
    const eprosima::fastdds::dds::DomainParticipantQos& qos) {
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  EXPECT_EQ(qos.transport().user_transports.size(), 1u);
  if (qos.transport().user_transports.size() != 1) return nullptr;
  auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(
      qos.transport().user_transports.front());
  EXPECT_NE(udp, nullptr) << "the transport is not UDPv4";
  return udp;
}

// Within its scope, participants of this process talk through their transports as between
// processes: Fast DDS's intra-process delivery (its default) hands samples over directly,
// bypassing the readers' payload pools and the writers' content filters.
class IntraprocessDeliveryOff {
 public:
  IntraprocessDeliveryOff()
      : before_(eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings()) {
    eprosima::fastrtps::LibrarySettingsAttributes off = before_;
    off.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(off);
  }
  ~IntraprocessDeliveryOff() {
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(before_);
  }
  IntraprocessDeliveryOff(const IntraprocessDeliveryOff&) = delete;
  IntraprocessDeliveryOff& operator=(const IntraprocessDeliveryOff&) = delete;

 private:
  eprosima::fastrtps::LibrarySettingsAttributes before_;
};

}  // namespace dnmpc::testing
