// Every codec on straight, accelerating and turning plans: sizes, bounded errors, and an error
// bound that holds at the samples.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <tuple>

#include "common/codec/codec.h"
#include "common/core/angles.h"
#include "common/settings/setting_names.h"
#include "tests/common/codec/test_plans.h"

namespace dnmpc {
namespace {

using testing::makePlan;
using testing::PlanShape;

struct CodecCase {
  CodecKind kind;
  int payload_floats;
  int overhead_floats;
  double max_position_error_m;  // what each codec must achieve on the test plans
  double max_state_error;       // over all states, mixed units (velocity kinks dominate)
};

const CodecCase kCodecs[] = {
    {CodecKind::kNeuralNetwork, 84, 6, 0.1, 1.0},
    {CodecKind::kChebyshev, 84, 0, 0.05, 1.0},
    {CodecKind::kRaw, 6 * 51, 0, 1e-4, 1e-4},
};

class CodecRoundTripTest : public ::testing::TestWithParam<std::tuple<int, PlanShape>> {};

TEST_P(CodecRoundTripTest, DecodedPlanIsWithinTheReportedBound) {
  const CodecCase& codec = kCodecs[std::get<0>(GetParam())];
  const PlannedTrajectory plan = makePlan(std::get<1>(GetParam()));
  CodecSettings settings;
  settings.kind = codec.kind;
  const auto encoder = makeEncoder(settings);
  EXPECT_EQ(encoder->kind(), codec.kind);

  EncodeStats stats;
  const EncodedTrajectory encoded = encoder->encode(plan, &stats);
  EXPECT_EQ(encoded.codec, codec.kind);
  EXPECT_EQ(encoded.stamp_ns, plan.stamp_ns);
  EXPECT_EQ(encoded.sample_time_s, plan.sample_time_s);
  EXPECT_EQ(encoded.horizon_steps, 50);
  EXPECT_EQ(static_cast<int>(encoded.payload.size()), codec.payload_floats);
  EXPECT_EQ(static_cast<int>(encoded.normalisation.size()), codec.overhead_floats);
  EXPECT_EQ(stats.payload_floats, codec.payload_floats);
  EXPECT_EQ(stats.overhead_floats, codec.overhead_floats);
  EXPECT_GE(stats.fit_time_s, 0.0);
  EXPECT_LT(stats.max_position_error_m, codec.max_position_error_m);
  EXPECT_LE(stats.position_rms_m, stats.max_position_error_m);
  EXPECT_GE(static_cast<double>(encoded.error_bound_m), stats.max_position_error_m);

  const DecodeResult decoded = decodeTrajectory(encoded);
  ASSERT_TRUE(decoded.trajectory.has_value()) << decoded.error;
  const DecodedTrajectory& trajectory = *decoded.trajectory;
  EXPECT_EQ(trajectory.codec(), codec.kind);
  EXPECT_DOUBLE_EQ(trajectory.startTime_s(), plan.stamp_ns * 1e-9);
  EXPECT_NEAR(trajectory.endTime_s(), plan.stamp_ns * 1e-9 + 5.0, 1e-9);
  EXPECT_EQ(trajectory.errorBound_m(), static_cast<double>(encoded.error_bound_m));

  double max_error_m = 0.0;
  double max_state_error = 0.0;
  for (int k = 0; k <= 50; ++k) {
    const State state = trajectory.sample(trajectory.startTime_s() + k * plan.sample_time_s);
    State error = state - plan.states.col(k);
    error(kTheta) = wrapAngle(error(kTheta));  // headings travel unwrapped
    const double position_error_m = std::hypot(error(kX), error(kY));
    EXPECT_LE(position_error_m, trajectory.errorBound_m()) << "sample " << k;
    max_error_m = std::max(max_error_m, position_error_m);
    max_state_error = std::max(max_state_error, error.cwiseAbs().maxCoeff());
  }
  EXPECT_NEAR(max_error_m, stats.max_position_error_m, 1e-9);
  EXPECT_NEAR(max_state_error, stats.max_state_error, 1e-9);
  // The other states are reproduced too, not only the positions.
  EXPECT_LT(stats.max_state_error, codec.max_state_error);
  std::printf("%s: max position error %.3g m, max state error %.3g\n",
              settingName(codec.kind).c_str(), stats.max_position_error_m, stats.max_state_error);

  // Between samples a smooth plan stays close as well (midpoints, against the exact dynamics).
  const VehicleModel half_step(VehicleParameters{}, 0.05);
  for (int k = 0; k < 50; k += 7) {
    const State midpoint = half_step.step(
        plan.states.col(k), testing::planInput(std::get<1>(GetParam()), k, half_step));
    const State decoded_midpoint =
        trajectory.sample(trajectory.startTime_s() + (k + 0.5) * plan.sample_time_s);
    EXPECT_LT(std::hypot(decoded_midpoint(kX) - midpoint(kX), decoded_midpoint(kY) - midpoint(kY)),
              2.0 * codec.max_position_error_m + 1e-3)
        << "midpoint after sample " << k;
  }
}

TEST_P(CodecRoundTripTest, CompressionFactorCountsTheOverhead) {
  const CodecCase& codec = kCodecs[std::get<0>(GetParam())];
  CodecSettings settings;
  settings.kind = codec.kind;
  const EncodedTrajectory encoded =
      makeEncoder(settings)->encode(makePlan(std::get<1>(GetParam())));
  EXPECT_DOUBLE_EQ(compressionFactor(encoded),
                   1.0 - (codec.payload_floats + codec.overhead_floats) / 300.0);
  EXPECT_EQ(wireBytes(encoded),
            kPacketHeaderBytes + 4 * (codec.payload_floats + codec.overhead_floats));
}

std::string caseName(const ::testing::TestParamInfo<std::tuple<int, PlanShape>>& info) {
  const CodecKind kind = kCodecs[std::get<0>(info.param)].kind;
  return (kind == CodecKind::kNeuralNetwork ? std::string("NeuralNetwork")
          : kind == CodecKind::kRaw         ? "Raw"
                                            : "Chebyshev") +
         testing::planShapeName(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(AllCodecsAllShapes, CodecRoundTripTest,
                         ::testing::Combine(::testing::Values(0, 1, 2),
                                            ::testing::Values(PlanShape::kStraight,
                                                              PlanShape::kAccelerating,
                                                              PlanShape::kTurning)),
                         caseName);

TEST(CodecSizeTest, PaperCompressionFactor) {
  EXPECT_DOUBLE_EQ(compressionFactor(84, 0, 50), 0.72);  // the paper's 72 %
  EXPECT_DOUBLE_EQ(compressionFactor(84, 6, 50), 0.70);
  EXPECT_NEAR(compressionFactor(306, 0, 50), -0.02, 1e-15);
  EXPECT_DOUBLE_EQ(compressionFactor(10, 2, 4, 3), 0.0);
  EXPECT_THROW(compressionFactor(84, 0, 0), std::invalid_argument);
  EXPECT_THROW(compressionFactor(84, 0, 50, 0), std::invalid_argument);
  EXPECT_EQ(wireBytes(84, 6), 53 + 360);
}

TEST(MakeEncoderTest, BuildsEachKindAndRejectsValuesThatAreNoCodec) {
  CodecSettings settings;
  settings.kind = CodecKind::kNeuralNetwork;
  EXPECT_EQ(makeEncoder(settings)->kind(), CodecKind::kNeuralNetwork);
  settings.kind = CodecKind::kChebyshev;
  EXPECT_EQ(makeEncoder(settings)->kind(), CodecKind::kChebyshev);
  settings.kind = CodecKind::kRaw;
  EXPECT_EQ(makeEncoder(settings)->kind(), CodecKind::kRaw);
  // Names are checked where they are read (scenario_yaml_test); a value outside the enum (a
  // corrupted or cast one) is still refused here, by name of the key.
  for (const int bad : {0, 4, 255}) {
    settings.kind = static_cast<CodecKind>(bad);
    try {
      makeEncoder(settings);
      ADD_FAILURE() << "accepted codec " << bad;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("codec.kind"), std::string::npos) << error.what();
    }
    EXPECT_THROW(payloadFloats(settings, 50), std::invalid_argument) << bad;
  }
}

TEST(MakeEncoderTest, RejectsOutOfRangeCodecSettings) {
  CodecSettings settings;
  settings.kind = CodecKind::kNeuralNetwork;
  for (int hidden : {0, -1, kMaxHiddenNeurons + 1}) {
    settings.nn_hidden_neurons = hidden;
    EXPECT_THROW(makeEncoder(settings), std::invalid_argument) << hidden;
  }
  settings.nn_hidden_neurons = 6;
  settings.nn_max_iterations = 0;
  EXPECT_THROW(makeEncoder(settings), std::invalid_argument);
  settings.kind = CodecKind::kChebyshev;
  settings.chebyshev_coefficients = 0;
  EXPECT_THROW(makeEncoder(settings), std::invalid_argument);
}

TEST(EncoderInputTest, RejectsMalformedPlans) {
  for (const CodecKind kind : {CodecKind::kNeuralNetwork, CodecKind::kChebyshev, CodecKind::kRaw}) {
    CodecSettings settings;
    settings.kind = kind;
    const auto encoder = makeEncoder(settings);
    PlannedTrajectory plan = makePlan(PlanShape::kTurning);
    plan.states(kY, 7) = std::nan("");
    EXPECT_THROW(encoder->encode(plan), std::invalid_argument) << settingName(kind);
    plan = makePlan(PlanShape::kTurning);
    plan.sample_time_s = 0.0;
    EXPECT_THROW(encoder->encode(plan), std::invalid_argument) << settingName(kind);
    plan.sample_time_s = 0.1;
    plan.states.conservativeResize(kStateSize, 1);
    EXPECT_THROW(encoder->encode(plan), std::invalid_argument) << settingName(kind);
  }
  // Fewer samples than Chebyshev coefficients cannot be fitted.
  ChebyshevEncoder chebyshev(14);
  EXPECT_THROW(chebyshev.encode(makePlan(PlanShape::kStraight, 0, 10)), std::invalid_argument);
}

TEST(EncoderInputTest, ShortHorizonsRoundTrip) {
  for (const CodecKind kind : {CodecKind::kNeuralNetwork, CodecKind::kChebyshev, CodecKind::kRaw}) {
    CodecSettings settings;
    settings.kind = kind;
    settings.chebyshev_coefficients = 4;
    const PlannedTrajectory plan = makePlan(PlanShape::kTurning, 0, 3);
    EncodeStats stats;
    const EncodedTrajectory encoded = makeEncoder(settings)->encode(plan, &stats);
    ASSERT_TRUE(decodeTrajectory(encoded).trajectory.has_value()) << settingName(kind);
    EXPECT_LT(stats.max_position_error_m, 0.01) << settingName(kind);
  }
}

}  // namespace
}  // namespace dnmpc
