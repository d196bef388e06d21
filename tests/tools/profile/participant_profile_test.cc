// The profiles dnmpc-profile writes: bad options named, the XML loaded by Fast DDS as the
// participant's QoS (one UDPv4 transport on the address, unicast only), and participants
// using them meet on loopback, with simple discovery and through a discovery server.
#include "tools/profile/participant_profile.h"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "common/bus/daemon_messages.h"
#include "common/dds/endpoints.h"
#include "common/dds/participant.h"
#include "tests/common/dds/dds_test_support.h"

namespace dnmpc {
namespace {

using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

std::string invalidMessage(const ProfileOptions& options) {
  try {
    participantProfileXml(options);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

// A profile written to a file of this process; removed by the destructor.
class ProfileFile {
 public:
  ProfileFile(const std::string& name, const ProfileOptions& options)
      : path_(::testing::TempDir() + "/dnmpc_profile_" + std::to_string(::getpid()) + "_" + name +
              ".xml") {
    std::ofstream(path_) << participantProfileXml(options);
  }
  ~ProfileFile() { std::remove(path_.c_str()); }
  ProfileFile(const ProfileFile&) = delete;
  ProfileFile& operator=(const ProfileFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

ParticipantOptions withProfile(const std::string& name, const ProfileFile& file) {
  ParticipantOptions options = testing::testParticipantOptions(name);
  options.profiles_file = file.path();
  return options;
}

void expectOnlyLoopbackUnicast(const DiscoveredParticipant& announced) {
  ASSERT_FALSE(announced.name.empty());
  for (const auto* locators :
       {&announced.metatraffic_unicast_locators, &announced.default_unicast_locators}) {
    EXPECT_FALSE(locators->empty()) << announced.name;
    for (const Locator_t& locator : *locators) {
      EXPECT_EQ(locator.kind, LOCATOR_KIND_UDPv4) << locator;
      EXPECT_EQ(IPLocator::toIPv4string(locator), "127.0.0.1") << locator;
    }
  }
  EXPECT_TRUE(announced.metatraffic_multicast_locators.empty());
  EXPECT_TRUE(announced.default_multicast_locators.empty());
}

DiscoveredParticipant find(const DdsParticipant& observer, const std::string& name) {
  for (const DiscoveredParticipant& participant : observer.discoveredParticipants()) {
    if (participant.name == name) return participant;
  }
  return {};
}

TEST(ParticipantProfile, BadOptionsAreNamedWithTheValueAndWhatWasExpected) {
  ProfileOptions options;
  options.address = "10.0.0";
  EXPECT_NE(invalidMessage(options).find("address '10.0.0': expected an IPv4 address"),
            std::string::npos)
      << invalidMessage(options);
  options.address = "0.0.0.0";
  EXPECT_NE(invalidMessage(options).find("not the wildcard"), std::string::npos);
  options.address = "10.0.0.2";
  options.peers = {"239.255.0.1"};
  EXPECT_NE(invalidMessage(options).find("peer '239.255.0.1': expected a unicast address"),
            std::string::npos)
      << invalidMessage(options);
  options.peers = {"10.0.0.3", "host-b"};
  EXPECT_NE(invalidMessage(options).find("peer 'host-b'"), std::string::npos);
  options.peers.clear();
  options.participants_per_host = 0;
  EXPECT_NE(invalidMessage(options).find("participants per host 0"), std::string::npos);
  options.participants_per_host = 4;
  options.discovery = DiscoveryRole::kClient;
  options.server_address = "255.255.255.255";
  EXPECT_NE(invalidMessage(options).find("server address '255.255.255.255'"), std::string::npos);
  options.server_address = "10.0.0.1";
  options.server_port = 0;
  EXPECT_NE(invalidMessage(options).find("server port 0"), std::string::npos);
  EXPECT_THROW(discoveryRoleFromText("multicast"), std::invalid_argument);
  EXPECT_EQ(discoveryRoleFromText(discoveryRoleText(DiscoveryRole::kServer)),
            DiscoveryRole::kServer);
}

TEST(ParticipantProfile, ASimpleProfileIsLoadedAsOneUdpTransportOnTheAddressWithItsPeers) {
  ProfileOptions options;
  options.address = "127.0.0.1";
  options.peers = {"127.0.0.1"};
  options.participants_per_host = 8;
  const ProfileFile file("simple_qos", options);
  DdsParticipant participant(withProfile("profile_simple_qos", file));

  eprosima::fastdds::dds::DomainParticipantQos loaded;
  participant.get()->get_qos(loaded);
  const auto udp = testing::onlyUdpTransport(loaded);
  ASSERT_NE(udp, nullptr);
  EXPECT_EQ(udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
  EXPECT_EQ(udp->maxInitialPeersRange, 8u);
  const auto& builtin = loaded.wire_protocol().builtin;
  EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty());
  ASSERT_EQ(builtin.initialPeersList.size(), 1u);  // the own address is not listed twice
  EXPECT_EQ(IPLocator::toIPv4string(*builtin.initialPeersList.begin()), "127.0.0.1");
  // The discovery periods are the programmatic loopback set-up's.
  EXPECT_TRUE(builtin.discovery_config ==
              loopbackParticipantQos("x").wire_protocol().builtin.discovery_config);
}

TEST(ParticipantProfile, ParticipantsWithSimpleProfilesMeetAndAnnounceOnlyTheirAddress) {
  ProfileOptions options;
  const ProfileFile file("simple_meet", options);
  DdsParticipant first(withProfile("profile_simple_first", file));
  DdsParticipant second(withProfile("profile_simple_second", file));
  ASSERT_TRUE(
      first.waitForParticipants({second.options().name}, testing::kDiscoveryTimeout).empty());
  expectOnlyLoopbackUnicast(find(first, second.options().name));
}

// Two clients that know only the server find each other through it (Fast DDS's server tells a
// client of the participants it shares a topic with), and through it alone: a participant with
// simple discovery, which announces itself to every well-known port of 127.0.0.1, is matched by
// neither.
TEST(ParticipantProfile, ClientsOfADiscoveryServerMeetThroughTheServer) {
  ProfileOptions server_options;
  server_options.discovery = DiscoveryRole::kServer;
  server_options.server_port = freeLoopbackUdpPort();
  ProfileOptions client_options = server_options;
  client_options.discovery = DiscoveryRole::kClient;
  client_options.server_address = "127.0.0.1";
  const ProfileFile server_file("server", server_options);
  const ProfileFile client_file("client", client_options);
  EXPECT_NE(profileName(server_options), profileName(client_options));

  testing::IntraprocessDeliveryOff between_processes;
  DdsParticipant first(withProfile("profile_client_first", client_file));
  DdsParticipant server(withProfile("profile_server", server_file));
  DdsParticipant second(withProfile("profile_client_second", client_file));
  DdsParticipant simple(testing::testParticipantOptions("profile_simple_bystander"));
  DdsWriter<ClockTick> writer(first);
  DdsReader<ClockTick> reader(second);
  DdsReader<ClockTick> bystander(simple);
  ASSERT_EQ(writer.waitForMatchedReaders(1, std::chrono::seconds(10)), 1);
  ASSERT_EQ(reader.waitForMatchedWriters(1, std::chrono::seconds(10)), 1);
  expectOnlyLoopbackUnicast(find(first, second.options().name));
  const DiscoveredParticipant announced_server = find(first, server.options().name);
  ASSERT_EQ(announced_server.metatraffic_unicast_locators.size(), 1u);
  EXPECT_EQ(announced_server.metatraffic_unicast_locators.front().port, server_options.server_port);

  ClockTick tick;
  tick.step = 7;
  ASSERT_TRUE(writer.write(tick));
  std::vector<ClockTick> ticks;
  for (int attempt = 0; attempt < 100 && ticks.empty(); ++attempt) {
    reader.waitForMessages(std::chrono::milliseconds(50));
    reader.take(&ticks);
  }
  ASSERT_EQ(ticks.size(), 1u);
  EXPECT_EQ(ticks.front().step, 7u);
  // The bystander's announcements reach the clients' well-known ports; they ignore them.
  EXPECT_EQ(bystander.waitForMatchedWriters(1, std::chrono::seconds(2)), 0);
  EXPECT_TRUE(find(first, simple.options().name).name.empty());
}

}  // namespace
}  // namespace dnmpc
