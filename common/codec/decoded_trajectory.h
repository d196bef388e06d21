// The receiver side: a validated packet becomes a continuous trajectory that can be sampled at
// any absolute time.
//
// Time outside the sender's window [startTime, endTime]:
//  - before startTime the first state is returned (clamped): the plan says nothing about the
//    past, and its first sample is the freshest fact about the sender;
//  - after endTime (a delay pushed the receiver's window beyond the sender's horizon) every codec
//    uses the same tail: constant velocity, the heading held and zero yaw rate, positions
//    integrating the held velocity from the decoded end state. A tanh network or a polynomial
//    continued past its fitting interval diverges quickly; holding the velocity keeps the error
//    growing at most linearly in the overshoot, and never turns a wrong yaw rate into a spiral.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/codec/chebyshev_series.h"
#include "common/codec/encoded_trajectory.h"
#include "common/codec/tanh_network.h"
#include "common/core/types.h"

namespace dnmpc {

class DecodedTrajectory {
 public:
  // State at absolute time time_s (seconds; stamp_ns * 1e-9 is the first sample), with the
  // clamp and tail described above. Allocates nothing: it runs in the MPC tick.
  State sample(double time_s) const;

  double startTime_s() const { return start_time_s_; }
  double endTime_s() const { return start_time_s_ + duration_s_; }  // start + N_p T
  double sampleTime_s() const { return sample_time_s_; }
  int horizonSteps() const { return horizon_steps_; }
  double errorBound_m() const { return error_bound_m_; }
  CodecKind codec() const { return codec_; }

 private:
  friend struct DecodedTrajectoryBuilder;
  DecodedTrajectory() = default;
  // The codec's own reconstruction at local_time_s in [0, duration_s_].
  State sampleWithinHorizon(double local_time_s) const;

  CodecKind codec_ = CodecKind::kRaw;
  double start_time_s_ = 0.0;
  double sample_time_s_ = 0.1;
  int horizon_steps_ = 0;
  double duration_s_ = 0.0;
  double error_bound_m_ = 0.0;
  TanhNetwork network_{1};               // kNeuralNetwork
  State network_trend_ = State::Zero();  // kNeuralNetwork: per-state slope per unit tau
  StateCoefficients chebyshev_;          // kChebyshev: 6 x K
  StateSamples raw_samples_;             // kRaw: 6 x (N_p + 1)
  State end_state_ = State::Zero();      // reconstruction at endTime, where the tail starts
};

// Either a trajectory or an error naming the field, what was expected and what was found.
struct DecodeResult {
  std::optional<DecodedTrajectory> trajectory;
  std::string error;
};

// The network boundary: validates everything (codec id, horizon, sample time, payload and
// normalisation sizes for that codec and horizon, finiteness of every float, error bound) and
// never throws or reads out of bounds, whatever the input.
DecodeResult decodeTrajectory(const EncodedTrajectory& encoded);

// out becomes 6 x (steps + 1): t sampled at start_time_s + k * sample_time_s. Allocates only
// when out's size changes. Throws std::invalid_argument for steps < 0 or a sample time that is
// not finite and > 0.
void resample(const DecodedTrajectory& t, double start_time_s, double sample_time_s, int steps,
              StateSamples* out);

}  // namespace dnmpc
