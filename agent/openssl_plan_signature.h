// Plan signatures (agent/plan_signature.h) over OpenSSL with a dnmpc-keys keystore
// (common/dds/security.h): an agent signs with its identity key (ECDSA P-256, SHA-256) and
// verifies each origin with that agent's certificate, itself verified against the keystore's
// identity CA and required to name the agent ("CN=dnmpc agent_<id>").
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "agent/plan_signature.h"

namespace dnmpc {

// Throws std::invalid_argument naming the file when the key cannot be read.
std::unique_ptr<PlanSigner> makeKeystoreSigner(const std::string& keystore, int agent_id);

// Verifies the origins in agent_ids; a plan of any other origin never verifies. Throws
// std::invalid_argument naming the file when a certificate cannot be read, is not signed by the
// identity CA or names another agent.
std::unique_ptr<PlanVerifier> makeKeystoreVerifier(const std::string& keystore,
                                                   const std::vector<int>& agent_ids);

}  // namespace dnmpc
