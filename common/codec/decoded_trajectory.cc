#include "common/codec/decoded_trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/codec/codec_layout.h"
#include "common/codec/trajectory_encoder.h"
#include "common/settings/setting_names.h"

namespace dnmpc {

namespace {

// Longest window a packet may describe: keeps endTime finite and meaningful.
constexpr double kMaxWindowDuration_s = 1.0e6;
constexpr double kEndTolerance_s = 1e-9;

std::string sizeError(const char* field, const std::string& codec, long long expected,
                      const std::string& because, long long found) {
  return std::string(field) + ": expected " + std::to_string(expected) + " floats for codec " +
         codec + " (" + because + "), found " + std::to_string(found);
}

// Index of the first non-finite float, or -1.
long long firstNonFinite(const std::vector<float>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) return static_cast<long long>(i);
  }
  return -1;
}

std::string numberText(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "+Inf" : "-Inf";
  return std::to_string(value);
}

}  // namespace

// Fills a DecodedTrajectory's private fields after validation (decodeTrajectory's helper).
struct DecodedTrajectoryBuilder {
  static DecodeResult build(const EncodedTrajectory& encoded);
};

DecodeResult DecodedTrajectoryBuilder::build(const EncodedTrajectory& encoded) {
  DecodeResult result;
  auto fail = [&result](std::string message) {
    result.error = std::move(message);
    return result;
  };

  std::string codec;
  switch (encoded.codec) {
    case CodecKind::kNeuralNetwork:
    case CodecKind::kChebyshev:
    case CodecKind::kRaw:
      codec = settingName(encoded.codec);
      break;
    default:
      return fail("codec: expected id 1 (nn), 2 (chebyshev) or 3 (raw), found " +
                  std::to_string(static_cast<int>(encoded.codec)));
  }
  const long long horizon = encoded.horizon_steps;
  if (horizon < 1 || horizon > kMaxHorizonSteps) {
    return fail("horizon_steps: expected 1.." + std::to_string(kMaxHorizonSteps) + ", found " +
                std::to_string(horizon));
  }
  if (!std::isfinite(encoded.sample_time_s) || !(encoded.sample_time_s > 0.0)) {
    return fail("sample_time_s: expected a finite value > 0, found " +
                numberText(encoded.sample_time_s));
  }
  const double duration_s = static_cast<double>(horizon) * encoded.sample_time_s;
  if (!(duration_s <= kMaxWindowDuration_s)) {
    return fail("sample_time_s: expected horizon_steps * sample_time_s <= " +
                std::to_string(kMaxWindowDuration_s) + " s, found " + numberText(duration_s) +
                " s");
  }
  if (!std::isfinite(encoded.error_bound_m) || !(encoded.error_bound_m >= 0.0f)) {
    return fail("error_bound_m: expected a finite value >= 0, found " +
                numberText(encoded.error_bound_m));
  }

  const long long payload_size = static_cast<long long>(encoded.payload.size());
  const long long normalisation_size = static_cast<long long>(encoded.normalisation.size());
  if (payload_size > kMaxPayloadFloats || normalisation_size > kMaxNormalisationFloats) {
    return fail("payload and normalisation: expected at most " +
                std::to_string(kMaxPayloadFloats) + " and " +
                std::to_string(kMaxNormalisationFloats) + " floats (idl/dnmpc.idl), found " +
                std::to_string(payload_size) + " and " + std::to_string(normalisation_size));
  }
  int hidden_neurons = 0;
  int coefficient_count = 0;
  switch (encoded.codec) {
    case CodecKind::kNeuralNetwork: {
      hidden_neurons =
          payload_size > (1 << 20)
              ? 0
              : TanhNetwork::hiddenNeuronsForParameterCount(static_cast<int>(payload_size));
      if (hidden_neurons == 0) {
        return fail("payload: expected 13 H + 6 floats with hidden neurons H in 1.." +
                    std::to_string(kMaxHiddenNeurons) + " for codec nn (84 for H = 6), found " +
                    std::to_string(payload_size));
      }
      if (normalisation_size != kNetworkTrendFloats) {
        return fail(sizeError("normalisation", codec, kNetworkTrendFloats,
                              "one linear trend per state", normalisation_size));
      }
      break;
    }
    case CodecKind::kChebyshev: {
      if (payload_size % kStateSize != 0 || payload_size < kStateSize ||
          payload_size > kStateSize * (horizon + 1)) {
        return fail("payload: expected 6 K floats with K coefficients per state in 1..N_p + 1 = " +
                    std::to_string(horizon + 1) + " for codec chebyshev, found " +
                    std::to_string(payload_size));
      }
      coefficient_count = static_cast<int>(payload_size / kStateSize);
      if (normalisation_size != 0) {
        return fail(sizeError("normalisation", codec, 0, "it needs none", normalisation_size));
      }
      break;
    }
    case CodecKind::kRaw: {
      if (payload_size != kStateSize * (horizon + 1)) {
        return fail(sizeError("payload", codec, kStateSize * (horizon + 1),
                              "6 states x (horizon_steps + 1) samples", payload_size));
      }
      if (normalisation_size != 0) {
        return fail(sizeError("normalisation", codec, 0, "it needs none", normalisation_size));
      }
      break;
    }
  }
  if (const long long bad = firstNonFinite(encoded.payload); bad >= 0) {
    return fail("payload[" + std::to_string(bad) + "]: expected a finite float, found " +
                numberText(encoded.payload[static_cast<std::size_t>(bad)]));
  }
  if (const long long bad = firstNonFinite(encoded.normalisation); bad >= 0) {
    return fail("normalisation[" + std::to_string(bad) + "]: expected a finite float, found " +
                numberText(encoded.normalisation[static_cast<std::size_t>(bad)]));
  }

  DecodedTrajectory trajectory;
  trajectory.codec_ = encoded.codec;
  trajectory.start_time_s_ = static_cast<double>(encoded.stamp_ns) * 1e-9;
  trajectory.sample_time_s_ = encoded.sample_time_s;
  trajectory.horizon_steps_ = static_cast<int>(horizon);
  trajectory.duration_s_ = duration_s;
  trajectory.error_bound_m_ = encoded.error_bound_m;
  switch (encoded.codec) {
    case CodecKind::kNeuralNetwork: {
      trajectory.network_ = TanhNetwork(hidden_neurons);
      trajectory.network_.setParameters(
          Eigen::Map<const Eigen::VectorXf>(encoded.payload.data(), payload_size).cast<double>());
      for (int i = 0; i < kStateSize; ++i) trajectory.network_trend_(i) = encoded.normalisation[i];
      break;
    }
    case CodecKind::kChebyshev:
      trajectory.chebyshev_ = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, kStateSize>>(
                                  encoded.payload.data(), coefficient_count, kStateSize)
                                  .transpose()
                                  .cast<double>();
      break;
    case CodecKind::kRaw:
      trajectory.raw_samples_ = Eigen::Map<const Eigen::Matrix<float, kStateSize, Eigen::Dynamic>>(
                                    encoded.payload.data(), kStateSize, horizon + 1)
                                    .cast<double>();
      break;
  }
  trajectory.end_state_ = trajectory.sampleWithinHorizon(duration_s);
  // Reconstructions are evaluated in double from finite floats, but a network with huge
  // weights could still overflow to Inf; reject rather than hand the MPC a non-finite state.
  if (!trajectory.end_state_.allFinite() || !trajectory.sampleWithinHorizon(0.0).allFinite()) {
    return fail(
        "payload: expected parameters whose reconstruction is finite, found an "
        "overflowing reconstruction");
  }
  result.trajectory = std::move(trajectory);
  return result;
}

DecodeResult decodeTrajectory(const EncodedTrajectory& encoded) {
  try {
    return DecodedTrajectoryBuilder::build(encoded);
  } catch (const std::exception& error) {
    // Only allocation failure can get here; the boundary still must not throw.
    DecodeResult result;
    result.error = std::string("decodeTrajectory: ") + error.what();
    return result;
  }
}

State DecodedTrajectory::sampleWithinHorizon(double local_time_s) const {
  switch (codec_) {
    case CodecKind::kNeuralNetwork: {
      const double tau = normalisedTime(local_time_s, duration_s_);
      return network_.evaluate(tau) + tau * network_trend_;
    }
    case CodecKind::kChebyshev:
      return evaluateChebyshevSeries(chebyshev_, normalisedTime(local_time_s, duration_s_));
    case CodecKind::kRaw:
    default: {
      const double position = local_time_s / sample_time_s_;
      int interval = static_cast<int>(std::floor(position));
      if (interval < 0) interval = 0;
      if (interval > horizon_steps_ - 1) interval = horizon_steps_ - 1;
      const double fraction = position - interval;
      const auto first = raw_samples_.col(interval);
      const auto second = raw_samples_.col(interval + 1);
      State state = (1.0 - fraction) * first + fraction * second;
      // Cubic Hermite basis for the integrated states, slopes scaled to the interval.
      const double f2 = fraction * fraction;
      const double f3 = f2 * fraction;
      const double h00 = 2.0 * f3 - 3.0 * f2 + 1.0;
      const double h10 = f3 - 2.0 * f2 + fraction;
      const double h01 = -2.0 * f3 + 3.0 * f2;
      const double h11 = f3 - f2;
      const double h = sample_time_s_;
      constexpr int kIntegrated[3] = {kX, kY, kTheta};
      constexpr int kRate[3] = {kVx, kVy, kOmega};
      for (int n = 0; n < 3; ++n) {
        const int i = kIntegrated[n];
        const int r = kRate[n];
        state(i) = h00 * first(i) + h10 * h * first(r) + h01 * second(i) + h11 * h * second(r);
      }
      return state;
    }
  }
}

State DecodedTrajectory::sample(double time_s) const {
  const double local_time_s = time_s - start_time_s_;
  if (!(local_time_s > 0.0)) return sampleWithinHorizon(0.0);  // clamp (and NaN) to the start
  // Within a nanosecond (the stamp resolution) of the end is still the last sample, so that
  // round-off in start + N_p T never turns it into the tail.
  if (local_time_s <= duration_s_ + kEndTolerance_s) {
    return sampleWithinHorizon(std::min(local_time_s, duration_s_));
  }
  const double overshoot_s = local_time_s - duration_s_;
  State state = end_state_;
  state(kX) += overshoot_s * end_state_(kVx);
  state(kY) += overshoot_s * end_state_(kVy);
  state(kOmega) = 0.0;
  return state;
}

void resample(const DecodedTrajectory& t, double start_time_s, double sample_time_s, int steps,
              StateSamples* out) {
  if (steps < 0) {
    throw std::invalid_argument("resample: steps must be >= 0, got " + std::to_string(steps));
  }
  if (!std::isfinite(sample_time_s) || !(sample_time_s > 0.0)) {
    throw std::invalid_argument("resample: sample_time_s must be finite and > 0, got " +
                                std::to_string(sample_time_s));
  }
  if (out->cols() != steps + 1) out->resize(kStateSize, steps + 1);
  for (int k = 0; k <= steps; ++k) out->col(k) = t.sample(start_time_s + k * sample_time_s);
}

}  // namespace dnmpc
