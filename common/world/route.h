// A route around obstacles in the plane: the shortest polyline from one point to another that
// keeps `clearance_m` from every obstacle's footprint, through the corners of the footprints
// inflated by the clearance (a visibility graph, searched by Dijkstra). A planner that sends
// its reference along the route instead of straight through an obstacle does not leave the
// local NMPC in front of the obstacle, where sliding round costs more over one horizon than
// waiting (a local minimum no row tilt removes; measured with dnmpc-bench model-crossing).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/world/obstacles.h"

namespace dnmpc {

// Each obstacle's footprint grown by clearance_m, as a convex polygon that contains the exact
// grown footprint (discs and corners rounded outwards by circumscribed polygons), CCW.
std::vector<Eigen::Vector2d> inflatedFootprint(const Obstacle& obstacle, double clearance_m);

// The route's points from `from` to `to` (both included; just the two when the straight line is
// clear). An endpoint inside an inflated footprint leaves it first straight away from the
// footprint's centre. Throws std::invalid_argument for a non-finite point or a
// clearance < 0.
std::vector<Eigen::Vector2d> routeAround(const std::vector<Obstacle>& obstacles,
                                         const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                         double clearance_m);

// Whether the open segment a-b passes through the interior of the convex CCW polygon (touching
// its boundary, or running along an edge, does not count).
bool segmentEntersPolygon(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                          const std::vector<Eigen::Vector2d>& polygon);

}  // namespace dnmpc
