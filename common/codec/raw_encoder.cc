#include "common/codec/raw_encoder.h"

#include <chrono>

#include "common/codec/encode_support.h"

namespace dnmpc {

EncodedTrajectory RawEncoder::encode(const PlannedTrajectory& plan, EncodeStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  codec_internal::validatePlan(plan, "raw");
  codec_internal::unwrapHeading(plan.states, &unwrapped_);
  EncodedTrajectory encoded = codec_internal::encodedHeader(plan, CodecKind::kRaw);
  encoded.payload.resize(static_cast<std::size_t>(unwrapped_.size()));
  Eigen::Map<Eigen::Matrix<float, kStateSize, Eigen::Dynamic>>(
      encoded.payload.data(), kStateSize, unwrapped_.cols()) = unwrapped_.cast<float>();
  EncodeStats local_stats;
  codec_internal::finishEncode(plan, &encoded, &local_stats);
  local_stats.fit_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (stats != nullptr) *stats = local_stats;
  return encoded;
}

}  // namespace dnmpc
