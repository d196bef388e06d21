// The term-list controller with Ipopt in closed loop, for every shipped model: a single vehicle
// reaches its goal within its limits, and small crossings keep every pair outside R_min.
#include "common/nmpc/terms/model_controller.h"

#include <gtest/gtest.h>

#include "common/ipopt/ipopt_solver.h"
#include "common/nmpc/terms/crowd_flight.h"
#include "common/vehicle/vehicle_registry.h"

namespace dnmpc {
namespace {

SolverFactory ipopt() {
  return [] { return std::make_unique<IpoptSolver>(IpoptSettings{}); };
}

struct Leg {
  std::string model;
  Eigen::VectorXd start;  // state
  Eigen::VectorXd goal;   // position
  double speed_mps;
};

class SingleVehicle : public ::testing::TestWithParam<Leg> {};

// Starting at rest, facing away from the goal where the model has a heading.
TEST_P(SingleVehicle, ReachesItsGoalAndPlansWithinItsLimits) {
  const Leg& leg = GetParam();
  const auto vehicle = makeVehicle(leg.model, {}, 0.1);
  CrowdSettings settings;
  settings.duration_s = 40.0;
  settings.cruise_speed_mps = leg.speed_mps;
  const CrowdResult result = flyCrowd(*vehicle, {{leg.start, leg.goal}}, settings, ipopt());
  EXPECT_EQ(result.arrived, 1) << "ended at "
                               << vehicle->position(result.trajectories[0].rightCols(1)).transpose();
  EXPECT_EQ(result.fallbacks, 0);
  EXPECT_LT(result.max_input_violation, 1e-6);
  // The flown states stay within the model's state boxes.
  const Eigen::MatrixXd& t = result.trajectories[0];
  for (Eigen::Index k = 0; k < t.cols(); ++k) {
    EXPECT_TRUE((t.col(k).array() >= vehicle->stateBounds().lower.array() - 1e-9).all());
    EXPECT_TRUE((t.col(k).array() <= vehicle->stateBounds().upper.array() + 1e-9).all());
  }
}

INSTANTIATE_TEST_SUITE_P(
    ShippedModels, SingleVehicle,
    ::testing::Values(Leg{"unicycle", Eigen::Vector4d(0.0, 0.0, M_PI, 0.0), Eigen::Vector2d(3.0, 1.0), 0.4},
                      Leg{"multirotor3d", (Eigen::VectorXd(6) << 0, 0, 1, 0, 0, 0).finished(),
                          Eigen::Vector3d(6.0, -2.0, 3.0), 1.5},
                      Leg{"hovercraft", (Eigen::VectorXd(6) << 0, 0, 0, 0, M_PI / 2, 0).finished(),
                          Eigen::Vector2d(8.0, 3.0), 2.0}),
    [](const ::testing::TestParamInfo<Leg>& info) { return info.param.model; });

struct CrossingCase {
  std::string model;
  int agents;
  double radius_m;
  double speed_mps;
  unsigned seed;
};

class SmallCrossing : public ::testing::TestWithParam<CrossingCase> {};

// What the model benchmark reports at scale, on a few untuned seeds: no pair inside R_min, every
// agent at its goal.
TEST_P(SmallCrossing, KeepsEveryPairOutsideTheSafetyRadiusAndArrives) {
  const CrossingCase& c = GetParam();
  const auto vehicle = makeVehicle(c.model, {}, 0.1);
  CrowdSettings settings;
  settings.min_separation_m = 0.5;
  settings.cruise_speed_mps = c.speed_mps;
  settings.duration_s = 2.0 * c.radius_m / c.speed_mps + 20.0;
  settings.controller.separation_radius_m = settings.min_separation_m + 0.1;
  const std::vector<CrowdAgent> agents =
      randomCrossing(*vehicle, c.agents, c.radius_m, 3.0 * settings.min_separation_m, c.seed);
  const CrowdResult result = flyCrowd(*vehicle, agents, settings, ipopt());
  EXPECT_GE(result.min_separation_m, settings.min_separation_m);
  EXPECT_EQ(result.arrived, c.agents);
  EXPECT_LT(result.max_input_violation, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(ShippedModels, SmallCrossing,
                         ::testing::Values(CrossingCase{"unicycle", 4, 3.0, 0.4, 101},
                                           CrossingCase{"multirotor3d", 4, 4.0, 1.0, 202}),
                         [](const ::testing::TestParamInfo<CrossingCase>& info) {
                           return info.param.model;
                         });

}  // namespace
}  // namespace dnmpc

namespace dnmpc {
namespace {

// The paper's potential as a term, for a non-hovercraft model: on the same crossing it keeps the
// agents farther apart than no collision avoidance does. (Whether they then reach goals that lie
// close together is another matter: docs/vehicle-models.md.)
TEST(PotentialTerm, PushesACrossingApart) {
  const auto vehicle = makeVehicle("unicycle", {}, 0.1);
  CrowdSettings settings;
  settings.min_separation_m = 0.5;
  settings.duration_s = 35.0;
  const std::vector<CrowdAgent> agents = randomCrossing(*vehicle, 2, 3.0, 1.5, 7);
  const CrowdResult blind = flyCrowd(*vehicle, agents, settings, ipopt());
  settings.controller.potential_safety_radius_m = settings.min_separation_m;
  const CrowdResult repelled = flyCrowd(*vehicle, agents, settings, ipopt());
  EXPECT_LT(blind.min_separation_m, 0.5 * settings.min_separation_m) << "the crossing is head on";
  EXPECT_GT(repelled.min_separation_m, blind.min_separation_m + 0.5 * settings.min_separation_m);
  EXPECT_EQ(blind.arrived, 2);
  EXPECT_EQ(repelled.fallbacks, 0);
}

}  // namespace
}  // namespace dnmpc

namespace dnmpc {
namespace {

// A mixed fleet in the plane: a hovercraft, two unicycles and a bicycle cross through one
// another, each at its own speed, kept apart by the same separation half-spaces.
TEST(MixedFleet, AHovercraftUnicyclesAndABicycleCrossWithoutAPairInsideRmin) {
  const auto unicycle = makeVehicle("unicycle", {}, 0.1);
  const auto bicycle = makeVehicle("bicycle", {}, 0.1);
  const auto hovercraft = makeVehicle("hovercraft", {}, 0.1);
  CrowdSettings settings;
  settings.min_separation_m = 0.5;
  settings.duration_s = 45.0;
  settings.controller.separation_radius_m = 0.6;
  std::vector<CrowdAgent> agents = randomCrossing(*unicycle, 4, 4.0, 1.5, 31);
  // The same places, with other models' states: at rest, facing the goal.
  const auto restate = [](const Vehicle& model, CrowdAgent* a, double speed) {
    const Eigen::Vector2d start = a->start.head<2>();
    const Eigen::Vector2d towards = a->goal - start;
    a->start = model.cruise(start, std::atan2(towards(1), towards(0)), 0.0).state;
    a->vehicle = &model;
    a->cruise_speed_mps = speed;
  };
  restate(*hovercraft, &agents[0], 0.6);
  restate(*bicycle, &agents[3], 0.5);
  const CrowdResult result = flyCrowd(*unicycle, agents, settings, ipopt());
  EXPECT_GE(result.min_separation_m, settings.min_separation_m);
  EXPECT_EQ(result.arrived, 4);
  EXPECT_LT(result.max_input_violation, 1e-6);
}

TEST(MixedFleet, ModelsOfAnotherDimensionAreRefused) {
  const auto unicycle = makeVehicle("unicycle", {}, 0.1);
  const auto drone = makeVehicle("multirotor3d", {}, 0.1);
  std::vector<CrowdAgent> agents = randomCrossing(*unicycle, 2, 3.0, 1.5, 1);
  agents[1] = {drone->cruise(Eigen::Vector3d(0, 0, 2), 0.0, 0.0).state, Eigen::Vector3d(1, 1, 2),
               drone.get()};
  EXPECT_THROW(flyCrowd(*unicycle, agents, CrowdSettings{}, ipopt()), std::invalid_argument);
}

// A pillar on the straight line between start and goal, and a wall beside it: each model goes
// round on the route and arrives, never inside an obstacle, its plans within its limits.
class PastObstacles : public ::testing::TestWithParam<std::string> {};

TEST_P(PastObstacles, EveryModelGoesRoundThePillarAndArrives) {
  const auto vehicle = makeVehicle(GetParam(), {}, 0.1);
  const bool three_d = vehicle->positionDimension() == 3;
  Eigen::VectorXd from = Eigen::VectorXd::Zero(vehicle->positionDimension());
  Eigen::VectorXd to = from;
  from(0) = -4.0;
  to(0) = 4.0;
  to(1) = 0.3;
  if (three_d) from(2) = to(2) = 1.5;
  CrowdSettings settings;
  settings.duration_s = three_d ? 25.0 : 45.0;
  settings.cruise_speed_mps = three_d ? 1.0 : 0.4;
  Obstacle pillar = Obstacle::disc({0.0, 0.0}, 0.8);
  Obstacle wall = Obstacle::polygon({{-1.0, -2.5}, {1.0, -2.5}, {1.0, -2.0}, {-1.0, -2.0}});
  if (three_d) pillar.floor_m = wall.floor_m = 0.0, pillar.ceiling_m = wall.ceiling_m = 4.0;
  settings.controller.obstacles = {pillar, wall};
  const CrowdAgent agent{vehicle->cruise(from, 0.0, 0.0).state, to};
  const CrowdResult result = flyCrowd(*vehicle, {agent}, settings, ipopt());
  EXPECT_EQ(result.arrived, 1);
  EXPECT_EQ(result.obstacle_intrusions, 0);
  EXPECT_GE(result.min_obstacle_distance_m, 0.0);
  EXPECT_LT(result.max_input_violation, 1e-6);
  // It went round: somewhere beside the pillar, not through it.
  double widest = 0.0;
  for (Eigen::Index k = 0; k < result.trajectories[0].cols(); ++k) {
    const Eigen::VectorXd p = vehicle->position(result.trajectories[0].col(k));
    if (std::abs(p(0)) < 0.2) widest = std::max(widest, std::abs(p(1)));
  }
  EXPECT_GE(widest, 0.8);
}

INSTANTIATE_TEST_SUITE_P(ShippedModels, PastObstacles,
                         ::testing::Values("unicycle", "multirotor3d", "hovercraft"));

// Without the route the MPC alone stops in front of a pillar on its line (the local minimum
// route.h describes), and still never enters it.
TEST(PastObstacles, WithoutTheRouteAUnicycleStopsInFrontOfThePillar) {
  const auto vehicle = makeVehicle("unicycle", {}, 0.1);
  CrowdSettings settings;
  settings.duration_s = 45.0;
  settings.route_clearance_m = -1.0;
  settings.controller.obstacles = {Obstacle::disc({0.0, 0.0}, 0.8)};
  const CrowdAgent agent{vehicle->cruise(Eigen::Vector2d(-4.0, 0.0), 0.0, 0.0).state,
                         Eigen::Vector2d(4.0, 0.0)};
  const CrowdResult result = flyCrowd(*vehicle, {agent}, settings, ipopt());
  EXPECT_EQ(result.arrived, 0);
  EXPECT_EQ(result.obstacle_intrusions, 0);
}

}  // namespace
}  // namespace dnmpc
