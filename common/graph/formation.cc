#include "common/graph/formation.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dnmpc {
namespace {

// d R(heading) / d heading.
Eigen::Matrix2d headingRotationDerivative(double heading_rad) {
  const double c = std::cos(heading_rad);
  const double s = std::sin(heading_rad);
  Eigen::Matrix2d derivative;
  derivative << -s, -c, c, -s;
  return derivative;
}

}  // namespace

Eigen::Matrix2d headingRotation(double heading_rad) {
  const double c = std::cos(heading_rad);
  const double s = std::sin(heading_rad);
  Eigen::Matrix2d rotation;
  rotation << c, -s, s, c;
  return rotation;
}

State formationGoalState(const Eigen::Ref<const State>& leader_state,
                         const Eigen::Ref<const Vector2>& offset_m) {
  Vector2 world_offset_m;
  world_offset_m.noalias() = headingRotation(leader_state(kTheta)) * offset_m;
  State goal = leader_state;
  goal(kX) += world_offset_m.x();
  goal(kY) += world_offset_m.y();
  return goal;
}

StateMatrix formationGoalJacobian(const Eigen::Ref<const State>& leader_state,
                                  const Eigen::Ref<const Vector2>& offset_m) {
  Vector2 offset_rate;
  offset_rate.noalias() = headingRotationDerivative(leader_state(kTheta)) * offset_m;
  StateMatrix jacobian = StateMatrix::Identity();
  jacobian(kX, kTheta) = offset_rate.x();
  jacobian(kY, kTheta) = offset_rate.y();
  return jacobian;
}

void formationGoalSamples(const Eigen::Ref<const StateSamples>& leader_samples,
                          const Eigen::Ref<const Vector2>& offset_m,
                          Eigen::Ref<StateSamples> goal_samples) {
  if (goal_samples.cols() != leader_samples.cols()) {
    throw std::invalid_argument("formationGoalSamples: goal_samples has " +
                                std::to_string(goal_samples.cols()) + " columns, expected " +
                                std::to_string(leader_samples.cols()));
  }
  for (Eigen::Index k = 0; k < leader_samples.cols(); ++k) {
    goal_samples.col(k) = formationGoalState(leader_samples.col(k), offset_m);
  }
}

Vector2 relativeAlignment(const Eigen::Ref<const Vector2>& offset_i_m,
                          const Eigen::Ref<const Vector2>& offset_j_m, double leader_heading_rad) {
  Vector2 alignment_m;
  alignment_m.noalias() = headingRotation(leader_heading_rad) * (offset_j_m - offset_i_m);
  return alignment_m;
}

Vector2 relativeAlignmentHeadingDerivative(const Eigen::Ref<const Vector2>& offset_i_m,
                                           const Eigen::Ref<const Vector2>& offset_j_m,
                                           double leader_heading_rad) {
  Vector2 derivative;
  derivative.noalias() = headingRotationDerivative(leader_heading_rad) * (offset_j_m - offset_i_m);
  return derivative;
}

State relativeAlignmentState(const Eigen::Ref<const Vector2>& offset_i_m,
                             const Eigen::Ref<const Vector2>& offset_j_m,
                             double leader_heading_rad) {
  const Vector2 alignment_m = relativeAlignment(offset_i_m, offset_j_m, leader_heading_rad);
  State alignment = State::Zero();
  alignment(kX) = alignment_m.x();
  alignment(kY) = alignment_m.y();
  return alignment;
}

std::vector<Vector2> triangleFormationOffsets(double side_length_m) {
  if (!(std::isfinite(side_length_m) && side_length_m > 0.0)) {
    throw std::invalid_argument(
        "triangleFormationOffsets: side_length_m must be positive and "
        "finite, got " +
        std::to_string(side_length_m));
  }
  // Base vertices lie side_length_m behind-left/right of the apex at +-30 degrees from -x.
  const double back_m = side_length_m * std::sqrt(3.0) / 2.0;
  const double half_base_m = side_length_m / 2.0;
  return {Vector2(0.0, 0.0), Vector2(-back_m / 2.0, half_base_m / 2.0),
          Vector2(-back_m / 2.0, -half_base_m / 2.0), Vector2(-back_m, half_base_m),
          Vector2(-back_m, -half_base_m)};
}

}  // namespace dnmpc
