// A planned trajectory and its compressed form: the value types every codec, the packet
// and the bus share. No codec logic here (see codec.h).
#pragma once

#include <cstdint>
#include <vector>

#include "common/core/types.h"

namespace dnmpc {

// Wire identifiers of the codecs; never renumber (they travel in packets).
enum class CodecKind : std::uint8_t {
  kNeuralNetwork = 1,  // the paper's 6-6-6 tanh network, 84 weights and biases
  kChebyshev = 2,      // a Chebyshev series per state
  kRaw = 3,            // float32 samples, the uncompressed reference
};

// What the NMPC plans: states at stamp + k * sample_time_s, k = 0..horizon.
struct PlannedTrajectory {
  std::int64_t stamp_ns = 0;     // absolute (simulated) time of column 0
  double sample_time_s = 0.1;    // T of the planning agent
  StateSamples states;           // kStateSize x (N_p + 1)
};

// A compressed trajectory as it travels.
struct EncodedTrajectory {
  CodecKind codec = CodecKind::kRaw;
  std::int64_t stamp_ns = 0;          // absolute time of the first sample
  double sample_time_s = 0.1;         // sample time of the encoded plan
  std::int32_t horizon_steps = 0;     // N_p: the plan covers [stamp, stamp + N_p T]
  std::vector<float> payload;         // codec parameters: weights, coefficients or samples
  std::vector<float> normalisation;   // per-state scaling the codec needs (overhead)
  float error_bound_m = 0.0f;         // max position reconstruction error over the samples
};

}  // namespace dnmpc
