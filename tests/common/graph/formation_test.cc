#include "common/graph/formation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/core/angles.h"
#include "tests/support/finite_difference.h"

namespace dnmpc {
namespace {

double distance(const Vector2& a, const Vector2& b) { return (a - b).norm(); }

TEST(FormationTest, TriangleHasThePapersDistances) {
  const std::vector<Vector2> offsets = triangleFormationOffsets();
  ASSERT_EQ(offsets.size(), 5u);
  const Vector2 &a1 = offsets[0], &a2 = offsets[1], &a3 = offsets[2], &a4 = offsets[3],
                &a5 = offsets[4];
  EXPECT_EQ(a1, Vector2::Zero());
  // Adjacent agents 15 m apart.
  EXPECT_NEAR(distance(a1, a2), 15.0, 1e-12);
  EXPECT_NEAR(distance(a1, a3), 15.0, 1e-12);
  EXPECT_NEAR(distance(a2, a3), 15.0, 1e-12);
  EXPECT_NEAR(distance(a2, a4), 15.0, 1e-12);
  EXPECT_NEAR(distance(a3, a5), 15.0, 1e-12);
  // A 30 m equilateral triangle: apex to base vertices and the base.
  EXPECT_NEAR(distance(a1, a4), 30.0, 1e-12);
  EXPECT_NEAR(distance(a1, a5), 30.0, 1e-12);
  EXPECT_NEAR(distance(a4, a5), 30.0, 1e-12);
  // A2, A4 on the left, midpoints on the sides, everybody behind the apex.
  EXPECT_GT(a2.y(), 0.0);
  EXPECT_GT(a4.y(), 0.0);
  EXPECT_LT(a3.y(), 0.0);
  EXPECT_LT(a5.y(), 0.0);
  EXPECT_NEAR(distance(a2, 0.5 * (a1 + a4)), 0.0, 1e-12);
  EXPECT_NEAR(distance(a3, 0.5 * (a1 + a5)), 0.0, 1e-12);
  for (int k = 1; k < 5; ++k) EXPECT_LT(offsets[k].x(), 0.0);
  // Symmetric about the leader's heading.
  EXPECT_NEAR(a2.x(), a3.x(), 1e-12);
  EXPECT_NEAR(a2.y(), -a3.y(), 1e-12);
}

TEST(FormationTest, TriangleScalesAndRejectsBadSides) {
  const std::vector<Vector2> offsets = triangleFormationOffsets(10.0);
  EXPECT_NEAR(distance(offsets[0], offsets[3]), 10.0, 1e-12);
  EXPECT_THROW(triangleFormationOffsets(0.0), std::invalid_argument);
  EXPECT_THROW(triangleFormationOffsets(-30.0), std::invalid_argument);
  EXPECT_THROW(triangleFormationOffsets(std::nan("")), std::invalid_argument);
}

TEST(FormationTest, GoalFollowsTheLeaderHeadingEast) {
  State leader;
  leader << 100.0, 3.0, 50.0, 0.0, 0.0, 0.0;
  const Vector2 offset_m(-12.0, 7.5);
  const State goal = formationGoalState(leader, offset_m);
  State expected;
  expected << 88.0, 3.0, 57.5, 0.0, 0.0, 0.0;
  EXPECT_LT((goal - expected).norm(), 1e-12);
}

TEST(FormationTest, GoalRotatesWithTheLeaderAtALeftTurn) {
  // After a left turn the leader heads north: the left of the formation is now west.
  State leader;
  leader << 90.0, 0.0, 10.0, 3.0, kPi / 2.0, 0.0;
  const Vector2 offset_m(-12.0, 7.5);
  const State goal = formationGoalState(leader, offset_m);
  EXPECT_NEAR(goal(kX), 90.0 - 7.5, 1e-12);
  EXPECT_NEAR(goal(kY), 10.0 - 12.0, 1e-12);
  // Same speed and direction as the leader.
  EXPECT_EQ(goal(kVx), leader(kVx));
  EXPECT_EQ(goal(kVy), leader(kVy));
  EXPECT_EQ(goal(kTheta), leader(kTheta));
  EXPECT_EQ(goal(kOmega), leader(kOmega));
  // The distance to the leader is kept at every heading.
  for (double heading = -3.0; heading < 3.0; heading += 0.5) {
    leader(kTheta) = heading;
    const State rotated = formationGoalState(leader, offset_m);
    EXPECT_NEAR(std::hypot(rotated(kX) - leader(kX), rotated(kY) - leader(kY)), offset_m.norm(),
                1e-12);
  }
}

TEST(FormationTest, GoalJacobianMatchesFiniteDifferences) {
  const Vector2 offset_m(-25.98, -15.0);
  for (double heading : {-2.5, -0.3, 0.0, 0.7, 1.9}) {
    State leader;
    leader << 3.0, 1.0, -4.0, 2.0, heading, 0.4;
    const auto goal = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
      return formationGoalState(State(x), offset_m);
    };
    const Eigen::MatrixXd numeric = testing::numericalJacobian(goal, leader);
    EXPECT_LT((numeric - formationGoalJacobian(leader, offset_m)).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST(FormationTest, GoalSamplesApplyTheOffsetPerColumn) {
  StateSamples leader(kStateSize, 4);
  leader.setRandom();
  const Vector2 offset_m(-5.0, 2.0);
  StateSamples goals(kStateSize, 4);
  formationGoalSamples(leader, offset_m, goals);
  for (int k = 0; k < 4; ++k) {
    EXPECT_LT((goals.col(k) - formationGoalState(leader.col(k), offset_m)).norm(), 1e-15);
  }
  StateSamples wrong(kStateSize, 3);
  EXPECT_THROW(formationGoalSamples(leader, offset_m, wrong), std::invalid_argument);
}

TEST(FormationTest, RelativeAlignmentIsTheDifferenceOfGoals) {
  const std::vector<Vector2> offsets = triangleFormationOffsets();
  State leader;
  leader << 10.0, 3.0, 20.0, 0.0, 0.0, 0.0;
  for (double heading : {0.0, kPi / 2.0, kPi, -0.4}) {
    leader(kTheta) = heading;
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 5; ++j) {
        const State goal_i = formationGoalState(leader, offsets[i]);
        const State goal_j = formationGoalState(leader, offsets[j]);
        // z^i - w^j + a^{ij} = 0 when both sit at their goals.
        EXPECT_LT(
            (goal_i - goal_j + relativeAlignmentState(offsets[i], offsets[j], heading)).norm(),
            1e-12);
        EXPECT_NEAR(relativeAlignment(offsets[i], offsets[j], heading).norm(),
                    (offsets[j] - offsets[i]).norm(), 1e-12);
      }
    }
  }
}

TEST(FormationTest, RelativeAlignmentHeadingDerivativeMatchesFiniteDifferences) {
  const Vector2 offset_i_m(-12.99, 7.5);
  const Vector2 offset_j_m(-25.98, -15.0);
  for (double heading : {-2.0, 0.0, 0.5, 3.0}) {
    const auto alignment = [&](const Eigen::VectorXd& h) -> Eigen::VectorXd {
      return relativeAlignment(offset_i_m, offset_j_m, h(0));
    };
    const Eigen::MatrixXd numeric =
        testing::numericalJacobian(alignment, Eigen::VectorXd::Constant(1, heading));
    EXPECT_LT((numeric.col(0) - relativeAlignmentHeadingDerivative(offset_i_m, offset_j_m, heading))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-7);
  }
}

}  // namespace
}  // namespace dnmpc
