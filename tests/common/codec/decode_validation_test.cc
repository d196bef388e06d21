// decodeTrajectory is the network boundary: every malformed packet is rejected with an error
// naming the field, and nothing throws or crashes.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <random>

#include "common/codec/codec.h"
#include "common/codec/codec_layout.h"
#include "common/settings/setting_names.h"
#include "tests/common/codec/test_plans.h"

namespace dnmpc {
namespace {

using testing::makePlan;
using testing::PlanShape;

// The encoder's packet for a turning plan, encoded once per codec (the fuzz test copies it).
const EncodedTrajectory& validPacket(CodecKind kind) {
  static std::map<CodecKind, EncodedTrajectory> packets;
  auto found = packets.find(kind);
  if (found == packets.end()) {
    CodecSettings settings;
    settings.kind = kind;
    found =
        packets.emplace(kind, makeEncoder(settings)->encode(makePlan(PlanShape::kTurning))).first;
  }
  return found->second;
}

// Expects decode to fail with an error mentioning `field`.
void expectRejected(const EncodedTrajectory& encoded, const std::string& field,
                    const std::string& what) {
  DecodeResult result;
  EXPECT_NO_THROW(result = decodeTrajectory(encoded)) << what;
  EXPECT_FALSE(result.trajectory.has_value()) << what;
  EXPECT_NE(result.error.find(field), std::string::npos)
      << what << ": error \"" << result.error << "\" does not name " << field;
  EXPECT_NE(result.error.find("expected"), std::string::npos) << result.error;
}

class DecodeValidationTest : public ::testing::TestWithParam<CodecKind> {
 protected:
  void mutate(const std::function<void(EncodedTrajectory*)>& change, const std::string& field,
              const std::string& what) {
    EncodedTrajectory encoded = validPacket(GetParam());
    change(&encoded);
    expectRejected(encoded, field, settingName(GetParam()) + ": " + what);
  }
};

TEST_P(DecodeValidationTest, AcceptsTheEncodersPacket) {
  const DecodeResult result = decodeTrajectory(validPacket(GetParam()));
  EXPECT_TRUE(result.trajectory.has_value()) << result.error;
  EXPECT_TRUE(result.error.empty());
}

TEST_P(DecodeValidationTest, RejectsUnknownCodecIds) {
  for (int id : {0, 4, 7, 255}) {
    mutate([id](EncodedTrajectory* e) { e->codec = static_cast<CodecKind>(id); }, "codec",
           "id " + std::to_string(id));
  }
}

TEST_P(DecodeValidationTest, RejectsBadHorizons) {
  for (int horizon : {0, -1, -50, kMaxHorizonSteps + 1, std::numeric_limits<std::int32_t>::max(),
                      std::numeric_limits<std::int32_t>::min()}) {
    mutate([horizon](EncodedTrajectory* e) { e->horizon_steps = horizon; }, "horizon_steps",
           "horizon " + std::to_string(horizon));
  }
  // A sane horizon that does not match the payload is a size error (the network's payload does
  // not depend on the horizon).
  if (GetParam() != CodecKind::kNeuralNetwork) {
    const int horizon = GetParam() == CodecKind::kRaw ? 49 : 5;
    mutate([horizon](EncodedTrajectory* e) { e->horizon_steps = horizon; }, "payload",
           "horizon not matching the payload");
  }
}

TEST_P(DecodeValidationTest, RejectsBadSampleTimes) {
  for (double sample_time_s : {0.0, -0.1, std::nan(""), std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity()}) {
    mutate([sample_time_s](EncodedTrajectory* e) { e->sample_time_s = sample_time_s; },
           "sample_time_s", "sample time " + std::to_string(sample_time_s));
  }
  mutate([](EncodedTrajectory* e) { e->sample_time_s = 1e300; }, "sample_time_s",
         "window duration overflow");
}

TEST_P(DecodeValidationTest, RejectsWrongPayloadSizes) {
  mutate([](EncodedTrajectory* e) { e->payload.clear(); }, "payload", "empty payload");
  mutate([](EncodedTrajectory* e) { e->payload.push_back(0.0f); }, "payload", "one float more");
  mutate([](EncodedTrajectory* e) { e->payload.pop_back(); }, "payload", "one float fewer");
  mutate([](EncodedTrajectory* e) { e->payload.resize(1u << 22, 0.0f); }, "payload",
         "huge payload");
  // The IDL's bound, whatever the codec and horizon claim.
  mutate([](EncodedTrajectory* e) { e->payload.resize(kMaxPayloadFloats + 1, 0.0f); },
         "at most 4096", "one float beyond the type's bound");
  if (GetParam() == CodecKind::kNeuralNetwork) {
    // 13 H + 6 with H beyond the limit.
    mutate(
        [](EncodedTrajectory* e) {
          e->payload.resize(
              static_cast<std::size_t>(TanhNetwork::parameterCount(kMaxHiddenNeurons + 1)));
        },
        "payload", "too many hidden neurons");
  }
}

TEST_P(DecodeValidationTest, RejectsWrongNormalisationSizes) {
  mutate([](EncodedTrajectory* e) { e->normalisation.push_back(1.0f); }, "normalisation",
         "one float more");
  mutate([](EncodedTrajectory* e) { e->normalisation.resize(kMaxNormalisationFloats + 1, 1.0f); },
         "at most 4096 and 64", "one float beyond the type's bound");
  if (GetParam() == CodecKind::kNeuralNetwork) {
    mutate([](EncodedTrajectory* e) { e->normalisation.pop_back(); }, "normalisation",
           "one float fewer");
    mutate([](EncodedTrajectory* e) { e->normalisation.clear(); }, "normalisation", "empty");
  }
}

TEST_P(DecodeValidationTest, RejectsNonFiniteFloats) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (float bad : {nan, inf, -inf}) {
    for (std::size_t index : {std::size_t{0}, std::size_t{17}, std::size_t{83}}) {
      mutate([bad, index](EncodedTrajectory* e) { e->payload[index] = bad; },
             "payload[" + std::to_string(index) + "]", "non-finite payload");
    }
    if (GetParam() == CodecKind::kNeuralNetwork) {
      mutate([bad](EncodedTrajectory* e) { e->normalisation[3] = bad; }, "normalisation[3]",
             "non-finite normalisation");
    }
    mutate([bad](EncodedTrajectory* e) { e->error_bound_m = bad; }, "error_bound_m",
           "non-finite error bound");
  }
  mutate([](EncodedTrajectory* e) { e->error_bound_m = -0.01f; }, "error_bound_m",
         "negative error bound");
}

TEST_P(DecodeValidationTest, ExtremeFiniteFloatsSampleToFiniteStates) {
  // Reconstructions run in double, so even float-max parameters cannot overflow.
  EncodedTrajectory encoded = validPacket(GetParam());
  for (float& value : encoded.payload) value = std::numeric_limits<float>::max();
  for (float& value : encoded.normalisation) value = -std::numeric_limits<float>::max();
  const DecodeResult result = decodeTrajectory(encoded);
  ASSERT_TRUE(result.trajectory.has_value()) << result.error;
  for (double t : {-1.0, 0.0, 0.05, 2.5, 5.0, 7.0}) {
    EXPECT_TRUE(result.trajectory->sample(result.trajectory->startTime_s() + t).allFinite()) << t;
  }
}

TEST_P(DecodeValidationTest, SurvivesRandomMutations) {
  // Random sizes, ids and values, NaN included: never throws, and whatever is accepted samples
  // to finite states.
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> coin(0, 9);
  std::uniform_real_distribution<float> value(-1e3f, 1e3f);
  int accepted = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    EncodedTrajectory encoded = validPacket(GetParam());
    if (coin(rng) == 0) encoded.codec = static_cast<CodecKind>(coin(rng));
    if (coin(rng) == 0) encoded.horizon_steps = std::uniform_int_distribution<int>(-5, 60)(rng);
    if (coin(rng) == 0) encoded.payload.resize(std::uniform_int_distribution<int>(0, 400)(rng));
    if (coin(rng) == 0) encoded.normalisation.resize(std::uniform_int_distribution<int>(0, 8)(rng));
    for (float& v : encoded.payload) {
      if (coin(rng) == 0) v = value(rng);
    }
    if (coin(rng) == 0 && !encoded.payload.empty()) {
      encoded.payload[encoded.payload.size() / 2] = std::numeric_limits<float>::quiet_NaN();
    }
    if (coin(rng) == 0) encoded.error_bound_m = value(rng);
    DecodeResult result;
    ASSERT_NO_THROW(result = decodeTrajectory(encoded));
    ASSERT_NE(result.trajectory.has_value(), !result.error.empty())
        << "either a trajectory or an error";
    if (result.trajectory) {
      ++accepted;
      for (double t : {-1.0, 0.0, 2.5, 5.0, 7.0}) {
        ASSERT_TRUE(result.trajectory->sample(result.trajectory->startTime_s() + t).allFinite());
      }
    }
  }
  EXPECT_GT(accepted, 0);
}

INSTANTIATE_TEST_SUITE_P(AllCodecs, DecodeValidationTest,
                         ::testing::Values(CodecKind::kNeuralNetwork, CodecKind::kChebyshev,
                                           CodecKind::kRaw),
                         testing::codecTestName<::testing::TestParamInfo<CodecKind>>);

}  // namespace
}  // namespace dnmpc
