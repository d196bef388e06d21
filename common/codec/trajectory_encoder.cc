#include "common/codec/trajectory_encoder.h"

#include <stdexcept>
#include <string>

#include "common/codec/chebyshev_encoder.h"
#include "common/codec/neural_network_encoder.h"
#include "common/codec/raw_encoder.h"
#include "common/codec/tanh_network.h"

namespace dnmpc {

std::unique_ptr<TrajectoryEncoder> makeEncoder(const CodecSettings& settings) {
  switch (settings.kind) {
    case CodecKind::kNeuralNetwork: {
      NeuralNetworkEncoderOptions options;
      options.hidden_neurons = settings.nn_hidden_neurons;
      options.max_iterations = settings.nn_max_iterations;
      // Cold fits start far from the optimum: give each a multiple of the warm budget.
      options.fallback_iterations = 4 * settings.nn_max_iterations;
      return std::make_unique<NeuralNetworkEncoder>(options);
    }
    case CodecKind::kChebyshev:
      return std::make_unique<ChebyshevEncoder>(settings.chebyshev_coefficients);
    case CodecKind::kRaw:
      return std::make_unique<RawEncoder>();
  }
  throw std::invalid_argument("codec.kind: not a codec (" +
                              std::to_string(static_cast<int>(settings.kind)) + ")");
}

int payloadFloats(const CodecSettings& settings, int prediction_steps) {
  switch (settings.kind) {
    case CodecKind::kNeuralNetwork:
      return TanhNetwork::parameterCount(settings.nn_hidden_neurons);
    case CodecKind::kChebyshev:
      return kStateSize * settings.chebyshev_coefficients;
    case CodecKind::kRaw:
      return kStateSize * (prediction_steps + 1);
  }
  throw std::invalid_argument("codec.kind: not a codec (" +
                              std::to_string(static_cast<int>(settings.kind)) + ")");
}

}  // namespace dnmpc
