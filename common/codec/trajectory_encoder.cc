#include "common/codec/trajectory_encoder.h"

#include <stdexcept>

#include "common/codec/chebyshev_encoder.h"
#include "common/codec/neural_network_encoder.h"
#include "common/codec/raw_encoder.h"
#include "common/codec/tanh_network.h"

namespace dnmpc {

std::unique_ptr<TrajectoryEncoder> makeEncoder(const CodecSettings& settings) {
  if (settings.kind == "nn") {
    NeuralNetworkEncoderOptions options;
    options.hidden_neurons = settings.nn_hidden_neurons;
    options.max_iterations = settings.nn_max_iterations;
    // Cold fits start far from the optimum: give each a multiple of the warm budget.
    options.fallback_iterations = 4 * settings.nn_max_iterations;
    return std::make_unique<NeuralNetworkEncoder>(options);
  }
  if (settings.kind == "chebyshev") {
    return std::make_unique<ChebyshevEncoder>(settings.chebyshev_coefficients);
  }
  if (settings.kind == "raw") return std::make_unique<RawEncoder>();
  throw std::invalid_argument("codec.kind must be \"nn\", \"chebyshev\" or \"raw\", got \"" +
                              settings.kind + "\"");
}

int payloadFloats(const CodecSettings& settings, int prediction_steps) {
  if (settings.kind == "nn") return TanhNetwork::parameterCount(settings.nn_hidden_neurons);
  if (settings.kind == "chebyshev") return kStateSize * settings.chebyshev_coefficients;
  if (settings.kind == "raw") return kStateSize * (prediction_steps + 1);
  throw std::invalid_argument("codec.kind must be \"nn\", \"chebyshev\" or \"raw\", got \"" +
                              settings.kind + "\"");
}

std::string codecName(CodecKind kind) {
  switch (kind) {
    case CodecKind::kNeuralNetwork:
      return "nn";
    case CodecKind::kChebyshev:
      return "chebyshev";
    case CodecKind::kRaw:
      return "raw";
  }
  return "unknown";
}

}  // namespace dnmpc
