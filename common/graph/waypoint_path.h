// A reference path: a polyline of waypoints flown at a constant cruise speed, starting at the
// first waypoint at t = 0. The reference state at time t lies at arc length speed * t along the
// polyline, moves at speed along the current segment, heads along it and has zero yaw rate.
// Corners are sharp: position is continuous, velocity and heading jump at a waypoint.
//   - A corner belongs to the segment that leaves it (segments are [s_k, s_{k+1}) in arc length).
//   - After the last waypoint the reference continues straight along the last segment at cruise
//     speed; before t = 0 it extends backwards along the first segment.
//   - Headings are continuous across corners (unwrapped): each segment's heading is the previous
//     one plus the wrapped turn angle, so a loop of left turns reads 0, pi/2, pi, 3pi/2, ...
#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/core/types.h"

namespace dnmpc {

class WaypointPath {
 public:
  // Throws std::invalid_argument for fewer than two waypoints, consecutive equal waypoints,
  // non-finite coordinates, or a speed that is not positive and finite.
  WaypointPath(std::vector<Vector2> waypoints_m, double cruise_speed_mps);

  const std::vector<Vector2>& waypoints() const { return waypoints_m_; }
  double cruiseSpeed() const { return cruise_speed_mps_; }
  double totalLength() const { return cumulative_length_m_.back(); }
  // Time at which the reference reaches the last waypoint.
  double arrivalTime() const { return totalLength() / cruise_speed_mps_; }
  // Heading of segment k (from waypoint k to k+1), unwrapped as described above.
  double segmentHeading(int segment) const { return segment_heading_rad_[segment]; }
  // The segment the reference is on at time t (0 before the start, the last one after the end).
  int segmentAt(double t_s) const;

  // The time at which the reference passes the point of the path nearest to position (the
  // first and last segments extended beyond their ends). Allocates nothing.
  double progressTime(const Vector2& position_m) const;
  // The reference state (x, vx, y, vy, theta, omega) at time t. Allocates nothing.
  State referenceAt(double t_s) const;
  // Column k of reference = referenceAt(t0_s + k * sample_time_s), for every column given
  // (6 x (N+1) for a horizon of N steps). Allocates nothing.
  void fillReference(double t0_s, double sample_time_s, Eigen::Ref<StateSamples> reference) const;

 private:
  std::vector<Vector2> waypoints_m_;
  double cruise_speed_mps_;
  std::vector<double> cumulative_length_m_;  // arc length at each waypoint, starts at 0
  std::vector<Vector2> segment_direction_;   // unit vectors, one per segment
  std::vector<double> segment_heading_rad_;  // one per segment, unwrapped
};

}  // namespace dnmpc
