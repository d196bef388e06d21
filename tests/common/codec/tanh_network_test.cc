#include "common/codec/tanh_network.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/finite_difference.h"

namespace dnmpc {
namespace {

Eigen::VectorXd randomParameters(int hidden, unsigned seed) {
  std::srand(seed);
  return Eigen::VectorXd::Random(TanhNetwork::parameterCount(hidden)) * 1.5;
}

TEST(TanhNetworkTest, PaperNetworkHas84Parameters) {
  EXPECT_EQ(TanhNetwork::parameterCount(6), 84);
  EXPECT_EQ(TanhNetwork::hiddenNeuronsForParameterCount(84), 6);
  for (int hidden = 1; hidden <= kMaxHiddenNeurons; ++hidden) {
    EXPECT_EQ(TanhNetwork::hiddenNeuronsForParameterCount(TanhNetwork::parameterCount(hidden)),
              hidden);
  }
  for (int bad : {-13, 0, 6, 7, 18, 83, 85, TanhNetwork::parameterCount(kMaxHiddenNeurons + 1)}) {
    EXPECT_EQ(TanhNetwork::hiddenNeuronsForParameterCount(bad), 0) << bad;
  }
}

TEST(TanhNetworkTest, EvaluateIsThePapersNetworkWithStackedTime) {
  const int hidden = 6;
  TanhNetwork network(hidden);
  const Eigen::VectorXd parameters = randomParameters(hidden, 3);
  network.setParameters(parameters);
  Eigen::VectorXd round_trip(parameters.size());
  network.getParameters(round_trip);
  EXPECT_EQ(round_trip, parameters);
  for (double tau : {-1.0, -0.3, 0.0, 0.45, 1.0}) {
    // tau = col(t, ..., t): the paper's 6 identical inputs.
    const Eigen::Matrix<double, kNetworkInputs, 1> inputs =
        Eigen::Matrix<double, kNetworkInputs, 1>::Constant(tau);
    const Eigen::VectorXd hidden_activation =
        (network.inputWeights() * inputs + network.hiddenBias()).array().tanh().matrix();
    const State expected = network.outputWeights() * hidden_activation + network.outputBias();
    EXPECT_LT((network.evaluate(tau) - expected).cwiseAbs().maxCoeff(), 1e-12) << tau;
  }
}

TEST(TanhNetworkTest, ParameterJacobianMatchesFiniteDifferences) {
  for (int hidden : {1, 6, 9}) {
    const Eigen::VectorXd parameters = randomParameters(hidden, 10u + hidden);
    TanhNetwork network(hidden);
    network.setParameters(parameters);
    for (double tau : {-1.0, -0.2, 0.7}) {
      Eigen::MatrixXd jacobian(kNetworkOutputs, TanhNetwork::parameterCount(hidden));
      network.parameterJacobian(tau, jacobian);
      const auto outputs = [&](const Eigen::VectorXd& p) -> Eigen::VectorXd {
        TanhNetwork perturbed(hidden);
        perturbed.setParameters(p);
        return perturbed.evaluate(tau);
      };
      const Eigen::MatrixXd numeric = testing::numericalJacobian(outputs, parameters);
      EXPECT_LT((numeric - jacobian).cwiseAbs().maxCoeff(), 1e-8)
          << "hidden " << hidden << " tau " << tau;
    }
  }
}

}  // namespace
}  // namespace dnmpc
