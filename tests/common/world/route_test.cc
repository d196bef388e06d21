#include "common/world/route.h"

#include <gtest/gtest.h>

#include <random>

namespace dnmpc {
namespace {

double lengthOf(const std::vector<Eigen::Vector2d>& route) {
  double total = 0.0;
  for (std::size_t i = 1; i < route.size(); ++i) total += (route[i] - route[i - 1]).norm();
  return total;
}

// The route's points, and points along its legs, are at least the clearance from every
// obstacle (up to the rounding of the grown corners' tolerance).
void expectClear(const std::vector<Obstacle>& obstacles, const std::vector<Eigen::Vector2d>& route,
                 double clearance) {
  for (std::size_t i = 1; i < route.size(); ++i) {
    for (int s = 0; s <= 50; ++s) {
      const Eigen::Vector2d p = route[i - 1] + (route[i] - route[i - 1]) * (s / 50.0);
      for (const Obstacle& o : obstacles) {
        ASSERT_GE(signedDistance(o, Eigen::VectorXd(p)), clearance - 1e-6) << p.transpose();
      }
    }
  }
}

TEST(RouteTest, AClearLineIsTheRoute) {
  const std::vector<Obstacle> obstacles{Obstacle::disc({0.0, 3.0}, 1.0)};
  const auto route = routeAround(obstacles, {-5.0, 0.0}, {5.0, 0.0}, 0.5);
  ASSERT_EQ(route.size(), 2u);
}

TEST(RouteTest, GoesRoundADiscOnTheLineNearlyAsShortAsTheExactDetour) {
  const std::vector<Obstacle> obstacles{Obstacle::disc({0.0, 0.0}, 1.0)};
  const auto route = routeAround(obstacles, {-5.0, 0.0}, {5.0, 0.0}, 0.5);
  ASSERT_GT(route.size(), 2u);
  expectClear(obstacles, route, 0.5);
  // The exact shortest path round a disc of 1.5: two tangents and an arc.
  const double r = 1.5, d = 5.0;
  const double tangent = std::sqrt(d * d - r * r);
  const double arc = r * (M_PI - 2.0 * std::acos(r / d));
  const double exact = 2.0 * tangent + arc;
  EXPECT_GE(lengthOf(route), exact - 1e-9);
  EXPECT_LE(lengthOf(route), exact * 1.01);  // the 16-gon's corners cost under 1 %
}

TEST(RouteTest, RandomFieldsOfObstaclesAreCrossedClearOfEveryOne) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-6.0, 6.0), size(0.3, 1.2);
  int checked = 0, detoured = 0;
  for (int field = 0; field < 40; ++field) {
    std::vector<Obstacle> obstacles;
    for (int i = 0; i < 5; ++i) {
      const Eigen::Vector2d c(u(rng), u(rng));
      if (i % 2 == 0) {
        obstacles.push_back(Obstacle::disc(c, size(rng)));
      } else {
        const double r = size(rng);
        obstacles.push_back(Obstacle::polygon({c + Eigen::Vector2d(r, 0), c + Eigen::Vector2d(0, r),
                                               c + Eigen::Vector2d(-r, -0.5 * r)}));
      }
    }
    const Eigen::Vector2d from(-9.0, u(rng)), to(9.0, u(rng));
    const auto route = routeAround(obstacles, from, to, 0.3);
    EXPECT_EQ(route.front(), from);
    EXPECT_EQ(route.back(), to);
    EXPECT_GE(lengthOf(route), (to - from).norm() - 1e-9);
    // Where the grown footprints leave a way through (they may close one off), it is clear.
    bool blocked = false;  // the straight line enters a grown footprint
    for (const Obstacle& o : obstacles) {
      blocked = blocked || segmentEntersPolygon(from, to, inflatedFootprint(o, 0.3));
    }
    const bool closed = route.size() == 2 && blocked;  // no way round: the straight fallback
    if (!closed) {
      expectClear(obstacles, route, 0.3);
      ++checked;
      detoured += route.size() > 2 ? 1 : 0;
    }
  }
  // The fields exercise the search: most are crossed, many of them round something.
  EXPECT_GT(checked, 20);
  EXPECT_GT(detoured, 10);
}

// A goal within the clearance of an obstacle (but outside it): the route goes round to the
// goal's side and comes in straight from there, never through the obstacle.
TEST(RouteTest, AGoalInsideTheGrownFootprintIsReachedFromItsOwnSide) {
  const std::vector<Obstacle> obstacles{Obstacle::disc({0.0, 0.0}, 1.0)};
  const auto route = routeAround(obstacles, {-5.0, 0.1}, {1.2, 0.0}, 0.5);
  EXPECT_EQ(route.back(), Eigen::Vector2d(1.2, 0.0));
  ASSERT_GT(route.size(), 3u);
  EXPECT_GT(route[route.size() - 2].x(), 1.5);  // the last leg comes in from outside, x > 1.5
  expectClear(obstacles, {route.begin(), route.end() - 1}, 0.5);
  for (int s = 0; s <= 50; ++s) {
    const Eigen::Vector2d p = route[route.size() - 2] + (route.back() - route[route.size() - 2]) * (s / 50.0);
    EXPECT_GT(signedDistance(obstacles[0], Eigen::VectorXd(p)), 0.0);
  }
}

TEST(RouteTest, TheSegmentTestCountsOnlyTheInterior) {
  const std::vector<Eigen::Vector2d> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_TRUE(segmentEntersPolygon({-1, 0.5}, {2, 0.5}, square));
  EXPECT_FALSE(segmentEntersPolygon({-1, 0.0}, {2, 0.0}, square));   // along an edge
  EXPECT_FALSE(segmentEntersPolygon({-1, -1}, {0, 0}, square));      // to a corner
  EXPECT_FALSE(segmentEntersPolygon({-1, 1.5}, {2, 1.5}, square));   // past it
  EXPECT_TRUE(segmentEntersPolygon({0.5, 0.5}, {0.6, 0.6}, square)); // wholly inside
}

}  // namespace
}  // namespace dnmpc
