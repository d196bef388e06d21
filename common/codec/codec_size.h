// Sizes of an encoded trajectory: the paper's compression factor and an estimate of the bytes a
// packet occupies on the wire.
#pragma once

#include "common/codec/encoded_trajectory.h"
#include "common/core/types.h"

namespace dnmpc {

// Fixed part of a TrajectoryPacket, in bytes: origin_id, sender_id, hop_count (int32 each),
// sequence (uint64), stamp_ns (int64), sample_time_s (float64), horizon_steps (int32),
// codec id (uint8), error_bound_m (float32), and the two uint32 length prefixes of the payload
// and normalisation sequences: 4+4+4+8+8+8+4+1+4+4+4 = 53. Serialisation padding and the
// RTPS/UDP headers are not included (they do not depend on the codec), nor the signature
// sequence (4 bytes, plus about 71 when signed: agent/plan_signature.h).
inline constexpr int kPacketHeaderBytes = 53;

// The paper's compression factor 1 - (q + overhead) / (n N_p): q payload floats, overhead the
// floats the packet must carry besides its header, n states, N_p horizon steps. The paper counts
// the uncompressed trajectory as n x N_p floats, so raw samples (n x (N_p + 1)) come out
// slightly negative. Throws std::invalid_argument unless horizon_steps, state_count >= 1.
double compressionFactor(int payload_floats, int overhead_floats, int horizon_steps,
                         int state_count = kStateSize);
double compressionFactor(const EncodedTrajectory& encoded);

// Bytes of a packet carrying payload + overhead float32 values after kPacketHeaderBytes.
int wireBytes(int payload_floats, int overhead_floats);
int wireBytes(const EncodedTrajectory& encoded);

}  // namespace dnmpc
