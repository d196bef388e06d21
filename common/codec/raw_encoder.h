// Codec (c): the plan's samples as float32, the uncompressed reference (layout: codec_layout.h).
#pragma once

#include "common/codec/trajectory_encoder.h"

namespace dnmpc {

class RawEncoder final : public TrajectoryEncoder {
 public:
  CodecKind kind() const override { return CodecKind::kRaw; }
  EncodedTrajectory encode(const PlannedTrajectory& plan, EncodeStats* stats = nullptr) override;

 private:
  StateSamples unwrapped_;
};

}  // namespace dnmpc
