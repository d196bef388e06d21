#include "common/terminal/cruise_linearization.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "tests/support/finite_difference.h"

namespace dnmpc {
namespace {

const VehicleModel& model() {
  static const VehicleModel instance(VehicleParameters{}, 0.1);
  return instance;
}

TEST(CruiseLinearization, JacobiansMatchFiniteDifferencesOfTheStep) {
  for (double speed_mps : {0.5, 3.0, 20.0}) {
    const CruiseLinearization cruise = linearizeAtCruise(model(), speed_mps);
    EXPECT_DOUBLE_EQ(cruise.cruise_state(kVx), speed_mps);
    EXPECT_EQ(cruise.cruise_input, model().cruiseInput(speed_mps));
    const auto step = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
      return model().step(z.head<kStateSize>(), z.tail<kInputSize>());
    };
    Eigen::VectorXd point(kStateSize + kInputSize);
    point << cruise.cruise_state, cruise.cruise_input;
    const Eigen::MatrixXd numeric = testing::numericalJacobian(step, point);
    EXPECT_LT((numeric.leftCols(kStateSize) - cruise.A).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT((numeric.rightCols(kInputSize) - cruise.B).cwiseAbs().maxCoeff(), 1e-8);
  }
}

// The error dynamics relative to a reference moving at v0 are the same at every time: the
// linearisation holds about x_ref(t) for any t (translation invariance).
TEST(CruiseLinearization, DescribesTheErrorDynamicsAtAnyReferenceTime) {
  const double speed_mps = 3.0;
  const CruiseLinearization cruise = linearizeAtCruise(model(), speed_mps);
  State reference = cruise.cruise_state;
  for (int k = 0; k < 37; ++k) reference = model().step(reference, cruise.cruise_input);
  EXPECT_NEAR(reference(kX), 37 * 0.1 * speed_mps, 1e-9);
  State error;
  error << 0.3, -0.2, 0.1, 0.05, 0.02, -0.01;
  const double scale = 1e-4;
  const Input deviation(0.01, -0.02);
  const State next_error =
      model().step(reference + scale * error, cruise.cruise_input + scale * deviation) -
      model().step(reference, cruise.cruise_input);
  const State linear = scale * (cruise.A * error + cruise.B * deviation);
  EXPECT_LT((next_error - linear).norm(), 1e-3 * linear.norm());
}

TEST(CruiseLinearization, RestIsRejectedAsUncontrollable) {
  EXPECT_THROW(linearizeAtCruise(model(), 0.0), std::invalid_argument);
  EXPECT_THROW(linearizeAtCruise(model(), -2.0), std::invalid_argument);
  // At rest the Jacobians exist but sideways motion is lost: rank 4 of 6.
  StateMatrix A;
  InputMatrix B;
  model().step(State::Zero(), Input::Zero(), &A, &B);
  EXPECT_EQ(controllabilityRank(A, B), 4);
  const CruiseLinearization cruise = linearizeAtCruise(model(), 3.0);
  EXPECT_EQ(controllabilityRank(cruise.A, cruise.B), 6);
}

}  // namespace
}  // namespace dnmpc
