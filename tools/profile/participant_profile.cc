#include "tools/profile/participant_profile.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "common/dds/participant.h"

namespace dnmpc {
namespace {

// An IPv4 address a participant may use: dotted quad, not the wildcard, not multicast or
// broadcast (those would send discovery to everyone on the link).
void requireUnicastIpv4(const std::string& option, const std::string& value) {
  in_addr parsed{};
  if (::inet_pton(AF_INET, value.c_str(), &parsed) != 1) {
    throw std::invalid_argument(option + " '" + value +
                                "': expected an IPv4 address in dotted form, e.g. 10.0.0.2");
  }
  const std::uint32_t host_order = ntohl(parsed.s_addr);
  if (host_order == 0) {
    throw std::invalid_argument(option + " '" + value +
                                "': expected one interface's address, not the wildcard 0.0.0.0");
  }
  if ((host_order >> 28) == 0xE || host_order == 0xFFFFFFFFu) {
    throw std::invalid_argument(option + " '" + value +
                                "': expected a unicast address, not multicast or broadcast");
  }
}

std::string locatorXml(const std::string& indent, const std::string& address, unsigned port) {
  std::ostringstream out;
  out << indent << "<locator>\n"
      << indent << "  <udpv4>\n"
      << indent << "    <address>" << address << "</address>\n"
      << indent << "    <port>" << port << "</port>\n"
      << indent << "  </udpv4>\n"
      << indent << "</locator>\n";
  return out.str();
}

std::string durationXml(const std::string& indent, const std::string& tag,
                        std::chrono::nanoseconds duration) {
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(duration);
  std::ostringstream out;
  out << indent << "<" << tag << ">\n"
      << indent << "  <sec>" << seconds.count() << "</sec>\n"
      << indent << "  <nanosec>" << (duration - seconds).count() << "</nanosec>\n"
      << indent << "</" << tag << ">\n";
  return out.str();
}

}  // namespace

std::string profileName(const ProfileOptions& options) {
  std::string name = "dnmpc_" + discoveryRoleText(options.discovery) + "_" + options.address;
  if (options.discovery != DiscoveryRole::kSimple) {
    name += "_" + std::to_string(options.server_port);
  } else {
    name += "_x" + std::to_string(options.participants_per_host);
  }
  return name;
}

DiscoveryRole discoveryRoleFromText(const std::string& text) {
  if (text == "simple") return DiscoveryRole::kSimple;
  if (text == "server") return DiscoveryRole::kServer;
  if (text == "client") return DiscoveryRole::kClient;
  throw std::invalid_argument("discovery '" + text + "': expected simple, server or client");
}

std::string discoveryRoleText(DiscoveryRole role) {
  switch (role) {
    case DiscoveryRole::kSimple:
      return "simple";
    case DiscoveryRole::kServer:
      return "server";
    case DiscoveryRole::kClient:
      return "client";
  }
  return "?";
}

void validateProfileOptions(const ProfileOptions& options) {
  requireUnicastIpv4("address", options.address);
  for (const std::string& peer : options.peers) requireUnicastIpv4("peer", peer);
  if (options.discovery == DiscoveryRole::kClient && !options.server_address.empty()) {
    requireUnicastIpv4("server address", options.server_address);
  }
  if (options.discovery != DiscoveryRole::kSimple && options.server_port == 0) {
    throw std::invalid_argument("server port 0: expected a UDP port 1..65535");
  }
  if (options.participants_per_host < 1 || options.participants_per_host > 120) {
    throw std::invalid_argument("participants per host " +
                                std::to_string(options.participants_per_host) +
                                ": expected 1..120 (Fast DDS's well-known ports of a domain)");
  }
}

std::string participantProfileXml(const ProfileOptions& options) {
  validateProfileOptions(options);
  const std::string& address = options.address;
  std::vector<std::string> peers = {address};
  for (const std::string& peer : options.peers) {
    if (std::find(peers.begin(), peers.end(), peer) == peers.end()) peers.push_back(peer);
  }
  const std::string server_address =
      options.server_address.empty() ? address : options.server_address;
  const std::string name = profileName(options);

  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
      << "<!-- Written by dnmpc-profile (" << discoveryRoleText(options.discovery)
      << " discovery, address " << address << "). UDPv4 on " << address
      << " alone, unicast only:\n     nothing is multicast, nothing is sent on another "
         "interface. Use: FASTRTPS_DEFAULT_PROFILES_FILE=this-file -->\n"
      << "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">\n"
      << "  <profiles>\n"
      << "    <transport_descriptors>\n"
      << "      <transport_descriptor>\n"
      << "        <transport_id>" << name << "_udp</transport_id>\n"
      << "        <type>UDPv4</type>\n"
      << "        <interfaceWhiteList>\n"
      << "          <address>" << address << "</address>\n"
      << "        </interfaceWhiteList>\n"
      << "        <maxInitialPeersRange>" << options.participants_per_host
      << "</maxInitialPeersRange>\n"
      << "      </transport_descriptor>\n"
      << "    </transport_descriptors>\n"
      << "    <participant profile_name=\"" << name << "\" is_default_profile=\"true\">\n"
      << "      <rtps>\n";
  if (options.discovery == DiscoveryRole::kServer) {
    xml << "        <prefix>" << kDiscoveryServerPrefix << "</prefix>\n";
  }
  xml << "        <useBuiltinTransports>false</useBuiltinTransports>\n"
      << "        <userTransports>\n"
      << "          <transport_id>" << name << "_udp</transport_id>\n"
      << "        </userTransports>\n"
      << "        <defaultUnicastLocatorList>\n"
      << locatorXml("          ", address, 0) << "        </defaultUnicastLocatorList>\n"
      << "        <builtin>\n"
      << "          <discovery_config>\n";
  switch (options.discovery) {
    case DiscoveryRole::kSimple:
      break;
    case DiscoveryRole::kServer:
      xml << "            <discoveryProtocol>SERVER</discoveryProtocol>\n";
      break;
    case DiscoveryRole::kClient:
      xml << "            <discoveryProtocol>CLIENT</discoveryProtocol>\n"
          << "            <discoveryServersList>\n"
          << "              <RemoteServer prefix=\"" << kDiscoveryServerPrefix << "\">\n"
          << "                <metatrafficUnicastLocatorList>\n"
          << locatorXml("                  ", server_address, options.server_port)
          << "                </metatrafficUnicastLocatorList>\n"
          << "              </RemoteServer>\n"
          << "            </discoveryServersList>\n";
      break;
  }
  xml << "            <initialAnnouncements>\n"
      << "              <count>" << kDdsInitialAnnouncementCount << "</count>\n"
      << durationXml("              ", "period", kDdsInitialAnnouncementPeriod)
      << "            </initialAnnouncements>\n"
      << durationXml("            ", "leaseAnnouncement", kDdsAnnouncementPeriod)
      << durationXml("            ", "leaseDuration", kDdsLeaseDuration)
      << "          </discovery_config>\n"
      << "          <metatrafficUnicastLocatorList>\n"
      << locatorXml("            ", address,
                    options.discovery == DiscoveryRole::kServer ? options.server_port : 0)
      << "          </metatrafficUnicastLocatorList>\n";
  if (options.discovery == DiscoveryRole::kSimple) {
    xml << "          <initialPeersList>\n";
    for (const std::string& peer : peers) xml << locatorXml("            ", peer, 0);
    xml << "          </initialPeersList>\n";
  }
  xml << "        </builtin>\n"
      << "      </rtps>\n"
      << "    </participant>\n"
      << "  </profiles>\n"
      << "</dds>\n";
  return xml.str();
}

std::uint16_t freeLoopbackUdpPort() {
  const int socket_fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (socket_fd < 0) throw std::system_error(errno, std::generic_category(), "socket");
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  socklen_t length = sizeof address;
  if (::bind(socket_fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      ::getsockname(socket_fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    const int error = errno;
    ::close(socket_fd);
    throw std::system_error(error, std::generic_category(), "bind a UDP port on 127.0.0.1");
  }
  ::close(socket_fd);
  return ntohs(address.sin_port);
}

}  // namespace dnmpc
