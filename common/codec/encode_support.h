// Steps every encoder shares: plan validation, heading unwrapping, float packing and the
// statistics that go into EncodeStats and error_bound_m. Not part of the codec API.
#pragma once

#include <vector>

#include "common/codec/encoded_trajectory.h"
#include "common/codec/trajectory_encoder.h"

namespace dnmpc::codec_internal {

// Throws std::invalid_argument naming what is wrong with the plan (encoder_name prefixes it).
void validatePlan(const PlannedTrajectory& plan, const char* encoder_name);

// planned with its heading made continuous (each step's change wrapped to (-pi, pi]), so a wrap
// at +-pi inside the horizon is not a 2 pi jump for a smooth fit. Allocates on size change only.
void unwrapHeading(const StateSamples& planned, StateSamples* unwrapped);

// The header fields of an encoded plan, with empty payload and normalisation.
EncodedTrajectory encodedHeader(const PlannedTrajectory& plan, CodecKind codec);

// Decodes *encoded as a receiver would, compares it with plan at the plan's samples, fills
// stats (all but fit_time_s, iterations and used_fallback) and sets encoded->error_bound_m to a
// float upper bound of the maximum position error. Throws std::logic_error if the encoder
// produced a packet its own decoder rejects (a bug, not an input error).
void finishEncode(const PlannedTrajectory& plan, EncodedTrajectory* encoded, EncodeStats* stats);

}  // namespace dnmpc::codec_internal
