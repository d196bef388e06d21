#include "common/codec/codec_size.h"

#include <stdexcept>
#include <string>

namespace dnmpc {

double compressionFactor(int payload_floats, int overhead_floats, int horizon_steps,
                         int state_count) {
  if (horizon_steps < 1 || state_count < 1) {
    throw std::invalid_argument(
        "compressionFactor: horizon_steps and state_count must be >= 1, got " +
        std::to_string(horizon_steps) + " and " + std::to_string(state_count));
  }
  const double uncompressed_floats = static_cast<double>(state_count) * horizon_steps;
  return 1.0 - (static_cast<double>(payload_floats) + overhead_floats) / uncompressed_floats;
}

double compressionFactor(const EncodedTrajectory& encoded) {
  return compressionFactor(static_cast<int>(encoded.payload.size()),
                           static_cast<int>(encoded.normalisation.size()), encoded.horizon_steps);
}

int wireBytes(int payload_floats, int overhead_floats) {
  return kPacketHeaderBytes + 4 * (payload_floats + overhead_floats);
}

int wireBytes(const EncodedTrajectory& encoded) {
  return wireBytes(static_cast<int>(encoded.payload.size()),
                   static_cast<int>(encoded.normalisation.size()));
}

}  // namespace dnmpc
