#include "common/graph/waypoint_path.h"

#include <gtest/gtest.h>

#include "common/core/angles.h"

namespace dnmpc {
namespace {

// The paper-like mission: right-angle left turns at 3 m/s.
WaypointPath squareMission() {
  return WaypointPath({Vector2(0, 0), Vector2(90, 0), Vector2(90, 90), Vector2(0, 90)}, 3.0);
}

State stateOf(double x, double vx, double y, double vy, double theta) {
  State state;
  state << x, vx, y, vy, theta, 0.0;
  return state;
}

// progressTime inverts referenceAt for points on the path, and projects points beside it onto
// the nearest segment (the first and last extended beyond their ends).
TEST(WaypointPathTest, ProgressTimeIsTheTimeOfTheNearestPointOfThePath) {
  const WaypointPath path = squareMission();
  for (double t : {0.0, 7.5, 29.9, 30.0, 45.0, 75.0}) {
    const State r = path.referenceAt(t);
    EXPECT_NEAR(path.progressTime(Vector2(r(kX), r(kY))), t, 1e-9) << t;
  }
  // 4 m to the right of the first segment at x = 30 m: 10 s; on the second segment at y = 60 m,
  // 2 m outside the square: 30 s + 20 s.
  EXPECT_NEAR(path.progressTime(Vector2(30.0, -4.0)), 10.0, 1e-9);
  EXPECT_NEAR(path.progressTime(Vector2(92.0, 60.0)), 50.0, 1e-9);
  // Before the start and past the end.
  EXPECT_NEAR(path.progressTime(Vector2(-6.0, 1.0)), -2.0, 1e-9);
  EXPECT_NEAR(path.progressTime(Vector2(-9.0, 91.0)), 93.0, 1e-9);
}

TEST(WaypointPathTest, StartsAtTheFirstWaypointAtCruiseSpeed) {
  const WaypointPath path = squareMission();
  EXPECT_LT((path.referenceAt(0.0) - stateOf(0, 3, 0, 0, 0)).norm(), 1e-12);
  EXPECT_LT((path.referenceAt(10.0) - stateOf(30, 3, 0, 0, 0)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(path.totalLength(), 270.0);
  EXPECT_DOUBLE_EQ(path.arrivalTime(), 90.0);
}

TEST(WaypointPathTest, CornersAreSharpLeftTurnsWithContinuousPosition) {
  const WaypointPath path = squareMission();
  // The corner (90, 0) is reached at 30 s and belongs to the northbound segment.
  EXPECT_EQ(path.segmentAt(29.999), 0);
  EXPECT_EQ(path.segmentAt(30.0), 1);
  const State before = path.referenceAt(30.0 - 1e-9);
  const State at = path.referenceAt(30.0);
  EXPECT_NEAR(before(kX), 90.0, 1e-6);
  EXPECT_NEAR(at(kX), 90.0, 1e-12);
  EXPECT_NEAR(at(kY), 0.0, 1e-12);
  EXPECT_NEAR(before(kTheta), 0.0, 1e-12);
  EXPECT_NEAR(at(kTheta), kPi / 2.0, 1e-12);
  EXPECT_LT((path.referenceAt(40.0) - stateOf(90, 0, 30, 3, kPi / 2.0)).norm(), 1e-12);
  EXPECT_LT((path.referenceAt(70.0) - stateOf(60, -3, 90, 0, kPi)).norm(), 1e-12);
}

TEST(WaypointPathTest, ContinuesStraightAfterTheLastWaypoint) {
  const WaypointPath path = squareMission();
  EXPECT_LT((path.referenceAt(90.0) - stateOf(0, -3, 90, 0, kPi)).norm(), 1e-12);
  EXPECT_LT((path.referenceAt(100.0) - stateOf(-30, -3, 90, 0, kPi)).norm(), 1e-12);
  EXPECT_EQ(path.segmentAt(1e6), 2);
}

TEST(WaypointPathTest, ExtendsBackwardsBeforeTheStart) {
  const WaypointPath path = squareMission();
  EXPECT_LT((path.referenceAt(-2.0) - stateOf(-6, 3, 0, 0, 0)).norm(), 1e-12);
}

TEST(WaypointPathTest, HeadingIsUnwrappedAcrossAClosedLoop) {
  const WaypointPath loop({Vector2(0, 0), Vector2(10, 0), Vector2(10, 10), Vector2(0, 10),
                           Vector2(0, 0), Vector2(10, 0)},
                          1.0);
  EXPECT_NEAR(loop.segmentHeading(0), 0.0, 1e-12);
  EXPECT_NEAR(loop.segmentHeading(1), kPi / 2.0, 1e-12);
  EXPECT_NEAR(loop.segmentHeading(2), kPi, 1e-12);
  EXPECT_NEAR(loop.segmentHeading(3), 1.5 * kPi, 1e-12);
  EXPECT_NEAR(loop.segmentHeading(4), 2.0 * kPi, 1e-12);
  // A right turn from west to north goes the short way (-pi/2).
  const WaypointPath right_turn({Vector2(0, 0), Vector2(-10, 0), Vector2(-10, 10)}, 1.0);
  EXPECT_NEAR(right_turn.segmentHeading(0), kPi, 1e-12);
  EXPECT_NEAR(right_turn.segmentHeading(1), kPi / 2.0, 1e-12);
}

TEST(WaypointPathTest, DiagonalSegmentMovesAtCruiseSpeed) {
  const WaypointPath path({Vector2(1, 2), Vector2(4, 6)}, 2.5);
  const State reference = path.referenceAt(1.0);
  EXPECT_NEAR(reference(kX), 1.0 + 1.5, 1e-12);
  EXPECT_NEAR(reference(kY), 2.0 + 2.0, 1e-12);
  EXPECT_NEAR(std::hypot(reference(kVx), reference(kVy)), 2.5, 1e-12);
  EXPECT_NEAR(reference(kTheta), std::atan2(4.0, 3.0), 1e-12);
  EXPECT_EQ(reference(kOmega), 0.0);
}

TEST(WaypointPathTest, FillReferenceSamplesTheHorizon) {
  const WaypointPath path = squareMission();
  constexpr int kSteps = 50;
  StateSamples reference(kStateSize, kSteps + 1);
  path.fillReference(25.0, 0.2, reference);
  for (int k = 0; k <= kSteps; ++k) {
    EXPECT_LT((reference.col(k) - path.referenceAt(25.0 + 0.2 * k)).norm(), 1e-12) << k;
  }
  // The horizon crosses the corner at 30 s: step 50 (35 s) is 5 s past it.
  EXPECT_NEAR(reference(kTheta, 0), 0.0, 1e-12);
  EXPECT_NEAR(reference(kTheta, kSteps), kPi / 2.0, 1e-12);
  EXPECT_NEAR(reference(kY, kSteps), 15.0, 1e-9);
  // Filling a block of a larger matrix goes through Eigen::Ref without a copy.
  StateSamples larger = StateSamples::Zero(kStateSize, 10);
  path.fillReference(0.0, 1.0, larger.middleCols(2, 3));
  EXPECT_EQ(larger.col(0), State::Zero());
  EXPECT_LT((larger.col(3) - path.referenceAt(1.0)).norm(), 1e-12);
}

TEST(WaypointPathTest, RejectsBadPaths) {
  EXPECT_THROW(WaypointPath({Vector2(0, 0)}, 3.0), std::invalid_argument);
  EXPECT_THROW(WaypointPath({Vector2(0, 0), Vector2(0, 0), Vector2(1, 0)}, 3.0),
               std::invalid_argument);
  EXPECT_THROW(WaypointPath({Vector2(0, 0), Vector2(1, 0)}, 0.0), std::invalid_argument);
  EXPECT_THROW(WaypointPath({Vector2(0, 0), Vector2(1, 0)}, -1.0), std::invalid_argument);
  EXPECT_THROW(WaypointPath({Vector2(0, 0), Vector2(std::nan(""), 0)}, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace dnmpc
