// The controller does not depend on the compass direction (weights.cost_frame = reference): the
// paper scenario moved rigidly (dnmpc-scenario transform) flies as the original, moved.
// Asserted on the closed loop's step reports (what trajectories.csv is written from) with the
// difference of dnmpc-bench frame (compareTransformedRuns).
//
// The codec: raw and chebyshev are continuous functions of the plan. The network codec is not:
// its Levenberg-Marquardt fit takes discrete decisions (accepted steps, stopping, fallback), so
// a difference at the rounding level can give a different fit, and with it the closed loop parts
// by metres even without any rotation (docs/design/frame-invariance.md: 1 nm on one initial state
// gives metres). Rotating the plane rounds differently, so the network codec's runs are compared
// with that sensitivity in docs/design/frame-invariance.md, not here.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "agent/closed_loop.h"
#include "common/core/angles.h"
#include "common/settings/scenario_validation.h"
#include "common/settings/scenario_yaml.h"
#include "common/settings/setting_names.h"
#include "tools/bench/frame_benchmark.h"
#include "tools/scenario/scenario_generator.h"

namespace dnmpc {
namespace {

std::string scenarioPath(const std::string& name) {
  const char* root = std::getenv("DNMPC_SOURCE_DIR");
  return std::string(root != nullptr ? root : ".") + "/scenarios/" + name;
}

ClosedLoopResult run(const ScenarioSettings& scenario, double duration_s) {
  ClosedLoopOptions options;
  options.duration_s = duration_s;
  return runClosedLoop(scenario, options);
}

ScenarioSettings paperWeak(CodecKind codec) {
  ScenarioSettings scenario = loadScenarioFile(scenarioPath("paper_weak.yaml"));
  EXPECT_EQ(scenario.weights.cost_frame, CostFrame::kReference);
  scenario.codec.kind = codec;
  validateScenario(scenario);
  return scenario;
}

struct FrameCase {
  double rotate_deg;
  bool mirror;
  CodecKind codec;
};

class FrameInvarianceTest : public ::testing::TestWithParam<FrameCase> {};

// Up to the first corner (the leader's reference turns at 30 s): the docs promise the same
// run in every direction, and 1 cm is far below anything the formation metrics resolve.
TEST_P(FrameInvarianceTest, TransformedPaperScenarioFliesTheTransformedRun) {
  const FrameCase& c = GetParam();
  const ScenarioSettings original = paperWeak(c.codec);
  scenario::TransformOptions transform;
  transform.rotation_rad = c.rotate_deg * kPi / 180.0;
  transform.mirror = c.mirror;
  const ScenarioSettings moved = scenario::transformScenario(original, transform).settings;
  const double first_corner_s = 30.0;
  const ClosedLoopResult a = run(original, first_corner_s);
  const ClosedLoopResult b = run(moved, first_corner_s);
  ASSERT_EQ(a.reports.size(), b.reports.size());
  const bench::TransformedRunDifference d = bench::compareTransformedRuns(a, b, transform);
  EXPECT_EQ(d.compared, a.reports.size());
  EXPECT_LE(d.position_m, 0.01) << d;
  EXPECT_LE(d.heading_rad, 0.01) << d;
}

INSTANTIATE_TEST_SUITE_P(PaperWeak, FrameInvarianceTest,
                         ::testing::Values(FrameCase{90.0, false, CodecKind::kRaw},
                                           FrameCase{45.0, false, CodecKind::kChebyshev},
                                           FrameCase{60.0, true, CodecKind::kChebyshev}),
                         [](const auto& info) {
                           return "Rotate" +
                                  std::to_string(static_cast<int>(info.param.rotate_deg)) +
                                  (info.param.mirror ? "Mirror" : "") + "_" +
                                  settingName(info.param.codec);
                         });

// The test above can fail: with Q in the world frame (the paper as printed) the 90-degree copy
// leaves the original within seconds (1.8 m in the first second when the issue was filed).
TEST(FrameInvarianceWorldCostTest, WorldFrameCostDependsOnTheDirection) {
  ScenarioSettings original = paperWeak(CodecKind::kRaw);
  original.weights.cost_frame = CostFrame::kWorld;
  scenario::TransformOptions transform;
  transform.rotation_rad = kPi / 2.0;
  const ScenarioSettings moved = scenario::transformScenario(original, transform).settings;
  const bench::TransformedRunDifference d =
      bench::compareTransformedRuns(run(original, 3.0), run(moved, 3.0), transform);
  EXPECT_GT(d.position_m, 0.1) << d;
}

}  // namespace
}  // namespace dnmpc
