// DDS Security for a participant (Fast DDS's builtin plugins: PKI-DH authentication,
// Access-Permissions, AES-GCM-GMAC encryption) from a keystore made by dnmpc-keys
// (tools/keys/keystore.h). Layout of a keystore directory:
//   identity_ca.pem, permissions_ca.pem      the two CA certificates
//   governance.p7s                           signed governance (every topic protected)
//   <identity>/cert.pem, <identity>/key.pem  one identity's certificate and private key
//   <identity>/permissions.p7s               what that identity may publish and subscribe
//   private/                                 the CAs' keys (never read by the participants)
// Identities: agent_<id>, recorder, operator, simulator, driver_<id>.
#pragma once

#include <string>

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}

namespace dnmpc {

struct SecurityFiles {
  std::string identity_ca;           // identity_ca.pem
  std::string identity_certificate;  // <identity>/cert.pem
  std::string private_key;           // <identity>/key.pem
  std::string permissions_ca;        // permissions_ca.pem
  std::string governance;            // governance.p7s
  std::string permissions;           // <identity>/permissions.p7s
};

// The files of `identity` in keystore `directory`. Throws std::invalid_argument naming the
// file and what is wrong with it (missing, unreadable, not the PEM or S/MIME it must be), so
// that a broken keystore is not reported as Fast DDS's bare "initialization error".
SecurityFiles keystoreFiles(const std::string& directory, const std::string& identity);

// Adds the security plugins' properties for `files` to the participant QoS.
void applySecurity(const SecurityFiles& files, eprosima::fastdds::dds::DomainParticipantQos* qos);

// The keystore identity of agent `agent_id` ("agent_3"), of the recorder, of an operator and of
// the vehicle simulator (every vehicle: it writes measurements, reads commands).
std::string agentIdentity(int agent_id);
// The identity of vehicle `vehicle_id`'s driver ("driver_3"): that vehicle's measurements and
// commands only, in its vehicle partition (participant.h: vehiclePartition).
std::string driverIdentity(int vehicle_id);
inline constexpr const char* kRecorderIdentity = "recorder";
inline constexpr const char* kSimulatorIdentity = "simulator";
inline constexpr const char* kOperatorIdentity = "operator";

}  // namespace dnmpc
