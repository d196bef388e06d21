// The encoder side of the trajectory codecs: one interface, a factory from CodecSettings.
// Every encoder fills EncodeStats and puts an upper bound of its maximum position error at the
// samples into EncodedTrajectory::error_bound_m.
#pragma once

#include <memory>

#include "common/codec/encoded_trajectory.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc {

// What one encode cost and how well it reproduces the plan, measured on the decoded float32
// packet at the plan's samples (headings compared modulo 2 pi).
struct EncodeStats {
  int payload_floats = 0;             // size of payload
  int overhead_floats = 0;            // normalisation floats the packet carries besides its header
  double max_position_error_m = 0.0;  // max over samples of |p_decoded - p_planned|
  double position_rms_m = 0.0;        // RMS over samples of the position error
  double max_state_error = 0.0;       // max abs error over all states and samples (mixed units)
  double fit_time_s = 0.0;            // wall time of the whole encode (fit, packing, statistics)
  int iterations = 0;                 // optimiser iterations (0 for linear fits)
  bool used_fallback = false;         // the warm fit was poor and a fallback was used
};

class TrajectoryEncoder {
 public:
  virtual ~TrajectoryEncoder() = default;
  virtual CodecKind kind() const = 0;
  // Throws std::invalid_argument when the plan is malformed (fewer than two samples, more than
  // kMaxHorizonSteps steps, non-finite values or sample time) or too short for the codec.
  virtual EncodedTrajectory encode(const PlannedTrajectory& plan, EncodeStats* stats = nullptr) = 0;
};

// Largest horizon a packet may describe; decodeTrajectory rejects longer ones.
inline constexpr int kMaxHorizonSteps = 10000;

// The codec of settings.kind; throws std::invalid_argument for out-of-range nn_hidden_neurons,
// nn_max_iterations or chebyshev_coefficients.
std::unique_ptr<TrajectoryEncoder> makeEncoder(const CodecSettings& settings);

// Payload floats of the plans the codec of `settings` encodes over prediction_steps steps
// (codec_layout.h).
int payloadFloats(const CodecSettings& settings, int prediction_steps);

}  // namespace dnmpc
