#include "common/core/vehicle_model.h"

#include <gtest/gtest.h>

#include "tests/support/finite_difference.h"

namespace dnmpc {
namespace {

constexpr double kSampleTime = 0.1;

Eigen::VectorXd stackStateInput(const State& x, const Input& u) {
  Eigen::VectorXd z(kStateSize + kInputSize);
  z << x, u;
  return z;
}

class VehicleModelTest : public ::testing::TestWithParam<int> {
 protected:
  VehicleModel model_{VehicleParameters{}, kSampleTime};

  // A reproducible state/input pair away from any symmetry.
  void pointFor(int seed, State* x, Input* u) const {
    std::srand(static_cast<unsigned>(seed) + 1u);
    *x = State::Random() * 3.0;
    (*x)(kTheta) = 2.0 * static_cast<double>(seed) - 3.0;
    *u = Input::Random() * 6.0;
  }
};

TEST_P(VehicleModelTest, ContinuousJacobiansMatchFiniteDifferences) {
  State x;
  Input u;
  pointFor(GetParam(), &x, &u);
  StateMatrix dfdx;
  InputMatrix dfdu;
  model_.continuousJacobians(x, u, &dfdx, &dfdu);
  const auto f = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
    return model_.continuousDynamics(z.head<kStateSize>(), z.tail<kInputSize>());
  };
  const Eigen::MatrixXd numeric = testing::numericalJacobian(f, stackStateInput(x, u));
  EXPECT_LT((numeric.leftCols(kStateSize) - dfdx).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((numeric.rightCols(kInputSize) - dfdu).cwiseAbs().maxCoeff(), 1e-7);
}

TEST_P(VehicleModelTest, DiscreteJacobiansMatchFiniteDifferences) {
  State x;
  Input u;
  pointFor(GetParam(), &x, &u);
  StateMatrix dFdx;
  InputMatrix dFdu;
  const State next = model_.step(x, u, &dFdx, &dFdu);
  EXPECT_LT((next - model_.step(x, u)).norm(), 1e-14);
  const auto f = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
    return model_.step(z.head<kStateSize>(), z.tail<kInputSize>());
  };
  const Eigen::MatrixXd numeric = testing::numericalJacobian(f, stackStateInput(x, u));
  EXPECT_LT((numeric.leftCols(kStateSize) - dFdx).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((numeric.rightCols(kInputSize) - dFdu).cwiseAbs().maxCoeff(), 1e-7);
}

INSTANTIATE_TEST_SUITE_P(SeveralPoints, VehicleModelTest, ::testing::Range(0, 4));

TEST(VehicleModel, CoastingVehicleSlowsDown) {
  const VehicleModel model(VehicleParameters{}, kSampleTime);
  State x = State::Zero();
  x(kVx) = 4.0;
  x(kVy) = -2.0;
  x(kOmega) = 0.5;
  double previous_speed = std::hypot(x(kVx), x(kVy));
  double previous_yaw_rate = x(kOmega);
  for (int k = 0; k < 50; ++k) {
    x = model.step(x, Input::Zero());
    const double speed = std::hypot(x(kVx), x(kVy));
    EXPECT_LT(speed, previous_speed);
    EXPECT_LT(x(kOmega), previous_yaw_rate);
    EXPECT_GT(x(kOmega), 0.0);
    previous_speed = speed;
    previous_yaw_rate = x(kOmega);
  }
  // Exponential decay with time constant m / mu1 for the speed.
  const VehicleParameters p;
  const double expected = std::hypot(4.0, 2.0) * std::exp(-p.linear_damping_nspm / p.mass_kg * 5.0);
  EXPECT_NEAR(previous_speed, expected, 1e-4 * expected);
}

// Latency compensation's prediction: one step of T is step(), none is the state, and any
// length follows the exact straight-line flow (m v' = 2 u - mu1 v from rest).
TEST(VehicleModel, PredictionOverAnyDurationFollowsTheFlow) {
  const VehicleModel model(VehicleParameters{}, kSampleTime);
  const VehicleParameters p;
  State x = State::Zero();
  x(kVx) = 1.0;
  x(kOmega) = 0.3;
  const Input u(1.2, 0.8);
  EXPECT_EQ(model.predict(x, u, kSampleTime), model.step(x, u));
  EXPECT_EQ(model.predict(x, u, 0.0), x);
  EXPECT_EQ(model.predict(x, u, -0.1), x);
  for (double duration_s : {0.013, 0.05, 0.25, 1.7}) {
    const State straight = model.predict(State::Zero(), Input(1.0, 1.0), duration_s);
    const double expected = 2.0 / p.linear_damping_nspm *
                            (1.0 - std::exp(-p.linear_damping_nspm * duration_s / p.mass_kg));
    EXPECT_NEAR(straight(kVx), expected, 1e-6) << duration_s;
    EXPECT_NEAR(straight(kVy), 0.0, 1e-12) << duration_s;
  }
}

TEST(VehicleModel, StrongerRightThrusterTurnsLeft) {
  const VehicleModel model(VehicleParameters{}, kSampleTime);
  State x = State::Zero();
  x(kVx) = 3.0;
  for (int k = 0; k < 20; ++k) x = model.step(x, Input(2.0, 1.0));
  EXPECT_GT(x(kOmega), 0.0);  // counter-clockwise yaw rate
  EXPECT_GT(x(kTheta), 0.0);
  EXPECT_GT(x(kY), 0.0);      // drifts to the left of the initial heading
  State y = State::Zero();
  y(kVx) = 3.0;
  for (int k = 0; k < 20; ++k) y = model.step(y, Input(1.0, 2.0));
  EXPECT_LT(y(kOmega), 0.0);
  EXPECT_LT(y(kY), 0.0);
}

TEST(VehicleModel, DefaultsGiveThePaperTopSpeedAndAnActiveYawBound) {
  const VehicleModel model(VehicleParameters{}, kSampleTime);
  EXPECT_NEAR(model.steadySpeed(6.0), 40.0, 1e-12);
  const VehicleParameters p;
  const double top_yaw_rate = 12.0 * p.thruster_arm_m / p.yaw_damping_nmsprad;
  EXPECT_GT(top_yaw_rate, 1.0);
  // The cruise input holds speed.
  State x = State::Zero();
  x(kVx) = 3.0;
  for (int k = 0; k < 10; ++k) x = model.step(x, model.cruiseInput(3.0));
  EXPECT_NEAR(x(kVx), 3.0, 1e-12);
}

TEST(VehicleModel, RejectsNonPositiveParameters) {
  VehicleParameters p;
  p.mass_kg = 0.0;
  EXPECT_THROW(VehicleModel(p, kSampleTime), std::invalid_argument);
  EXPECT_THROW(VehicleModel(VehicleParameters{}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace dnmpc
