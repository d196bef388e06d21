#include "common/nmpc/terms/line_reference.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/vehicle/vehicle_registry.h"

namespace dnmpc {
namespace {

TEST(LineReference, RunsFromTheNearestPointOfTheLegAtCruiseSpeedAndHoldsAtItsEnd) {
  const auto vehicle = makeVehicle("unicycle", {}, 0.1);
  const Eigen::Vector2d from(0.0, 0.0), to(1.0, 0.0);
  // Beside the leg at x = 0.3, facing along it.
  const Eigen::Vector4d state(0.3, 0.2, 0.0, 0.0);
  const ModelReference r = lineReference(*vehicle, from, to, 0.5, state, 20);
  EXPECT_NEAR(r.states(0, 0), 0.3, 1e-12);
  EXPECT_NEAR(r.states(1, 0), 0.0, 1e-12);
  EXPECT_NEAR(r.states(0, 4), 0.3 + 0.5 * 0.4, 1e-12);
  EXPECT_NEAR(r.states(3, 4), 0.5, 1e-12);  // cruise speed on the way
  EXPECT_NEAR(r.states(0, 20), 1.0, 1e-12);  // held at the end, at rest
  EXPECT_NEAR(r.states(3, 20), 0.0, 1e-12);
}

// A heading state that has turned twice around keeps its turns: the reference heading is the
// leg's plus the same whole turns, so the cost never asks for a spin back.
TEST(LineReference, TakesTheLegsHeadingToTheVehiclesTurn) {
  const auto vehicle = makeVehicle("unicycle", {}, 0.1);
  const Eigen::Vector2d from(0.0, 0.0), to(0.0, 5.0);
  const double turned = 4.0 * M_PI + 1.4;
  const ModelReference r = lineReference(*vehicle, from, to, 0.5, Eigen::Vector4d(0, 1, turned, 0.2), 10);
  for (int k = 0; k <= 10; ++k) EXPECT_NEAR(r.states(2, k), 4.0 * M_PI + M_PI / 2, 1e-12);
}

}  // namespace
}  // namespace dnmpc
