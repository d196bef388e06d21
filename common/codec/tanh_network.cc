#include "common/codec/tanh_network.h"

#include <cassert>
#include <cmath>

namespace dnmpc {

int TanhNetwork::parameterCount(int hidden_neurons) {
  return hidden_neurons * kNetworkInputs + hidden_neurons + kNetworkOutputs * hidden_neurons +
         kNetworkOutputs;
}

int TanhNetwork::hiddenNeuronsForParameterCount(int parameter_count) {
  const int per_neuron = kNetworkInputs + 1 + kNetworkOutputs;
  const int remainder = parameter_count - kNetworkOutputs;
  if (remainder <= 0 || remainder % per_neuron != 0) return 0;
  const int hidden = remainder / per_neuron;
  return hidden <= kMaxHiddenNeurons ? hidden : 0;
}

TanhNetwork::TanhNetwork(int hidden_neurons)
    : input_weights_(Eigen::MatrixXd::Zero(hidden_neurons, kNetworkInputs)),
      hidden_bias_(Eigen::VectorXd::Zero(hidden_neurons)),
      output_weights_(OutputWeights::Zero(kNetworkOutputs, hidden_neurons)),
      input_weight_sums_(Eigen::VectorXd::Zero(hidden_neurons)) {
  assert(hidden_neurons >= 1 && hidden_neurons <= kMaxHiddenNeurons);
}

void TanhNetwork::setParameters(const Eigen::Ref<const Eigen::VectorXd>& parameters) {
  const int hidden = hiddenNeurons();
  assert(parameters.size() == parameterCount(hidden));
  int index = 0;
  for (int j = 0; j < hidden; ++j) {
    for (int k = 0; k < kNetworkInputs; ++k) input_weights_(j, k) = parameters(index++);
  }
  for (int j = 0; j < hidden; ++j) hidden_bias_(j) = parameters(index++);
  for (int i = 0; i < kNetworkOutputs; ++i) {
    for (int j = 0; j < hidden; ++j) output_weights_(i, j) = parameters(index++);
  }
  for (int i = 0; i < kNetworkOutputs; ++i) output_bias_(i) = parameters(index++);
  input_weight_sums_ = input_weights_.rowwise().sum();
}

void TanhNetwork::getParameters(Eigen::Ref<Eigen::VectorXd> parameters) const {
  const int hidden = hiddenNeurons();
  assert(parameters.size() == parameterCount(hidden));
  int index = 0;
  for (int j = 0; j < hidden; ++j) {
    for (int k = 0; k < kNetworkInputs; ++k) parameters(index++) = input_weights_(j, k);
  }
  for (int j = 0; j < hidden; ++j) parameters(index++) = hidden_bias_(j);
  for (int i = 0; i < kNetworkOutputs; ++i) {
    for (int j = 0; j < hidden; ++j) parameters(index++) = output_weights_(i, j);
  }
  for (int i = 0; i < kNetworkOutputs; ++i) parameters(index++) = output_bias_(i);
}

State TanhNetwork::evaluate(double tau) const {
  State output = output_bias_;
  for (int j = 0; j < hiddenNeurons(); ++j) {
    const double activation = std::tanh(input_weight_sums_(j) * tau + hidden_bias_(j));
    output += activation * output_weights_.col(j);
  }
  return output;
}

void TanhNetwork::parameterJacobian(double tau, Eigen::Ref<Eigen::MatrixXd> jacobian) const {
  const int hidden = hiddenNeurons();
  assert(jacobian.rows() == kNetworkOutputs && jacobian.cols() == parameterCount(hidden));
  jacobian.setZero();
  const int hidden_bias_offset = hidden * kNetworkInputs;
  const int output_weight_offset = hidden_bias_offset + hidden;
  const int output_bias_offset = output_weight_offset + kNetworkOutputs * hidden;
  for (int j = 0; j < hidden; ++j) {
    const double activation = std::tanh(input_weight_sums_(j) * tau + hidden_bias_(j));
    const double slope = 1.0 - activation * activation;
    // dy/db1_j = W2(:, j) tanh'; every input of neuron j sees the same tau.
    jacobian.col(hidden_bias_offset + j) = slope * output_weights_.col(j);
    for (int k = 0; k < kNetworkInputs; ++k) {
      jacobian.col(j * kNetworkInputs + k) = (slope * tau) * output_weights_.col(j);
    }
    for (int i = 0; i < kNetworkOutputs; ++i) {
      jacobian(i, output_weight_offset + i * hidden + j) = activation;
    }
  }
  for (int i = 0; i < kNetworkOutputs; ++i) jacobian(i, output_bias_offset + i) = 1.0;
}

}  // namespace dnmpc
