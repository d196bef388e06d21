// The paper's network codec: warm start, fallback, hidden-layer size, heading unwrapping.
#include "common/codec/neural_network_encoder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/codec/codec.h"
#include "common/core/angles.h"
#include "tests/common/codec/test_plans.h"

namespace dnmpc {
namespace {

using testing::makePlan;
using testing::PlanShape;

TEST(NeuralNetworkEncoderTest, SecondFitOfTheSamePlanReusesTheWeights) {
  for (PlanShape shape : {PlanShape::kAccelerating, PlanShape::kTurning}) {
    NeuralNetworkEncoder encoder;
    const PlannedTrajectory plan = makePlan(shape);
    EncodeStats first, second;
    encoder.encode(plan, &first);
    encoder.encode(plan, &second);
    EXPECT_FALSE(first.used_fallback);  // a cold start, not a fallback
    EXPECT_FALSE(second.used_fallback);
    EXPECT_LT(second.iterations, first.iterations) << testing::planShapeName(shape);
    EXPECT_LE(second.iterations, encoder.options().max_iterations);
    // The objective weighs all states, so the position RMS alone may move by a hair.
    EXPECT_LE(second.position_rms_m, first.position_rms_m * 1.01 + 1e-7)
        << testing::planShapeName(shape);
  }
}

TEST(NeuralNetworkEncoderTest, WarmStartFollowsAShiftingPlanCheaplyAndAsWell) {
  // Plans shifted by one step each, as a closed loop produces them: the warm-started encoder
  // needs far fewer iterations than cold fits of the same plans and is about as accurate.
  NeuralNetworkEncoder warm;
  NeuralNetworkEncoderOptions cold_options;
  cold_options.warm_start = false;
  NeuralNetworkEncoder cold(cold_options);
  int warm_iterations = 0;
  int cold_iterations = 0;
  for (int shift = 0; shift < 12; ++shift) {
    const PlannedTrajectory plan = makePlan(PlanShape::kTurning, shift);
    EncodeStats warm_stats, cold_stats;
    warm.encode(plan, &warm_stats);
    cold.encode(plan, &cold_stats);
    if (shift > 0) {
      warm_iterations += warm_stats.iterations;
      cold_iterations += cold_stats.iterations;
      EXPECT_LE(warm_stats.iterations, warm.options().max_iterations + 0 * shift)
          << "no fallback needed at shift " << shift;
    }
    EXPECT_LT(warm_stats.position_rms_m, cold_stats.position_rms_m + 0.01) << "shift " << shift;
    EXPECT_LT(warm_stats.max_position_error_m, 0.1) << "shift " << shift;
  }
  EXPECT_LT(warm_iterations * 3, cold_iterations);
}

TEST(NeuralNetworkEncoderTest, FallbackRescuesAPoorWarmFit) {
  // One LM iteration from a turning plan's weights cannot fit a speed-up (from a straight plan's
  // it fits a turn well since the fit sees states relative to their window means); the
  // fallback's cold fits can. Without the fallback (threshold at infinity) the error stays large.
  NeuralNetworkEncoderOptions options;
  options.max_iterations = 1;
  options.fallback_iterations = 120;
  NeuralNetworkEncoder with_fallback(options);
  options.fallback_position_rms_m = std::numeric_limits<double>::infinity();
  NeuralNetworkEncoder without_fallback(options);
  const PlannedTrajectory turning = makePlan(PlanShape::kTurning);
  const PlannedTrajectory accelerating = makePlan(PlanShape::kAccelerating, 3);
  with_fallback.encode(turning);
  without_fallback.encode(turning);
  EncodeStats rescued, poor;
  with_fallback.encode(accelerating, &rescued);
  without_fallback.encode(accelerating, &poor);
  EXPECT_TRUE(rescued.used_fallback);
  EXPECT_FALSE(poor.used_fallback);
  EXPECT_GT(poor.position_rms_m, options.fallback_position_rms_m == 0 ? 0.0 : 0.02);
  EXPECT_LT(rescued.position_rms_m, 0.02);
  EXPECT_GT(rescued.iterations, poor.iterations);
}

TEST(NeuralNetworkEncoderTest, ResetForgetsThePreviousWeights) {
  NeuralNetworkEncoder encoder;
  const PlannedTrajectory plan = makePlan(PlanShape::kTurning);
  EncodeStats first, again;
  encoder.encode(plan, &first);
  encoder.reset();
  encoder.encode(plan, &again);
  EXPECT_EQ(again.iterations, first.iterations);  // the same deterministic cold fit
  EXPECT_EQ(again.position_rms_m, first.position_rms_m);
}

TEST(NeuralNetworkEncoderTest, HiddenLayerSizeSetsThePayload) {
  for (int hidden : {2, 4, 6, 10}) {
    CodecSettings settings;
    settings.kind = CodecKind::kNeuralNetwork;
    settings.nn_hidden_neurons = hidden;
    EncodeStats stats;
    const EncodedTrajectory encoded =
        makeEncoder(settings)->encode(makePlan(PlanShape::kTurning), &stats);
    EXPECT_EQ(static_cast<int>(encoded.payload.size()), 13 * hidden + 6);
    EXPECT_EQ(stats.payload_floats, 13 * hidden + 6);
    const DecodeResult decoded = decodeTrajectory(encoded);
    ASSERT_TRUE(decoded.trajectory.has_value()) << decoded.error;
    EXPECT_LT(stats.max_position_error_m, hidden >= 4 ? 0.2 : 2.0) << hidden;
    EXPECT_GE(decoded.trajectory->errorBound_m(), stats.max_position_error_m);
  }
}

TEST(NeuralNetworkEncoderTest, MoreHiddenNeuronsFitBetter) {
  // The paper: the approximation error falls with the hidden-layer size H_L.
  double previous_rms_m = std::numeric_limits<double>::infinity();
  for (int hidden : {2, 4, 8}) {
    NeuralNetworkEncoderOptions options;
    options.hidden_neurons = hidden;
    NeuralNetworkEncoder encoder(options);
    EncodeStats stats;
    encoder.encode(makePlan(PlanShape::kTurning), &stats);
    EXPECT_LT(stats.position_rms_m, previous_rms_m) << hidden;
    previous_rms_m = stats.position_rms_m;
  }
}

TEST(NeuralNetworkEncoderTest, HeadingAcrossThePiCutIsFittedUnwrapped) {
  const PlannedTrajectory plan = makePlan(PlanShape::kTurning);
  // The test plan really crosses the cut.
  double largest_jump = 0.0;
  for (int k = 1; k <= 50; ++k) {
    largest_jump =
        std::max(largest_jump, std::abs(plan.states(kTheta, k) - plan.states(kTheta, k - 1)));
  }
  ASSERT_GT(largest_jump, 6.0);
  NeuralNetworkEncoder encoder;
  EncodeStats stats;
  const DecodeResult decoded = decodeTrajectory(encoder.encode(plan, &stats));
  ASSERT_TRUE(decoded.trajectory.has_value());
  for (int k = 0; k <= 50; ++k) {
    const double heading =
        decoded.trajectory->sample(decoded.trajectory->startTime_s() + 0.1 * k)(kTheta);
    EXPECT_LT(std::abs(wrapAngle(heading - plan.states(kTheta, k))), 0.02) << k;
  }
}

TEST(NeuralNetworkEncoderTest, PayloadIsThePapersNetworkWithEqualInputWeights) {
  NeuralNetworkEncoder encoder;
  const EncodedTrajectory encoded = encoder.encode(makePlan(PlanShape::kAccelerating));
  ASSERT_EQ(encoded.payload.size(), 84u);
  // W1 rows spread each neuron's slope evenly over the six identical inputs.
  for (int j = 0; j < 6; ++j) {
    for (int k = 1; k < 6; ++k) EXPECT_EQ(encoded.payload[6 * j + k], encoded.payload[6 * j]);
  }
}

TEST(NeuralNetworkEncoderTest, RejectsBadOptions) {
  NeuralNetworkEncoderOptions options;
  options.hidden_neurons = 0;
  EXPECT_THROW(NeuralNetworkEncoder{options}, std::invalid_argument);
  options = {};
  options.max_iterations = 0;
  EXPECT_THROW(NeuralNetworkEncoder{options}, std::invalid_argument);
  options = {};
  options.state_weights(kVx) = 0.0;
  EXPECT_THROW(NeuralNetworkEncoder{options}, std::invalid_argument);
}

}  // namespace
}  // namespace dnmpc
