#include "common/core/model_derivatives.h"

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

// The closed form against automatic differentiation through the step's own code, on vehicles
// and sample times other than the default, far from the linearisation points of a run.
TEST(ContractedStepHessian, ClosedFormEqualsSecondOrderAutomaticDifferentiation) {
  std::srand(7u);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    VehicleParameters parameters;
    const auto draw = [](double low, double high) {
      return low + (high - low) * 0.5 * (1.0 + Eigen::Matrix<double, 1, 1>::Random()(0));
    };
    parameters.mass_kg = draw(0.2, 20.0);
    parameters.yaw_inertia_kgm2 = draw(0.01, 2.0);
    parameters.linear_damping_nspm = draw(0.0, 3.0);
    parameters.yaw_damping_nmsprad = draw(0.0, 2.0);
    parameters.thruster_arm_m = draw(0.02, 1.0);
    const VehicleModel model(parameters, draw(0.01, 0.5));
    const State x = State::Random() * 10.0;
    const Input u = Input::Random() * 8.0;
    const State weights = State::Random() * 3.0;
    StateInputHessian closed_form;
    StateInputHessian reference;
    contractedStepHessian(model, x, u, weights, &closed_form);
    contractedStepHessianByDuals(model, x, u, weights, &reference);
    const double scale = std::max(1.0, reference.cwiseAbs().maxCoeff());
    const double difference = (closed_form - reference).cwiseAbs().maxCoeff() / scale;
    worst = std::max(worst, difference);
    ASSERT_LT(difference, 1e-12) << "trial " << trial << "\n" << closed_form << "\n\n"
                                 << reference;
  }
  RecordProperty("worst_relative_difference", std::to_string(worst));
}

}  // namespace
}  // namespace dnmpc
