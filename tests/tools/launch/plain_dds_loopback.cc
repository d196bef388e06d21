#include "tests/tools/launch/plain_dds_loopback.h"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <memory>

namespace dnmpc::testing {
namespace {

eprosima::fastrtps::rtps::Locator_t loopback() {
  eprosima::fastrtps::rtps::Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, 127, 0, 0, 1);
  return locator;
}

}  // namespace

eprosima::fastdds::dds::DomainParticipantQos plainLoopbackQos(const std::string& name) {
  eprosima::fastdds::dds::DomainParticipantQos qos;
  qos.name(name);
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
  return qos;
}

}  // namespace dnmpc::testing
