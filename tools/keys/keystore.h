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

// The identity of dnmpc-monitor (tools/monitor): it may read the step logs and the mission and
// write nothing.
inline constexpr const char* kMonitorIdentity = "monitor";

struct KeystoreIdentity {
  std::string name;                    // agent_<id>, recorder, operator, simulator, monitor
  std::vector<std::string> publish;    // DDS topic names
  std::vector<std::string> subscribe;  // DDS topic names
};

// What each program of a run of `scenario` needs: every agent publishes its plans, vehicle
// states, step logs and lockstep step reports and reads plans, states and clock ticks; the
// leader also publishes the mission and the real-time start, followers read them; without a
// leader the lowest id publishes the start and the others read it. The recorder (and lockstep
// clock) publishes ticks and reads step logs and step reports; the operator publishes a
// mission and reads step logs; the simulator (or a vehicle's driver) publishes vehicle
// measurements and reads the agents' commands, the clock's ticks and the real-time start; the
// monitor publishes nothing and reads step logs and the mission.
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
// anything (std::invalid_argument). Private keys are written 0600 (umask 077 for the whole
// keystore). Throws std::runtime_error with openssl's message when a command fails.
void createKeystore(const std::string& directory, const std::vector<KeystoreIdentity>& identities,
                    const KeystoreOptions& options = {});

}  // namespace dnmpc
