// Fast DDS XML participant profiles for a host of the fleet (dnmpc-profile, dnmpc-launch
// --discovery server, container/entrypoint.sh): UDPv4 alone on one interface address, unicast
// locators on that address and unicast initial peers, so that nothing is multicast and nothing
// is sent on another interface (DESIGN.md "Network safety"). Plain strings: no Fast DDS type,
// the profile is read back by Fast DDS itself (common/dds/participant.h, profiles_file).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dnmpc {

// How the participant finds the others.
enum class DiscoveryRole {
  kSimple,  // RTPS simple discovery: announcements to every initial peer (quadratic)
  kServer,  // Fast DDS discovery server: listens on address:server_port, relays discovery
  kClient,  // discovery client of the server at server_address:server_port
};

// "simple", "server", "client"; throws std::invalid_argument naming the expected values.
DiscoveryRole discoveryRoleFromText(const std::string& text);
std::string discoveryRoleText(DiscoveryRole role);

// The GUID prefix dnmpc's discovery server announces (clients must know it): "dnmpc_ds" and
// four zero bytes.
inline constexpr const char* kDiscoveryServerPrefix = "64.6e.6d.70.63.5f.64.73.00.00.00.00";
inline constexpr std::uint16_t kDefaultDiscoveryServerPort = 11811;  // Fast DDS's default
// Participant ids per host that simple discovery announces to (Fast DDS's default is 4: on
// one host with more participants some never meet).
inline constexpr std::uint32_t kDefaultParticipantsPerHost = 64;

struct ProfileOptions {
  // This host's IPv4 address: the only interface the participant sends and receives on, and
  // the address of its locators.
  std::string address = "127.0.0.1";
  // Simple discovery: the hosts (IPv4 addresses) announced to; this host's own address is
  // always added, so that participants on the same host meet.
  std::vector<std::string> peers;
  DiscoveryRole discovery = DiscoveryRole::kSimple;
  std::string server_address;  // client: the server's address (empty: `address`)
  std::uint16_t server_port = kDefaultDiscoveryServerPort;  // server and client
  std::uint32_t participants_per_host = kDefaultParticipantsPerHost;
};

// Throws std::invalid_argument naming the option, the value and what was expected (an IPv4
// address in dotted form, not 0.0.0.0 nor multicast; a port 1..65535; 1..120 participants).
void validateProfileOptions(const ProfileOptions& options);

// The participant profile's name, e.g. "dnmpc_client_10.0.0.2_11811" or
// "dnmpc_simple_10.0.0.2_x4": Fast DDS keeps the profiles of every file a process loads and
// ignores a second one of the same name, so set-ups one process loads need different names
// (the peers are not in the name: one process uses one host's profile).
std::string profileName(const ProfileOptions& options);

// The XML profiles file: one participant profile, profileName(options), marked
// is_default_profile="true", with the discovery periods of common/dds/participant.h.
// Validates first.
std::string participantProfileXml(const ProfileOptions& options);

// A UDP port on 127.0.0.1 that was free when asked (the kernel's choice), for a discovery
// server of one run on this machine.
std::uint16_t freeLoopbackUdpPort();

}  // namespace dnmpc
