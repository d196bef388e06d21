// dnmpc-keys: a DDS Security keystore for one scenario (layout in common/dds/security.h).
// OpenSSL (the openssl program, ECDSA P-256, SHA-256) makes an identity CA and a permissions
// CA, a certificate and key per identity, the signed governance (unauthenticated participants
// refused; discovery, liveliness, metadata and data of every topic encrypted and access
// controlled) and per identity signed permissions that allow exactly the topics its role uses
// (keystoreIdentities), in any partition of any domain, and deny everything else.
#pragma once

#include <string>
#include <vector>

#include "common/settings/scenario_settings.h"

namespace dnmpc {

// Topics an identity may use in these partitions only (fnmatch patterns, e.g. the vehicle
// partitions "vehicle_3" and "*/vehicle_3"). Each becomes an allow rule of its own: Fast DDS
// 2.9 checks an endpoint's partitions against the first rule that names its topic, and against
// the partitions of every publish (or subscribe) list of that rule, so a topic restricted to
// some partitions must be in no other rule and share its rule with no unrestricted topic.
struct KeystorePartitionRule {
  std::vector<std::string> publish;     // DDS topic names
  std::vector<std::string> subscribe;   // DDS topic names
  std::vector<std::string> partitions;  // the only partitions allowed for them
};

// The identity of dnmpc-monitor (tools/monitor): it may read the step logs and the mission and
// write nothing.
inline constexpr const char* kMonitorIdentity = "monitor";

struct KeystoreIdentity {
  std::string name;  // agent_<id>, recorder, operator, simulator, driver_<id>, monitor
  std::vector<std::string> publish;    // DDS topic names, in any partition
  std::vector<std::string> subscribe;  // DDS topic names, in any partition
  std::vector<KeystorePartitionRule> partition_rules;  // topics confined to some partitions
};

// The partition patterns of vehicle `vehicle_id` (common/dds/participant.h: vehiclePartition
// under any run partition, and in the default partition).
std::vector<std::string> vehiclePartitionPatterns(int vehicle_id);

// What each program of a run of `scenario` needs: every agent publishes its plans, vehicle
// states, step logs and lockstep step reports and reads plans, states and clock ticks, and
// writes its own vehicle's commands and reads its measurements in that vehicle's partition
// only; the leader also publishes the mission and the real-time start, followers read them;
// without a leader the lowest id publishes the start and the others read it. The recorder
// (and lockstep clock) publishes ticks and reads step logs and step reports; the operator
// publishes a mission and reads step logs; the simulator publishes every vehicle's
// measurements and reads every agent's commands, the clock's ticks and the real-time start;
// driver_<id>, one per agent, does what the simulator does for vehicle <id> only (its
// measurements and commands in its vehicle partition only); the monitor publishes nothing and
// reads step logs and the mission.
std::vector<KeystoreIdentity> keystoreIdentities(const ScenarioSettings& scenario);

// The permissions XML (unsigned) of one identity, subject "CN=dnmpc <name>,O=dnmpc,C=ZZ".
std::string permissionsXml(const KeystoreIdentity& identity);
// The governance XML (unsigned).
std::string governanceXml();

struct KeystoreOptions {
  std::string openssl = "openssl";  // the program, found on PATH
  int validity_days = 3650;
  bool quiet = false;               // no progress lines on stderr
};

// Creates the keystore in `directory`, which must not exist or be empty; refuses to overwrite
// anything, and identities whose partition rules break KeystorePartitionRule's condition
// (std::invalid_argument). Private keys are written 0600 (umask 077 for the whole
// keystore). Throws std::runtime_error with openssl's message when a command fails.
void createKeystore(const std::string& directory, const std::vector<KeystoreIdentity>& identities,
                    const KeystoreOptions& options = {});

// Writes into `directory` (new or empty) what one host needs of `keystore`: the two CA
// certificates and the signed governance, each of `identities` whole (certificate, private key,
// signed permissions) and, when one of them is an agent, every agent's certificate alone (an
// agent verifies each plan's signature with its origin's certificate). Never the CAs' private
// keys (private/) nor another identity's key or permissions. Files 0600, directories 0700.
// Throws std::invalid_argument for an identity the keystore lacks, a keystore that is not one,
// or a directory that is not empty; std::runtime_error when a file cannot be written.
void exportHostKeystore(const std::string& keystore, const std::string& directory,
                        const std::vector<std::string>& identities);

}  // namespace dnmpc
