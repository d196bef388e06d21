// The paper's trajectory network: n = 6 inputs, H tanh hidden neurons, 6 linear outputs,
//   y(tau) = W2 tanh(W1 col(tau, ..., tau) + b1) + b2,
// whose inputs are the same normalised time stacked 6 times (the paper's tau = col(t, ..., t)).
// With H = 6 it has 6x6 + 6 + 6x6 + 6 = 84 weights and biases.
//
// Parameter order (the NN codec's payload): W1 row-major (H x 6), b1 (H), W2 row-major (6 x H),
// b2 (6).
#pragma once

#include <Eigen/Core>

#include "common/core/types.h"

namespace dnmpc {

inline constexpr int kNetworkInputs = kStateSize;
inline constexpr int kNetworkOutputs = kStateSize;
// Largest hidden layer a packet may describe (keeps decoding bounded).
inline constexpr int kMaxHiddenNeurons = 64;

class TanhNetwork {
 public:
  using OutputWeights = Eigen::Matrix<double, kNetworkOutputs, Eigen::Dynamic>;

  // 13 H + 6: the floats of a network with H hidden neurons.
  static int parameterCount(int hidden_neurons);
  // Inverse of parameterCount; 0 when no H in 1..kMaxHiddenNeurons gives parameter_count.
  static int hiddenNeuronsForParameterCount(int parameter_count);

  // A network with all weights zero. Asserts 1 <= hidden_neurons <= kMaxHiddenNeurons.
  explicit TanhNetwork(int hidden_neurons = 6);

  int hiddenNeurons() const { return static_cast<int>(hidden_bias_.size()); }

  // Reads/writes all parameters in payload order; the size must be parameterCount(H).
  void setParameters(const Eigen::Ref<const Eigen::VectorXd>& parameters);
  void getParameters(Eigen::Ref<Eigen::VectorXd> parameters) const;

  const Eigen::MatrixXd& inputWeights() const { return input_weights_; }  // W1, H x 6
  const Eigen::VectorXd& hiddenBias() const { return hidden_bias_; }      // b1
  const OutputWeights& outputWeights() const { return output_weights_; }  // W2, 6 x H
  const State& outputBias() const { return output_bias_; }                // b2

  // y(tau) with every input equal to tau. Allocates nothing.
  State evaluate(double tau) const;
  // d y(tau) / d parameters, 6 x parameterCount(H), columns in payload order.
  void parameterJacobian(double tau, Eigen::Ref<Eigen::MatrixXd> jacobian) const;

 private:
  Eigen::MatrixXd input_weights_;
  Eigen::VectorXd hidden_bias_;
  OutputWeights output_weights_;
  State output_bias_ = State::Zero();
  // Row sums of W1: with equal inputs, W1 col(tau, ..., tau) = tau * rowsum(W1).
  Eigen::VectorXd input_weight_sums_;
};

}  // namespace dnmpc
