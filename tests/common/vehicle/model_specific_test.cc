// What each shipped model promises beyond the common checks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/core/angles.h"
#include "common/vehicle/multirotor3d.h"
#include "common/vehicle/unicycle.h"
#include "common/vehicle/vehicle_registry.h"

namespace dnmpc {
namespace {

TEST(Unicycle, NeverMovesSidewaysInItsDynamics) {
  const auto vehicle = makeVehicle("unicycle", {}, 0.1);
  std::mt19937 rng(5u);
  std::uniform_real_distribution<double> any(-10.0, 10.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Vector4d x(any(rng), any(rng), any(rng), any(rng));
    const Eigen::Vector2d u(any(rng), any(rng));
    const Eigen::VectorXd xdot = vehicle->continuousDynamics(x, u);
    const Eigen::Vector2d lateral(-std::sin(x(2)), std::cos(x(2)));
    EXPECT_LT(std::abs(xdot.head<2>().dot(lateral)), 1e-12 * (1.0 + std::abs(x(3))));
  }
}

// A plant flown with random (projected) inputs: every step's displacement points between the
// step's first and last heading, as the chord of a path with no sideways slip must.
TEST(Unicycle, ThePlantsStepsFollowTheHeading) {
  const auto vehicle = makeVehicle("unicycle", {{"max_reverse_speed_mps", 0.2}}, 0.1);
  std::mt19937 rng(9u);
  std::uniform_real_distribution<double> any(-3.0, 3.0);
  Eigen::VectorXd x = Eigen::Vector4d(0.0, 0.0, 0.3, 0.2);
  int checked = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::VectorXd u = vehicle->feasibleInput(x, Eigen::Vector2d(any(rng), any(rng)));
    Eigen::VectorXd next = vehicle->step(x, u);
    next(3) = std::clamp(next(3), vehicle->stateBounds().lower(3), vehicle->stateBounds().upper(3));
    const Eigen::Vector2d chord = next.head<2>() - x.head<2>();
    if (chord.norm() > 1e-6 && x(3) * next(3) > 0.0) {
      const double direction = std::atan2(chord(1), chord(0)) + (x(3) < 0.0 ? kPi : 0.0);
      const double from_start = wrapAngle(direction - x(2));
      const double turn = next(2) - x(2);
      EXPECT_GE(from_start * (turn >= 0 ? 1.0 : -1.0), -1e-9) << "step " << k;
      EXPECT_LE(std::abs(from_start), std::abs(turn) + 1e-9) << "step " << k;
      ++checked;
    }
    x = next;
  }
  EXPECT_GT(checked, 1000);
}

TEST(Multirotor3d, ThePlantsThrustStaysInTheTiltConeAndTheThrustRange) {
  const auto vehicle = makeVehicle("multirotor3d", {{"max_tilt_rad", 0.4}}, 0.1);
  const double g = vehicle->parameters().get("gravity_mps2");
  const double f_min = vehicle->parameters().get("min_thrust_mps2");
  const double f_max = vehicle->parameters().get("max_thrust_mps2");
  std::mt19937 rng(11u);
  std::normal_distribution<double> wild(0.0, 25.0);
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector3d asked(wild(rng), wild(rng), wild(rng));
    const Eigen::VectorXd a = vehicle->feasibleInput(x, asked);
    const Eigen::Vector3d f(a(0), a(1), a(2) + g);
    EXPECT_GE(f(2), 0.0);
    EXPECT_LE(std::atan2(f.head<2>().norm(), f(2)), 0.4 + 1e-12) << asked.transpose();
    EXPECT_GE(f.norm(), f_min - 1e-12);
    EXPECT_LE(f.norm(), f_max + 1e-12);
  }
  // An input that is already feasible is applied as asked.
  const Eigen::Vector3d gentle(0.5, -0.3, 0.2);
  EXPECT_EQ(vehicle->feasibleInput(x, gentle), Eigen::VectorXd(gentle));
}

TEST(Multirotor3d, HoversWithZeroCommandedAcceleration) {
  const auto vehicle = makeVehicle("multirotor3d", {}, 0.1);
  const Eigen::VectorXd x = (Eigen::VectorXd(6) << 1, 2, 3, 0, 0, 0).finished();
  EXPECT_EQ(vehicle->step(x, Eigen::Vector3d::Zero()), x);
  const BoxBounds& rows = vehicle->pathConstraintBounds();
  const Eigen::VectorXd c = vehicle->pathConstraints(x, Eigen::Vector3d::Zero(), nullptr);
  EXPECT_TRUE((c.array() >= rows.lower.array()).all() && (c.array() <= rows.upper.array()).all());
}

}  // namespace
}  // namespace dnmpc

namespace dnmpc {
namespace {

// The worked example of docs/extending.md: a car's yaw rate is its speed times its curvature,
// so it cannot turn on the spot, and its curvature is bounded by the steering angle.
TEST(Bicycle, CannotTurnOnTheSpotAndSteersWithinItsLimit) {
  const auto vehicle = makeVehicle("bicycle", {{"wheelbase_m", 0.5}, {"max_steer_rad", 0.4}}, 0.1);
  const Eigen::Vector4d at_rest(1.0, 2.0, 0.3, 0.0);
  const Eigen::VectorXd xdot = vehicle->continuousDynamics(at_rest, Eigen::Vector2d(0.0, 1.5));
  EXPECT_EQ(xdot(2), 0.0);
  EXPECT_NEAR(vehicle->inputBounds().upper(1), std::tan(0.4) / 0.5, 1e-15);
  const Eigen::Vector4d moving(0.0, 0.0, 0.0, 0.8);
  EXPECT_NEAR(vehicle->continuousDynamics(moving, Eigen::Vector2d(0.0, 0.5))(2), 0.4, 1e-15);
}

}  // namespace
}  // namespace dnmpc
