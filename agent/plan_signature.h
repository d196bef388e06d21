// Origin authenticity of plans, through relays: the origin signs what it planned, every
// receiver verifies it with the origin's certificate, relays forward the signature untouched.
// The signed bytes are the plan and who made it (origin, sequence, stamp, sample time,
// horizon, codec, payload, normalisation, error bound), not the fields a relay changes
// (sender, hop count, send time). DDS permissions are per topic and cannot say whose plan a
// sample carries; the signature can (docs/security.md, "Whose plan it is"). Implemented over
// OpenSSL by common/crypto/plan_signer.h; the core sees only these interfaces.
#pragma once

#include <cstdint>
#include <vector>

#include "common/bus/packets.h"

namespace dnmpc {

// The canonical byte string a signature covers (little-endian fields in the order above).
std::vector<std::uint8_t> signedBytes(const TrajectoryPacket& packet);

class PlanSigner {
 public:
  virtual ~PlanSigner() = default;
  // The signature of packet's signed bytes with this agent's key.
  virtual std::vector<std::uint8_t> sign(const TrajectoryPacket& packet) = 0;
};

class PlanVerifier {
 public:
  virtual ~PlanVerifier() = default;
  // True when packet.signature is a valid signature of its signed bytes by origin_id's key.
  virtual bool verify(const TrajectoryPacket& packet) const = 0;
};

}  // namespace dnmpc
