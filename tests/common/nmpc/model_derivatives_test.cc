#include "common/nmpc/model_derivatives.h"

#include <gtest/gtest.h>

#include "tests/support/finite_difference.h"

namespace dnmpc {
namespace {

TEST(ContractedStepHessian, MatchesFiniteDifferencesOfTheAnalyticJacobian) {
  const VehicleModel model(VehicleParameters{}, 0.1);
  for (int seed = 0; seed < 5; ++seed) {
    std::srand(100u + static_cast<unsigned>(seed));
    State x = State::Random() * 4.0;
    const Input u = Input::Random() * 6.0;
    const State weights = State::Random();
    StateInputHessian hessian;
    contractedStepHessian(model, x, u, weights, &hessian);
    // Gradient of weights' F(z) is [A B]' weights, from the analytic Jacobians.
    const auto gradient = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
      StateMatrix a;
      InputMatrix b;
      model.step(z.head<kStateSize>(), z.tail<kInputSize>(), &a, &b);
      Eigen::VectorXd g(kStateSize + kInputSize);
      g << a.transpose() * weights, b.transpose() * weights;
      return g;
    };
    Eigen::VectorXd z(kStateSize + kInputSize);
    z << x, u;
    const Eigen::MatrixXd numeric = testing::numericalHessian(gradient, z);
    EXPECT_LT((numeric - hessian).cwiseAbs().maxCoeff(), 1e-6) << "seed " << seed;
    // Positions and velocities enter linearly: their rows are structurally zero.
    EXPECT_LT(numeric.topRows<4>().cwiseAbs().maxCoeff(), 1e-6);
  }
}

}  // namespace
}  // namespace dnmpc
