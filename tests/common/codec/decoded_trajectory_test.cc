// Sampling a decoded trajectory: inside the window, before it (clamp), past it (the tail), and
// resampling on another grid.
#include "common/codec/decoded_trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/codec/codec.h"
#include "common/settings/setting_names.h"
#include "tests/common/codec/test_plans.h"

namespace dnmpc {
namespace {

using testing::makePlan;
using testing::PlanShape;

DecodedTrajectory encodeAndDecode(CodecKind kind, const PlannedTrajectory& plan) {
  CodecSettings settings;
  settings.kind = kind;
  const DecodeResult result = decodeTrajectory(makeEncoder(settings)->encode(plan));
  EXPECT_TRUE(result.trajectory.has_value()) << result.error;
  return *result.trajectory;
}

class DecodedTrajectoryTest : public ::testing::TestWithParam<CodecKind> {};

TEST_P(DecodedTrajectoryTest, ClampsBeforeTheFirstSample) {
  const DecodedTrajectory trajectory = encodeAndDecode(GetParam(), makePlan(PlanShape::kTurning));
  const State first = trajectory.sample(trajectory.startTime_s());
  EXPECT_EQ(trajectory.sample(trajectory.startTime_s() - 0.05), first);
  EXPECT_EQ(trajectory.sample(trajectory.startTime_s() - 1e3), first);
  EXPECT_EQ(trajectory.sample(std::nan("")), first);
}

TEST_P(DecodedTrajectoryTest, TailHoldsVelocityAndHeadingWithZeroYawRate) {
  const DecodedTrajectory trajectory = encodeAndDecode(GetParam(), makePlan(PlanShape::kTurning));
  const double end_s = trajectory.endTime_s();
  const State end = trajectory.sample(end_s);
  // Continuous at the end of the window (the yaw rate excepted, which the tail sets to zero).
  const State just_before = trajectory.sample(end_s - 1e-7);
  EXPECT_LT((just_before - end).head<5>().cwiseAbs().maxCoeff(), 1e-4);
  for (double overshoot_s : {0.1, 0.6, 1.2, 10.0}) {
    const State tail = trajectory.sample(end_s + overshoot_s);
    EXPECT_NEAR(tail(kX), end(kX) + overshoot_s * end(kVx), 1e-9);
    EXPECT_NEAR(tail(kY), end(kY) + overshoot_s * end(kVy), 1e-9);
    EXPECT_EQ(tail(kVx), end(kVx));
    EXPECT_EQ(tail(kVy), end(kVy));
    EXPECT_EQ(tail(kTheta), end(kTheta));
    EXPECT_EQ(tail(kOmega), 0.0);
    EXPECT_TRUE(tail.allFinite());
  }
}

TEST_P(DecodedTrajectoryTest, TailContinuesAStraightPlanExactly) {
  // At constant velocity the held-velocity tail is the true continuation: a delayed receiver
  // loses nothing.
  const PlannedTrajectory plan = makePlan(PlanShape::kStraight);
  const DecodedTrajectory trajectory = encodeAndDecode(GetParam(), plan);
  const PlannedTrajectory later = makePlan(PlanShape::kStraight, 12);  // 1.2 s later
  for (int k = 50 - 12; k <= 50; ++k) {
    const State truth = later.states.col(k);
    const State tail = trajectory.sample(later.stamp_ns * 1e-9 + k * 0.1);
    EXPECT_LT(std::hypot(tail(kX) - truth(kX), tail(kY) - truth(kY)),
              trajectory.errorBound_m() + 1e-3)
        << "step " << k;
  }
}

TEST_P(DecodedTrajectoryTest, ResamplesOnAnotherGridAndHorizon) {
  // A receiver with T = 0.05 s and 100 steps: constant inputs, so the finer simulation of the
  // same start state is the truth.
  const PlannedTrajectory plan = makePlan(PlanShape::kTurning);
  const DecodedTrajectory trajectory = encodeAndDecode(GetParam(), plan);
  const PlannedTrajectory fine = makePlan(PlanShape::kTurning, 0, 100, 0.05);
  StateSamples resampled;
  resample(trajectory, trajectory.startTime_s(), 0.05, 100, &resampled);
  ASSERT_EQ(resampled.rows(), kStateSize);
  ASSERT_EQ(resampled.cols(), 101);
  double worst_m = 0.0;
  for (int k = 0; k <= 100; ++k) {
    worst_m = std::max(worst_m, std::hypot(resampled(kX, k) - fine.states(kX, k),
                                           resampled(kY, k) - fine.states(kY, k)));
  }
  EXPECT_LT(worst_m, 2.0 * trajectory.errorBound_m() + 2e-3);

  // Delayed by 0.37 s with the sender's own T: the last samples come from the tail.
  resample(trajectory, trajectory.startTime_s() + 0.37, 0.1, 50, &resampled);
  ASSERT_EQ(resampled.cols(), 51);
  for (int k = 0; k <= 50; ++k) {
    EXPECT_EQ(resampled.col(k), trajectory.sample(trajectory.startTime_s() + 0.37 + k * 0.1));
  }
  EXPECT_EQ(resampled(kOmega, 50), 0.0);  // past the horizon
  resample(trajectory, trajectory.startTime_s(), 0.1, 0, &resampled);
  EXPECT_EQ(resampled.cols(), 1);
}

TEST_P(DecodedTrajectoryTest, ResampleRejectsBadGrids) {
  const DecodedTrajectory trajectory = encodeAndDecode(GetParam(), makePlan(PlanShape::kStraight));
  StateSamples out;
  EXPECT_THROW(resample(trajectory, 0.0, 0.1, -1, &out), std::invalid_argument);
  EXPECT_THROW(resample(trajectory, 0.0, 0.0, 10, &out), std::invalid_argument);
  EXPECT_THROW(resample(trajectory, 0.0, std::nan(""), 10, &out), std::invalid_argument);
}

TEST_P(DecodedTrajectoryTest, CopiesSampleIdentically) {
  const DecodedTrajectory trajectory = encodeAndDecode(GetParam(), makePlan(PlanShape::kTurning));
  const DecodedTrajectory copy = trajectory;
  for (double t : {-1.0, 0.0, 1.3, 4.99, 5.0, 6.1}) {
    EXPECT_EQ(copy.sample(trajectory.startTime_s() + t),
              trajectory.sample(trajectory.startTime_s() + t));
  }
}

INSTANTIATE_TEST_SUITE_P(AllCodecs, DecodedTrajectoryTest,
                         ::testing::Values(CodecKind::kNeuralNetwork, CodecKind::kChebyshev,
                                           CodecKind::kRaw),
                         testing::codecTestName<::testing::TestParamInfo<CodecKind>>);

}  // namespace
}  // namespace dnmpc
