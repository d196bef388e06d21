// Formation geometry. An agent's formation offset is its desired position in the leader's body
// frame (x forward, y to the left; or its course frame, FormationFrame). A follower's goal is
// the leader's position plus the offset rotated by the leader's heading, with the leader's
// velocity, heading and yaw rate (the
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

// The frame the formation offsets are turned by (scenario YAML mission.formation_frame).
enum class FormationFrame {
  // heading: the leader's body frame, x along its heading (the paper's "same direction"; the
  // default). A hovercraft has no side thrust and yaws to counter a lateral push, so under
  // side gusts the slots swing about the leader by its yaw.
  kHeading,
  // course: x along the leader's velocity over ground (its course), turned towards its heading
  // below about kCourseBlendSpeed_mps. The slots stay on the leader's track while it crabs.
  // The goal's heading stays the leader's: a goal heading along the course lagged the leader's
  // turn at the corners (the course follows the heading with the velocity's time constant,
  // m / d = 4 s here) and brought followers inside R_min there in 10 of 10 gusty runs.
  kCourse,
};
// Below about this speed the course blends into the heading (at rest the course is undefined).
inline constexpr double kCourseBlendSpeed_mps = 0.1;

// The angle the offsets are turned by: the leader's heading, or its course
// theta + atan2(v_left, v_forward + kCourseBlendSpeed_mps) with (v_forward, v_left) its velocity
// in its body frame, which is continuous with the heading (no wrap) while it moves forwards.
double formationFrameAngle(const Eigen::Ref<const State>& leader_state, FormationFrame frame);

// The goal state of an agent with formation offset offset_m when the leader is at leader_state:
// the leader's state with the offset, turned by the frame's angle, added to its position.
State formationGoalState(const Eigen::Ref<const State>& leader_state,
                         const Eigen::Ref<const Vector2>& offset_m,
                         FormationFrame frame = FormationFrame::kHeading);
// d formationGoalState / d leader_state in the heading frame: identity plus the position's
// dependence on the heading.
StateMatrix formationGoalJacobian(const Eigen::Ref<const State>& leader_state,
                                  const Eigen::Ref<const Vector2>& offset_m);
// Goal states for every column of a leader trajectory; goal_samples must have as many columns
// as leader_samples. Allocates nothing.
void formationGoalSamples(const Eigen::Ref<const StateSamples>& leader_samples,
                          const Eigen::Ref<const Vector2>& offset_m,
                          Eigen::Ref<StateSamples> goal_samples,
                          FormationFrame frame = FormationFrame::kHeading);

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
