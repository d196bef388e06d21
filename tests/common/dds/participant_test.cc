// Network safety of the participant: only loopback (or shared-memory) locators are announced,
// none multicast, with the programmatic QoS and with scenarios/fastdds_loopback.xml; every UDP
// socket is bound to 127.0.0.1; nothing is left in /dev/shm.
#include "common/dds/participant.h"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "common/dds/dds_error.h"
#include "common/dds/endpoints.h"
#include "tests/common/dds/dds_test_support.h"
#include "tests/common/dds/process_inspection.h"

namespace dnmpc {
namespace {

using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using testing::kDiscoveryTimeout;
using testing::testParticipantOptions;

void expectLoopbackUnicast(const std::vector<Locator_t>& locators, const std::string& what) {
  EXPECT_FALSE(locators.empty()) << what;
  for (const Locator_t& locator : locators) {
    if (locator.kind == LOCATOR_KIND_SHM) continue;  // same host by construction
    EXPECT_EQ(locator.kind, LOCATOR_KIND_UDPv4) << what << ": " << locator;
    EXPECT_FALSE(IPLocator::isMulticast(locator)) << what << ": " << locator;
    EXPECT_EQ(IPLocator::toIPv4string(locator).rfind("127.", 0), 0u) << what << ": " << locator;
  }
}

// What `observer` learnt in discovery about `announcer`.
DiscoveredParticipant discoveredBy(const DdsParticipant& observer,
                                   const DdsParticipant& announcer) {
  EXPECT_TRUE(observer.waitForParticipants({announcer.options().name}, kDiscoveryTimeout).empty())
      << observer.options().name << " never discovered " << announcer.options().name;
  for (const DiscoveredParticipant& participant : observer.discoveredParticipants()) {
    if (participant.name == announcer.options().name) return participant;
  }
  return {};
}

void expectOnlyLoopbackAnnounced(const DiscoveredParticipant& announced) {
  ASSERT_FALSE(announced.name.empty());
  expectLoopbackUnicast(announced.metatraffic_unicast_locators, "metatraffic unicast");
  expectLoopbackUnicast(announced.default_unicast_locators, "default unicast");
  EXPECT_TRUE(announced.metatraffic_multicast_locators.empty());
  EXPECT_TRUE(announced.default_multicast_locators.empty());
}

void expectAllUdpSocketsOnLoopback() {
  const std::vector<testing::UdpSocket> sockets = testing::ownUdpSockets();
  EXPECT_FALSE(sockets.empty()) << "found no UDP socket of this process to check";
  for (const testing::UdpSocket& socket : sockets) {
    EXPECT_FALSE(socket.ipv6) << "IPv6 socket " << socket.local_address;
    EXPECT_EQ(socket.local_address, "127.0.0.1") << "UDP socket on port " << socket.local_port;
  }
}

TEST(LoopbackParticipantQos, UsesOnlyAUdpTransportWhitelistedToLoopback) {
  const auto qos = loopbackParticipantQos("probe");
  const auto udp = testing::onlyUdpTransport(qos);
  ASSERT_NE(udp, nullptr);
  EXPECT_EQ(udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
  EXPECT_GE(udp->maxInitialPeersRange, 64u);
  const auto& builtin = qos.wire_protocol().builtin;
  EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty());
  EXPECT_TRUE(qos.wire_protocol().default_multicast_locator_list.empty());
  EXPECT_EQ(builtin.discovery_config.initial_announcements.count, 30u);
}

TEST(DdsParticipant, ProgrammaticQosAnnouncesOnlyLoopbackLocators) {
  DdsParticipant first(testParticipantOptions("first"));
  DdsParticipant second(testParticipantOptions("second"));
  expectOnlyLoopbackAnnounced(discoveredBy(second, first));
  expectOnlyLoopbackAnnounced(discoveredBy(first, second));
  expectAllUdpSocketsOnLoopback();
}

TEST(DdsParticipant, XmlProfileLoadsAndAnnouncesOnlyLoopbackLocators) {
  ParticipantOptions first_options = testParticipantOptions("xml_first");
  first_options.profiles_file = testing::sourcePath("scenarios/fastdds_loopback.xml");
  ParticipantOptions second_options = testParticipantOptions("xml_second");
  second_options.profiles_file = first_options.profiles_file;
  DdsParticipant first(first_options);
  DdsParticipant second(second_options);

  // The profile is the programmatic set-up in XML form.
  eprosima::fastdds::dds::DomainParticipantQos loaded;
  first.get()->get_qos(loaded);
  const auto expected = loopbackParticipantQos(first_options.name);
  const auto udp = testing::onlyUdpTransport(loaded);
  ASSERT_NE(udp, nullptr);
  EXPECT_EQ(udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
  EXPECT_EQ(udp->maxInitialPeersRange, kDdsMaxParticipantsPerHost);
  EXPECT_TRUE(loaded.wire_protocol().builtin.discovery_config ==
              expected.wire_protocol().builtin.discovery_config);
  EXPECT_EQ(std::string(loaded.name().c_str()), first_options.name);

  expectOnlyLoopbackAnnounced(discoveredBy(second, first));
  expectOnlyLoopbackAnnounced(discoveredBy(first, second));
  expectAllUdpSocketsOnLoopback();
}

TEST(DdsParticipant, ProgrammaticAndXmlParticipantsMeet) {
  ParticipantOptions xml_options = testParticipantOptions("xml_peer");
  xml_options.profiles_file = testing::sourcePath("scenarios/fastdds_loopback.xml");
  DdsParticipant programmatic(testParticipantOptions("code_peer"));
  DdsParticipant xml(xml_options);
  EXPECT_TRUE(programmatic.waitForParticipants({xml_options.name}, kDiscoveryTimeout).empty());
  EXPECT_TRUE(xml.waitForParticipants({programmatic.options().name}, kDiscoveryTimeout).empty());
}

TEST(DdsParticipant, ProfilesFileComesFromTheEnvironmentVariable) {
  const std::string path = testing::sourcePath("scenarios/fastdds_loopback.xml");
  ::setenv(kDdsProfilesFileVariable, path.c_str(), 1);
  const ParticipantOptions with_variable = participantOptionsFromEnvironment(7, "agent_1");
  ::unsetenv(kDdsProfilesFileVariable);
  const ParticipantOptions without_variable = participantOptionsFromEnvironment(7, "agent_1");
  EXPECT_EQ(with_variable.profiles_file, path);
  EXPECT_EQ(with_variable.domain_id, 7);
  EXPECT_EQ(with_variable.name, "agent_1");
  EXPECT_TRUE(without_variable.profiles_file.empty());
}

TEST(DdsParticipant, WaitForParticipantsNamesTheMissingOnes) {
  DdsParticipant first(testParticipantOptions("present"));
  DdsParticipant second(testParticipantOptions("observer"));
  const std::string absent = "absent_" + testing::testPartition();
  const std::vector<std::string> missing =
      second.waitForParticipants({first.options().name, absent}, std::chrono::milliseconds(1500));
  EXPECT_EQ(missing, std::vector<std::string>{absent});
}

// A namesake is any remote participant with the own name, whenever it is discovered; a
// participant with another name is none, and the flag stays once the namesake has left.
TEST(DdsParticipant, ANamesakeIsSeenWhenDiscoveredAndRemembered) {
  DdsParticipant own(testParticipantOptions("namesake"));
  DdsParticipant other(testParticipantOptions("someone_else"));
  ASSERT_TRUE(own.waitForParticipants({other.options().name}, std::chrono::seconds(10)).empty());
  EXPECT_FALSE(own.namesakeDiscovered());
  EXPECT_FALSE(other.namesakeDiscovered());
  {
    DdsParticipant twin(testParticipantOptions("namesake"));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!own.namesakeDiscovered() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    EXPECT_TRUE(own.namesakeDiscovered());
    EXPECT_FALSE(other.namesakeDiscovered());
  }
  EXPECT_TRUE(own.namesakeDiscovered());
}

std::string writeTemporaryFile(const std::string& name, const std::string& content) {
  const std::string path = ::testing::TempDir() + name + "_" + testing::testPartition() + ".xml";
  std::ofstream(path) << content;
  return path;
}

TEST(DdsParticipant, RejectsBadOptionsWithAClearMessage) {
  ParticipantOptions options = testParticipantOptions("bad");
  options.domain_id = kDdsMaxDomainId + 1;
  EXPECT_THROW(DdsParticipant{options}, std::invalid_argument);
  options.domain_id = -1;
  EXPECT_THROW(DdsParticipant{options}, std::invalid_argument);

  options = testParticipantOptions("bad");
  options.profiles_file = "/nonexistent/fastdds.xml";
  try {
    DdsParticipant participant(options);
    FAIL() << "a missing profiles file was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/fastdds.xml"), std::string::npos);
  }

  options.profiles_file = writeTemporaryFile("malformed", "<dds><profiles><participant");
  EXPECT_THROW(DdsParticipant{options}, std::invalid_argument);
  std::remove(options.profiles_file.c_str());
}

Locator_t udpLocator(int a, int b, int c, int d) {
  Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(locator, static_cast<eprosima::fastrtps::rtps::octet>(a),
                     static_cast<eprosima::fastrtps::rtps::octet>(b),
                     static_cast<eprosima::fastrtps::rtps::octet>(c),
                     static_cast<eprosima::fastrtps::rtps::octet>(d));
  return locator;
}

// What reaches beyond loopback is named; the loopback QoS and a shared-memory-only one do not.
TEST(ReachBeyondLoopback, NamesWhatLeavesTheHostAndNothingOnLoopback) {
  EXPECT_EQ(reachBeyondLoopback(loopbackParticipantQos("q")), "");
  auto qos = loopbackParticipantQos("q");
  qos.transport().use_builtin_transports = true;
  EXPECT_NE(reachBeyondLoopback(qos).find("builtin transports"), std::string::npos);

  qos = loopbackParticipantQos("q");
  qos.transport().user_transports.clear();
  qos.transport().user_transports.push_back(
      std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  EXPECT_EQ(reachBeyondLoopback(qos), "");

  qos = loopbackParticipantQos("q");
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {"10.0.0.2"};
  qos.transport().user_transports = {udp};
  EXPECT_EQ(reachBeyondLoopback(qos), "a UDP or TCP transport whitelisted to 10.0.0.2");
  udp->interfaceWhiteList.clear();
  EXPECT_NE(reachBeyondLoopback(qos).find("without an interface whitelist"), std::string::npos);

  qos = loopbackParticipantQos("q");
  qos.wire_protocol().builtin.initialPeersList.push_back(udpLocator(10, 0, 0, 3));
  EXPECT_EQ(reachBeyondLoopback(qos), "initial peer 10.0.0.3");
  qos = loopbackParticipantQos("q");
  qos.wire_protocol().builtin.metatrafficMulticastLocatorList.push_back(udpLocator(239, 255, 0, 1));
  EXPECT_EQ(reachBeyondLoopback(qos), "metatraffic locator 239.255.0.1");
  qos = loopbackParticipantQos("q");
  qos.wire_protocol().default_unicast_locator_list.push_back(udpLocator(127, 0, 0, 2));
  EXPECT_EQ(reachBeyondLoopback(qos), "");  // all of 127/8 is loopback
  eprosima::fastrtps::rtps::RemoteServerAttributes server;
  server.metatrafficUnicastLocatorList.push_back(udpLocator(192, 168, 1, 1));
  qos.wire_protocol().builtin.discovery_config.m_DiscoveryServers.push_back(server);
  EXPECT_EQ(reachBeyondLoopback(qos), "discovery server 192.168.1.1");
}

// Secure by default: a profile beyond loopback without a keystore is refused before any
// participant exists, naming the profile, what reaches beyond, --keystore and --insecure.
TEST(DdsParticipant, RefusesAProfileBeyondLoopbackWithoutAKeystore) {
  ParticipantOptions options = testParticipantOptions("lan");
  options.profiles_file = writeTemporaryFile(
      "lan",
      "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
      "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles>"
      "<transport_descriptors><transport_descriptor><transport_id>lan</transport_id>"
      "<type>UDPv4</type><interfaceWhiteList><address>10.0.0.2</address></interfaceWhiteList>"
      "</transport_descriptor></transport_descriptors>"
      "<participant profile_name=\"lan\" is_default_profile=\"true\"><rtps>"
      "<userTransports><transport_id>lan</transport_id></userTransports>"
      "<useBuiltinTransports>false</useBuiltinTransports></rtps></participant>"
      "</profiles></dds>\n");
  try {
    DdsParticipant participant(options);
    FAIL() << "a profile beyond loopback without a keystore was accepted";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(options.profiles_file + " reaches beyond loopback (a UDP or TCP "
                                                   "transport whitelisted to 10.0.0.2)"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("--keystore DIR"), std::string::npos) << message;
    EXPECT_NE(message.find("--insecure"), std::string::npos) << message;
  }
  std::remove(options.profiles_file.c_str());
}

TEST(DdsParticipant, RefusesAProfilesFileWithoutDefaultParticipantProfile) {
  // Falling back to Fast DDS's built-in set-up would multicast on every interface.
  ParticipantOptions options = testParticipantOptions("no_default");
  options.profiles_file = writeTemporaryFile(
      "no_default",
      "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
      "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles>"
      "<participant profile_name=\"named_only\"><rtps><name>x</name></rtps></participant>"
      "</profiles></dds>\n");
  try {
    DdsParticipant participant(options);
    FAIL() << "a profiles file without default participant profile was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("is_default_profile"), std::string::npos);
  }
  std::remove(options.profiles_file.c_str());
}

TEST(DdsParticipant, UsesNoSharedMemoryAndLeavesNothingInDevShm) {
  const std::set<std::string> before = testing::sharedMemoryEntries();
  {
    DdsParticipant sender(testParticipantOptions("shm_sender"));
    DdsParticipant receiver(testParticipantOptions("shm_receiver"));
    DdsWriter<StepDone> writer(sender);
    DdsReader<StepDone> reader(receiver);
    ASSERT_EQ(writer.waitForMatchedReaders(1, kDiscoveryTimeout), 1);
    ASSERT_TRUE(writer.write(StepDone{3, 1}));
    ASSERT_TRUE(reader.waitForMessages(kDiscoveryTimeout));
    // Data sharing and the SHM transport would map segments from /dev/shm.
    EXPECT_TRUE(testing::sharedMemoryInUse("self").empty());
  }
  // Entries that appeared meanwhile and nobody uses were left by this process; entries other
  // running processes map are theirs.
  const std::set<std::string> after = testing::sharedMemoryEntries();
  const std::set<std::string> in_use = testing::sharedMemoryInUseByAnyProcess();
  std::vector<std::string> leaked;
  for (const std::string& name : after) {
    if (before.count(name) == 0 && in_use.count(name) == 0) leaked.push_back(name);
  }
  EXPECT_TRUE(leaked.empty()) << "left in /dev/shm: " << leaked.front();
}

}  // namespace
}  // namespace dnmpc
