#include "common/codec/encode_support.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/codec/decoded_trajectory.h"
#include "common/core/angles.h"

namespace dnmpc::codec_internal {

void validatePlan(const PlannedTrajectory& plan, const char* encoder_name) {
  const std::string prefix = std::string(encoder_name) + " encoder: ";
  const Eigen::Index samples = plan.states.cols();
  if (samples < 2 || samples > kMaxHorizonSteps + 1) {
    throw std::invalid_argument(prefix + "plan.states must have 2.." +
                                std::to_string(kMaxHorizonSteps + 1) +
                                " columns (N_p + 1 samples), got " + std::to_string(samples));
  }
  if (!std::isfinite(plan.sample_time_s) || !(plan.sample_time_s > 0.0)) {
    throw std::invalid_argument(prefix + "plan.sample_time_s must be finite and > 0, got " +
                                std::to_string(plan.sample_time_s));
  }
  for (Eigen::Index k = 0; k < samples; ++k) {
    if (!plan.states.col(k).allFinite()) {
      throw std::invalid_argument(prefix + "plan.states column " + std::to_string(k) +
                                  " has a non-finite value");
    }
  }
}

void unwrapHeading(const StateSamples& planned, StateSamples* unwrapped) {
  *unwrapped = planned;
  for (Eigen::Index k = 1; k < planned.cols(); ++k) {
    const double change = wrapAngle(planned(kTheta, k) - planned(kTheta, k - 1));
    (*unwrapped)(kTheta, k) = (*unwrapped)(kTheta, k - 1) + change;
  }
}

EncodedTrajectory encodedHeader(const PlannedTrajectory& plan, CodecKind codec) {
  EncodedTrajectory encoded;
  encoded.codec = codec;
  encoded.stamp_ns = plan.stamp_ns;
  encoded.sample_time_s = plan.sample_time_s;
  encoded.horizon_steps = static_cast<std::int32_t>(plan.states.cols() - 1);
  return encoded;
}

void finishEncode(const PlannedTrajectory& plan, EncodedTrajectory* encoded, EncodeStats* stats) {
  encoded->error_bound_m = 0.0f;
  const DecodeResult decoded = decodeTrajectory(*encoded);
  if (!decoded.trajectory) {
    throw std::logic_error("encoder produced a packet its decoder rejects: " + decoded.error);
  }
  const double start_time_s = decoded.trajectory->startTime_s();
  double max_position_error_m = 0.0;
  double squared_sum_m2 = 0.0;
  double max_state_error = 0.0;
  for (Eigen::Index k = 0; k < plan.states.cols(); ++k) {
    // Sampled at absolute times, exactly as a receiver resampling on the same grid would.
    const State state = decoded.trajectory->sample(start_time_s + k * plan.sample_time_s);
    State error = state - plan.states.col(k);
    error(kTheta) = wrapAngle(error(kTheta));
    const double position_error_m = std::hypot(error(kX), error(kY));
    max_position_error_m = std::max(max_position_error_m, position_error_m);
    squared_sum_m2 += position_error_m * position_error_m;
    max_state_error = std::max(max_state_error, error.cwiseAbs().maxCoeff());
  }
  // A micrometre and a relative 1e-6 on top cover the float rounding of the bound itself and
  // the round-off of sampling at slightly different absolute times.
  const double bound_m = max_position_error_m * (1.0 + 1e-6) + 1e-6;
  float bound_float = static_cast<float>(bound_m);
  if (static_cast<double>(bound_float) < bound_m) {
    bound_float = std::nextafter(bound_float, std::numeric_limits<float>::infinity());
  }
  encoded->error_bound_m = bound_float;
  if (stats != nullptr) {
    stats->payload_floats = static_cast<int>(encoded->payload.size());
    stats->overhead_floats = static_cast<int>(encoded->normalisation.size());
    stats->max_position_error_m = max_position_error_m;
    stats->position_rms_m = std::sqrt(squared_sum_m2 / static_cast<double>(plan.states.cols()));
    stats->max_state_error = max_state_error;
  }
}

}  // namespace dnmpc::codec_internal
