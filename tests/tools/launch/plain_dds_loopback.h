// The participant QoS of the test's plain-Fast-DDS participants (the intruder, the vehicle
// driver): written with the plain Fast DDS API, as an outsider would, and loopback-only (UDPv4
// whitelisted to 127.0.0.1, unicast locators and initial peers at 127.0.0.1, no multicast).
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <string>

namespace dnmpc::testing {

eprosima::fastdds::dds::DomainParticipantQos plainLoopbackQos(const std::string& name);

}  // namespace dnmpc::testing
