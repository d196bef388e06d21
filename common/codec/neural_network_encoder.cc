#include "common/codec/neural_network_encoder.h"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/codec/codec_layout.h"
#include "common/codec/encode_support.h"
#include "common/codec/tanh_network.h"

namespace dnmpc {

namespace {

constexpr int kMaxIterationsLimit = 100000;

// Cold starts: neurons centred evenly over the window, with these steepnesses (in units of
// tau). Gentle slopes fit smooth arcs; steeper ones resolve a corner inside the window.
constexpr double kColdStartSlopes[] = {2.0, 5.0};

}  // namespace

NeuralNetworkEncoder::NeuralNetworkEncoder(const NeuralNetworkEncoderOptions& options)
    : options_(options),
      fit_((options.hidden_neurons >= 1 && options.hidden_neurons <= kMaxHiddenNeurons)
               ? options.hidden_neurons
               : 1,
           options.ridge) {
  if (options.hidden_neurons < 1 || options.hidden_neurons > kMaxHiddenNeurons) {
    throw std::invalid_argument("codec.nn_hidden_neurons must be in 1.." +
                                std::to_string(kMaxHiddenNeurons) + ", got " +
                                std::to_string(options.hidden_neurons));
  }
  if (options.max_iterations < 1 || options.max_iterations > kMaxIterationsLimit) {
    throw std::invalid_argument("codec.nn_max_iterations must be in 1.." +
                                std::to_string(kMaxIterationsLimit) + ", got " +
                                std::to_string(options.max_iterations));
  }
  if (options.fallback_iterations < 1 || options.fallback_iterations > kMaxIterationsLimit) {
    throw std::invalid_argument("NeuralNetworkEncoder: fallback_iterations must be in 1.." +
                                std::to_string(kMaxIterationsLimit) + ", got " +
                                std::to_string(options.fallback_iterations));
  }
  if (!(options.min_transition_steps > 0.0)) {
    throw std::invalid_argument("NeuralNetworkEncoder: min_transition_steps must be > 0");
  }
  if (!(options.ridge >= 0.0) || !(options.state_weights.array() > 0.0).all() ||
      !options.state_weights.allFinite()) {
    throw std::invalid_argument(
        "NeuralNetworkEncoder: ridge must be >= 0 and state_weights finite and > 0");
  }
  const int nonlinear = fit_.nonlinearParameterCount();
  previous_theta_.resize(nonlinear);
  theta_.resize(nonlinear);
  best_theta_.resize(nonlinear);
  warm_theta_.resize(nonlinear);
  input_weight_share_.resize(options.hidden_neurons);
  parameters_.resize(TanhNetwork::parameterCount(options.hidden_neurons));
}

TanhProjectionFit::Result NeuralNetworkEncoder::coldFit(int* iterations) {
  const int hidden = options_.hidden_neurons;
  TanhProjectionFit::Result best;
  best.cost = std::numeric_limits<double>::infinity();
  for (const double slope : kColdStartSlopes) {
    for (int j = 0; j < hidden; ++j) {
      const double centre = -1.0 + (2.0 * j + 1.0) / hidden;
      theta_(2 * j) = slope;
      theta_(2 * j + 1) = -slope * centre;
    }
    const TanhProjectionFit::Result result = fit_.minimise(theta_, options_.fallback_iterations);
    *iterations += result.iterations;
    if (result.cost < best.cost) {
      best = result;
      best_theta_ = theta_;
    }
  }
  return best;
}

EncodedTrajectory NeuralNetworkEncoder::encode(const PlannedTrajectory& plan, EncodeStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  codec_internal::validatePlan(plan, "nn");
  const Eigen::Index samples = plan.states.cols();
  const int horizon_steps = static_cast<int>(samples - 1);
  const double duration_s = horizon_steps * plan.sample_time_s;
  const int hidden = options_.hidden_neurons;

  codec_internal::unwrapHeading(plan.states, &unwrapped_);
  if (tau_.size() != samples) {
    tau_.resize(samples);
    for (Eigen::Index k = 0; k < samples; ++k) {
      tau_(k) = normalisedTime(static_cast<double>(k), static_cast<double>(horizon_steps));
    }
  }
  // The fit sees each state relative to its mean over the window, added back into the output
  // bias b2 below: the ridge on b2 then does not depend on where the plan lies or which way it
  // heads, so a translated or rotated plan poses the same fit problem (the fit itself still
  // takes discrete decisions, docs/design/frame-invariance.md).
  targets_ = unwrapped_.transpose();
  target_mean_ = targets_.colwise().mean().transpose();
  targets_.rowwise() -= target_mean_.transpose();
  fit_.setProblem(tau_, targets_, options_.state_weights);
  fit_.setSlopeLimit(horizon_steps / options_.min_transition_steps);

  int iterations = 0;
  bool used_fallback = false;
  TanhProjectionFit::Result best;
  if (options_.warm_start && has_previous_) {
    // Re-express the previous hidden layer in this window's tau (see the header).
    const double scale = duration_s / previous_duration_s_;
    const double shift = 2.0 * static_cast<double>(plan.stamp_ns - previous_stamp_ns_) * 1e-9 /
                             previous_duration_s_ +
                         scale - 1.0;
    for (int j = 0; j < hidden; ++j) {
      const double slope = previous_theta_(2 * j);
      theta_(2 * j) = slope * scale;
      theta_(2 * j + 1) = previous_theta_(2 * j + 1) + slope * shift;
    }
    best = fit_.minimise(theta_, options_.max_iterations);
    iterations += best.iterations;
    best_theta_ = theta_;
    if (!(fit_.positionRms() <= options_.fallback_position_rms_m)) {
      used_fallback = true;
      warm_theta_ = best_theta_;
      const TanhProjectionFit::Result cold = coldFit(&iterations);
      if (cold.cost < best.cost) {
        best = cold;
      } else {
        best_theta_ = warm_theta_;
      }
    }
  } else {
    best = coldFit(&iterations);
  }

  // Pack the hidden layer as float32 first, then solve the output layer for exactly the hidden
  // layer the receiver will evaluate, so the hidden weights' rounding costs no accuracy.
  for (int j = 0; j < hidden; ++j) {
    // W1 row j shares a_j evenly over the six (identical) inputs.
    const float share = static_cast<float>(best_theta_(2 * j) / kNetworkInputs);
    input_weight_share_(j) = static_cast<double>(share);
    theta_(2 * j) = kNetworkInputs * input_weight_share_(j);
    theta_(2 * j + 1) = static_cast<double>(static_cast<float>(best_theta_(2 * j + 1)));
  }
  fit_.cost(theta_);
  fit_.coefficients(&coefficients_);
  coefficients_.row(hidden) += target_mean_.transpose();

  EncodedTrajectory encoded = codec_internal::encodedHeader(plan, CodecKind::kNeuralNetwork);
  int index = 0;
  for (int j = 0; j < hidden; ++j) {
    for (int k = 0; k < kNetworkInputs; ++k) parameters_(index++) = input_weight_share_(j);
  }
  for (int j = 0; j < hidden; ++j) parameters_(index++) = theta_(2 * j + 1);
  for (int i = 0; i < kNetworkOutputs; ++i) {
    for (int j = 0; j < hidden; ++j) parameters_(index++) = coefficients_(j, i);
  }
  for (int i = 0; i < kNetworkOutputs; ++i) parameters_(index++) = coefficients_(hidden, i);
  encoded.payload.resize(static_cast<std::size_t>(parameters_.size()));
  for (Eigen::Index p = 0; p < parameters_.size(); ++p) {
    encoded.payload[static_cast<std::size_t>(p)] = static_cast<float>(parameters_(p));
  }
  encoded.normalisation.resize(kNetworkTrendFloats);
  for (int i = 0; i < kStateSize; ++i) {
    encoded.normalisation[i] = static_cast<float>(coefficients_(hidden + 1, i));
  }

  previous_theta_ = best_theta_;
  previous_stamp_ns_ = plan.stamp_ns;
  previous_duration_s_ = duration_s;
  has_previous_ = true;

  EncodeStats local_stats;
  codec_internal::finishEncode(plan, &encoded, &local_stats);
  local_stats.iterations = iterations;
  local_stats.used_fallback = used_fallback;
  local_stats.fit_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (stats != nullptr) *stats = local_stats;
  return encoded;
}

}  // namespace dnmpc
