// The static world a fleet flies in: obstacles to keep out of and an operating area to keep
// within, in the plane (2D models) or in space (3D models: vertical prisms with a floor and a
// ceiling). Pure geometry over Eigen; the NMPC turns it into half-space rows
// (common/nmpc/terms/model_controller.h), the benchmarks into intrusion counts.
//
// An obstacle is a convex footprint in the horizontal plane, a disc or a convex polygon, with
// an altitude band [floor_m, ceiling_m] (a 2D model ignores it; a box is a rectangle with a
// band; the default band is the whole vertical). Because every obstacle is convex, the plane
// through the point of the obstacle nearest to p, normal to p minus that point, separates p
// from the whole obstacle: keeping the plan on its side by a margin keeps it that far from the
// obstacle, and that is the row the NMPC gets.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace dnmpc {

struct Obstacle {
  enum class Shape { kDisc, kPolygon };
  Shape shape = Shape::kDisc;
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();  // kDisc
  double radius_m = 0.0;                               // kDisc, > 0
  // kPolygon: the corners in order (either orientation), convex, at least 3, no two equal.
  std::vector<Eigen::Vector2d> corners_m;
  double floor_m = -std::numeric_limits<double>::infinity();
  double ceiling_m = std::numeric_limits<double>::infinity();

  static Obstacle disc(const Eigen::Vector2d& centre_m, double radius_m);
  static Obstacle polygon(std::vector<Eigen::Vector2d> corners_m);
  // A box: an axis-aligned rectangle [min, max] in x and y with the band [min z, max z].
  static Obstacle box(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m);
};

// The area the fleet may use: a convex polygon in the plane and, for 3D models, an altitude
// band. No corners: the whole plane.
struct OperatingArea {
  std::vector<Eigen::Vector2d> corners_m;
  double floor_m = -std::numeric_limits<double>::infinity();
  double ceiling_m = std::numeric_limits<double>::infinity();
  bool bounded() const { return !corners_m.empty() || floor_m > -1e300 || ceiling_m < 1e300; }
};

// Empty when the obstacle is sound, else what is wrong with it (the radius, a corner that is
// not finite, a polygon that is not convex or has fewer than 3 distinct corners, a floor not
// below the ceiling), for a message that names the obstacle.
std::string obstacleProblem(const Obstacle& obstacle);
std::string areaProblem(const OperatingArea& area);

// One half-space n . p >= lower of a position p (2 or 3 components; n unit).
struct WorldHalfSpace {
  Eigen::VectorXd normal;
  double lower = 0.0;
};

// Signed distance [m] of a position (2 or 3 components; a 2D position ignores the band) from
// the obstacle: positive outside, negative inside (minus the depth to its nearest face).
double signedDistance(const Obstacle& obstacle, const Eigen::VectorXd& position_m);

// The half-space that keeps a position `margin_m` outside the obstacle, taken at `position_m`
// (the warm start's): outside, the plane through the obstacle's nearest point, normal towards
// the position; inside, the face the position is least deep behind.
WorldHalfSpace obstacleHalfSpace(const Obstacle& obstacle, const Eigen::VectorXd& position_m,
                                 double margin_m);

// The area's faces as half-spaces that keep a position `margin_m` inside it: one per polygon
// edge, and for 3D positions the floor and the ceiling when they are finite.
std::vector<WorldHalfSpace> areaHalfSpaces(const OperatingArea& area, int dimension,
                                           double margin_m);

// Signed distance of a position from the area's boundary: positive inside, negative outside
// (by how far the farthest violated face is crossed); +infinity for an unbounded area.
double areaDistance(const OperatingArea& area, const Eigen::VectorXd& position_m);

}  // namespace dnmpc
