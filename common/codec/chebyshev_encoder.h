// Codec (b): a Chebyshev series per state (layout: codec_layout.h), least-squares fitted to the
// plan's samples with time mapped to [-1, 1]. 14 coefficients per state fill the paper's budget
// of 84 floats; the fit is linear, so the pseudo-inverse is computed once per horizon.
#pragma once

#include "common/codec/chebyshev_series.h"
#include "common/codec/trajectory_encoder.h"

namespace dnmpc {

class ChebyshevEncoder final : public TrajectoryEncoder {
 public:
  // Throws std::invalid_argument unless 1 <= coefficients_per_state <= kMaxHorizonSteps + 1.
  explicit ChebyshevEncoder(int coefficients_per_state = 14);

  CodecKind kind() const override { return CodecKind::kChebyshev; }
  // Also throws std::invalid_argument when the plan has fewer samples than coefficients.
  EncodedTrajectory encode(const PlannedTrajectory& plan, EncodeStats* stats = nullptr) override;

  int coefficientsPerState() const { return coefficients_per_state_; }

 private:
  int coefficients_per_state_;
  Eigen::MatrixXd pseudo_inverse_;  // K x (N_p + 1), for the horizon of the last plan
  StateSamples unwrapped_;
  StateCoefficients coefficients_;
};

}  // namespace dnmpc
