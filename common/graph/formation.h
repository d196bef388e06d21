// Formation geometry. An agent's formation offset is its desired position in the leader's body
// frame (x forward, y to the left). A follower's goal is the leader's position plus the offset
// rotated by the leader's heading, with the leader's velocity, heading and yaw rate (the
// paper's "same speed and direction"), so the formation turns with the leader at the
// waypoint corners. The velocity is the leader's, not the rigid-body v + omega x r: the paper
// asks for the same speed, and on the reference the yaw rate is zero anyway.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/core/types.h"

namespace dnmpc {

// World-from-body rotation of a heading.
Eigen::Matrix2d headingRotation(double heading_rad);

// The goal state of an agent with formation offset offset_m when the leader is at leader_state.
State formationGoalState(const Eigen::Ref<const State>& leader_state,
                         const Eigen::Ref<const Vector2>& offset_m);
// d formationGoalState / d leader_state: identity plus the position's dependence on the heading.
StateMatrix formationGoalJacobian(const Eigen::Ref<const State>& leader_state,
                                  const Eigen::Ref<const Vector2>& offset_m);
// Goal states for every column of a leader trajectory; goal_samples must have as many columns
// as leader_samples. Allocates nothing.
void formationGoalSamples(const Eigen::Ref<const StateSamples>& leader_samples,
                          const Eigen::Ref<const Vector2>& offset_m,
                          Eigen::Ref<StateSamples> goal_samples);

// The world-frame vector from agent i's desired position to agent j's at a leader heading:
// R(heading) (offset_j - offset_i). In formation, p_j - p_i equals it; it is the position
// part of the paper's alignment vector a^{ij} (z^i - w^j + a^{ij} = 0 in formation).
Vector2 relativeAlignment(const Eigen::Ref<const Vector2>& offset_i_m,
                          const Eigen::Ref<const Vector2>& offset_j_m, double leader_heading_rad);
// d relativeAlignment / d leader_heading_rad.
Vector2 relativeAlignmentHeadingDerivative(const Eigen::Ref<const Vector2>& offset_i_m,
                                           const Eigen::Ref<const Vector2>& offset_j_m,
                                           double leader_heading_rad);
// The same as a full state vector: the position part in (x, y), zero velocity, heading and
// yaw-rate parts (same speed and direction).
State relativeAlignmentState(const Eigen::Ref<const Vector2>& offset_i_m,
                             const Eigen::Ref<const Vector2>& offset_j_m,
                             double leader_heading_rad);

// The paper's section V geometry, offsets of A1..A5 in that order: the leader at the apex of an
// equilateral triangle of side side_length_m pointing forward (+x), A2 and A3 at the midpoints
// of the left and right sides, A4 and A5 at the left and right base vertices. With 30 m sides,
// A1-A2, A1-A3, A2-A3, A2-A4 and A3-A5 are 15 m apart and the base vertices 30 m from the apex.
// Throws std::invalid_argument for a side length that is not positive and finite.
std::vector<Vector2> triangleFormationOffsets(double side_length_m = 30.0);

}  // namespace dnmpc
