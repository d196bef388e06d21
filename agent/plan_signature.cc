#include "agent/plan_signature.h"

#include <cstring>
#include <string_view>

namespace dnmpc {
namespace {

template <typename T>
void append(std::vector<std::uint8_t>* bytes, T value) {
  std::uint8_t raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  bytes->insert(bytes->end(), raw, raw + sizeof(T));  // x86-64 and aarch64: little-endian
}

}  // namespace

std::vector<std::uint8_t> signedBytes(const TrajectoryPacket& packet) {
  const EncodedTrajectory& trajectory = packet.trajectory;
  std::vector<std::uint8_t> bytes;
  bytes.reserve(64 + 4 * (trajectory.payload.size() + trajectory.normalisation.size()));
  for (const char c : std::string_view("dnmpc plan v1")) bytes.push_back(static_cast<std::uint8_t>(c));
  append(&bytes, packet.origin_id);
  append(&bytes, packet.sequence);
  append(&bytes, trajectory.stamp_ns);
  append(&bytes, trajectory.sample_time_s);
  append(&bytes, static_cast<std::int32_t>(trajectory.horizon_steps));
  append(&bytes, static_cast<std::uint8_t>(trajectory.codec));
  append(&bytes, static_cast<std::uint32_t>(trajectory.payload.size()));
  for (float value : trajectory.payload) append(&bytes, value);
  append(&bytes, static_cast<std::uint32_t>(trajectory.normalisation.size()));
  for (float value : trajectory.normalisation) append(&bytes, value);
  append(&bytes, trajectory.error_bound_m);
  return bytes;
}

}  // namespace dnmpc
