#include "common/world/obstacles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dnmpc {
namespace {

Obstacle square(double half, bool clockwise = false) {
  std::vector<Eigen::Vector2d> c{{-half, -half}, {half, -half}, {half, half}, {-half, half}};
  if (clockwise) std::reverse(c.begin(), c.end());
  return Obstacle::polygon(c);
}

Obstacle hexagon(const Eigen::Vector2d& centre, double radius) {
  std::vector<Eigen::Vector2d> c;
  for (int i = 0; i < 6; ++i) {
    const double a = 0.3 + i * M_PI / 3.0;
    c.push_back(centre + radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return Obstacle::polygon(c);
}

TEST(ObstaclesTest, SignedDistancesOfADiscAndASquare) {
  const Obstacle disc = Obstacle::disc({1.0, 2.0}, 0.5);
  EXPECT_NEAR(signedDistance(disc, Eigen::Vector2d(4.0, 6.0)), 5.0 - 0.5, 1e-12);
  EXPECT_NEAR(signedDistance(disc, Eigen::Vector2d(1.2, 2.0)), -0.3, 1e-12);
  for (bool clockwise : {false, true}) {
    const Obstacle box = square(1.0, clockwise);
    EXPECT_NEAR(signedDistance(box, Eigen::Vector2d(3.0, 0.5)), 2.0, 1e-12);       // off a face
    EXPECT_NEAR(signedDistance(box, Eigen::Vector2d(4.0, 5.0)), 5.0, 1e-12);       // off a corner
    EXPECT_NEAR(signedDistance(box, Eigen::Vector2d(0.2, 0.9)), -0.1, 1e-12);      // inside
  }
}

TEST(ObstaclesTest, APrismHasAFloorAndACeiling) {
  const Obstacle box = Obstacle::box({-1.0, -1.0, 0.0}, {1.0, 1.0, 2.0});
  EXPECT_NEAR(signedDistance(box, Eigen::Vector3d(0.0, 0.0, 3.0)), 1.0, 1e-12);   // above
  EXPECT_NEAR(signedDistance(box, Eigen::Vector3d(4.0, 0.0, 6.0)), 5.0, 1e-12);   // off an edge
  EXPECT_NEAR(signedDistance(box, Eigen::Vector3d(0.0, 0.5, 1.8)), -0.2, 1e-12);  // under the top
  // A 2D position ignores the band.
  EXPECT_NEAR(signedDistance(box, Eigen::Vector2d(0.0, 0.5)), -0.5, 1e-12);
  const WorldHalfSpace above = obstacleHalfSpace(box, Eigen::Vector3d(0.3, 0.2, 2.5), 0.1);
  EXPECT_NEAR(above.normal(2), 1.0, 1e-12);
  EXPECT_NEAR(above.lower, 2.1, 1e-12);
}

// Draws points inside an obstacle (rejection sampling in its bounding box).
std::vector<Eigen::VectorXd> pointsInside(const Obstacle& o, int dimension, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  std::vector<Eigen::VectorXd> points;
  while (points.size() < 200) {
    Eigen::VectorXd p(dimension);
    for (int i = 0; i < dimension; ++i) p(i) = u(*rng);
    if (signedDistance(o, p) < 0.0) points.push_back(p);
  }
  return points;
}

// The property the NMPC relies on: every position that satisfies the half-space taken at any
// warm-start position, inside or outside, is at least the margin away from the obstacle, and
// the obstacle lies wholly on the other side.
TEST(ObstaclesTest, EveryPositionOnTheHalfSpacesSideIsTheMarginAway) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  const double margin = 0.3;
  const std::vector<std::pair<Obstacle, int>> cases{
      {Obstacle::disc({0.5, -0.2}, 1.2), 2}, {square(1.0, true), 2},
      {hexagon({0.4, 0.1}, 1.5), 2}, {Obstacle::box({-1.0, -0.5, -1.0}, {1.5, 1.0, 1.0}), 3},
      {hexagon({0.0, 0.0}, 1.0), 3}};
  for (const auto& [obstacle, d] : cases) {
    Obstacle o = obstacle;
    if (d == 3 && o.floor_m < -1e300) {
      o.floor_m = -0.5;
      o.ceiling_m = 2.0;
    }
    const std::vector<Eigen::VectorXd> inside = pointsInside(o, d, &rng);
    for (int trial = 0; trial < 300; ++trial) {
      Eigen::VectorXd at(d);
      for (int i = 0; i < d; ++i) at(i) = u(rng);
      const WorldHalfSpace h = obstacleHalfSpace(o, at, margin);
      ASSERT_NEAR(h.normal.norm(), 1.0, 1e-12);
      for (const Eigen::VectorXd& y : inside) ASSERT_LE(h.normal.dot(y), h.lower - margin + 1e-9);
      for (int probe = 0; probe < 20; ++probe) {
        Eigen::VectorXd x(d);
        for (int i = 0; i < d; ++i) x(i) = u(rng);
        if (h.normal.dot(x) >= h.lower) {
          ASSERT_GE(signedDistance(o, x), margin - 1e-9) << "trial " << trial;
        }
      }
      // Outside and farther than the margin: the warm start itself satisfies its row.
      if (signedDistance(o, at) > margin) {
        EXPECT_GE(h.normal.dot(at), h.lower - 1e-9);
      }
    }
  }
}

TEST(ObstaclesTest, TheAreasFacesKeepAPositionTheMarginInside) {
  OperatingArea area;
  area.corners_m = {{-5.0, -3.0}, {5.0, -3.0}, {6.0, 3.0}, {-5.0, 4.0}};
  area.floor_m = 0.5;
  area.ceiling_m = 10.0;
  EXPECT_EQ(areaProblem(area), "");
  EXPECT_EQ(areaHalfSpaces(area, 2, 0.0).size(), 4u);
  EXPECT_EQ(areaHalfSpaces(area, 3, 0.0).size(), 6u);
  EXPECT_NEAR(areaDistance(area, Eigen::Vector2d(0.0, 0.0)), 3.0, 1e-12);
  EXPECT_NEAR(areaDistance(area, Eigen::Vector3d(0.0, 0.0, 1.0)), 0.5, 1e-12);
  EXPECT_NEAR(areaDistance(area, Eigen::Vector2d(0.0, -4.0)), -1.0, 1e-12);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-8.0, 8.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector3d x(u(rng), u(rng), u(rng) + 5.0);
    bool all = true;
    for (const WorldHalfSpace& h : areaHalfSpaces(area, 3, 0.4)) all = all && h.normal.dot(x) >= h.lower;
    EXPECT_EQ(all, areaDistance(area, x) >= 0.4) << x.transpose();
  }
  EXPECT_TRUE(std::isinf(areaDistance(OperatingArea{}, Eigen::Vector2d(1e9, 0.0))));
  EXPECT_FALSE(OperatingArea{}.bounded());
}

TEST(ObstaclesTest, BadShapesAreRefusedSayingWhatIsWrong) {
  EXPECT_EQ(obstacleProblem(square(1.0)), "");
  EXPECT_EQ(obstacleProblem(square(1.0, true)), "");
  EXPECT_EQ(obstacleProblem(Obstacle::disc({0, 0}, 0.0)),
            "disc: the radius must be a finite number > 0 m, found 0");
  EXPECT_EQ(obstacleProblem(Obstacle::polygon({{0, 0}, {1, 0}})),
            "polygon needs at least 3 corners, has 2");
  // An arrow head: not convex.
  EXPECT_EQ(obstacleProblem(Obstacle::polygon({{0, 0}, {2, 1}, {0, 2}, {1, 1}})),
            "polygon is not convex: it turns the other way at corner 3");
  // A pentagram turns one way at every corner, twice round.
  std::vector<Eigen::Vector2d> star;
  for (int i = 0; i < 5; ++i) {
    const double a = i * 4.0 * M_PI / 5.0;
    star.emplace_back(std::cos(a), std::sin(a));
  }
  EXPECT_EQ(obstacleProblem(Obstacle::polygon(star)),
            "polygon is not a simple polygon: its edges wind round 2 times");
  EXPECT_EQ(obstacleProblem(Obstacle::polygon({{0, 0}, {1, 0}, {2, 0}, {1, 1}})),
            "polygon: corners 0, 1 and 2 lie on one line (leave the middle one out)");
  EXPECT_EQ(obstacleProblem(Obstacle::polygon({{0, 0}, {1, 0}, {1, 0}, {1, 1}})),
            "polygon: corners 1 and 2 coincide");
  EXPECT_EQ(obstacleProblem(Obstacle::box({0, 0, 2}, {1, 1, 1})),
            "obstacle: the floor (2 m) must lie below the ceiling (1 m)");
  OperatingArea flat;
  flat.floor_m = 3.0;
  flat.ceiling_m = 3.0;
  EXPECT_EQ(areaProblem(flat), "operating area: the floor (3 m) must lie below the ceiling (3 m)");
  EXPECT_THROW(signedDistance(square(1.0), Eigen::VectorXd::Zero(4)), std::invalid_argument);
}

}  // namespace
}  // namespace dnmpc
