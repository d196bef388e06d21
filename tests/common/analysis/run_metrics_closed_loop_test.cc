// The metrics of a real (short) closed loop: runClosedLoop on the paper's scenario, its run
// directory read back and analysed, every number cross-checked against the in-memory result.
// One test case: ctest runs each case in its own process, and the closed loop is the cost.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "agent/closed_loop.h"
#include "common/analysis/run_metrics.h"
#include "common/settings/scenario_validation.h"
#include "common/settings/scenario_yaml.h"
#include "tests/common/analysis/synthetic_run.h"

namespace dnmpc {
namespace {

std::string sourceDirectory() {
  const char* dir = std::getenv("DNMPC_SOURCE_DIR");
  return dir != nullptr ? dir : DNMPC_TEST_SOURCE_DIR;
}

class ClosedLoopMetricsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ =
        new ScenarioSettings(loadScenarioFile(sourceDirectory() + "/scenarios/paper_weak.yaml"));
    validateScenario(*scenario_);
    directory_ = new std::string(testing::freshDirectory("closed_loop_metrics"));
    ClosedLoopOptions options;
    options.duration_s = 2.0;
    options.run_directory = *directory_;
    options.plan_every_steps = 0;
    result_ = new ClosedLoopResult(runClosedLoop(*scenario_, options));
    MetricsOptions metrics;
    metrics.settle_time_s = 0.5;
    analysis_ = new RunAnalysis(analyseRun(*scenario_, readRunDirectory(*directory_), metrics));
  }
  static void TearDownTestSuite() {
    delete analysis_;
    delete result_;
    delete directory_;
    delete scenario_;
  }

  static ScenarioSettings* scenario_;
  static std::string* directory_;
  static ClosedLoopResult* result_;
  static RunAnalysis* analysis_;
};

ScenarioSettings* ClosedLoopMetricsTest::scenario_ = nullptr;
std::string* ClosedLoopMetricsTest::directory_ = nullptr;
ClosedLoopResult* ClosedLoopMetricsTest::result_ = nullptr;
RunAnalysis* ClosedLoopMetricsTest::analysis_ = nullptr;

void countsMatchTheClosedLoop(const RunMetrics& m, const ClosedLoopResult* result) {
  EXPECT_EQ(static_cast<std::uint64_t>(m.steps), result->steps);
  EXPECT_EQ(m.agent_count, 5);
  EXPECT_DOUBLE_EQ(m.sim_duration_s, result->sim_duration_s);
  EXPECT_EQ(static_cast<std::uint64_t>(m.packets_sent), result->packets_sent);
  EXPECT_EQ(static_cast<std::uint64_t>(m.packets_delivered), result->packets_accepted);
  EXPECT_EQ(static_cast<std::uint64_t>(m.packets_dropped), result->packets_dropped);
  EXPECT_EQ(m.packets_sent, m.steps * 5);  // one own packet per agent and step
}

void separationAndCpuAgreeWithTheReports(const RunMetrics& m, const ClosedLoopResult* result) {
  double min_separation = INFINITY, cpu_s = 0.0;
  for (const AgentStepReport& a : result->reports) {
    cpu_s += a.step_cpu_time_s;
    for (const AgentStepReport& b : result->reports) {
      if (a.stamp_ns != b.stamp_ns || a.agent_id >= b.agent_id) continue;
      min_separation = std::min(min_separation,
                                std::hypot(a.state(kX) - b.state(kX), a.state(kY) - b.state(kY)));
    }
  }
  EXPECT_NEAR(m.min_separation_m, min_separation, 1e-9);
  // The files carry CPU milliseconds with 12 significant digits.
  EXPECT_NEAR(m.cpu_s_per_sim_s, cpu_s / result->sim_duration_s, 1e-6);
  EXPECT_GT(m.cpu_s_per_sim_s, 0.0);
}

void delaysLieInTheScenariosBounds(const RunMetrics& m, const ScenarioSettings* scenario) {
  ASSERT_GT(m.packets_delivered, 0);
  // U[T, 6T] per hop, released on the receiver's step grid; relays add hops; nothing older
  // than the loss threshold is accepted.
  EXPECT_GE(m.mean_delay_s, scenario->delay.min_delay_s - 1e-9);
  EXPECT_LE(m.max_delay_s, scenario->delay.loss_threshold_s + 1e-9);
  EXPECT_LE(m.mean_delay_by_hop_s.at(0), scenario->delay.max_delay_s + 0.1 + 1e-9);
}

void codecNumbersAreThePapers(const RunMetrics& m) {
  EXPECT_EQ(m.payload_floats, 84);  // 6-6-6 network
  EXPECT_EQ(m.raw_floats, 300);     // 6 x 50
  EXPECT_NEAR(m.compression_factor_payload_only, 0.72, 1e-12);
  EXPECT_NEAR(m.compression_factor, 1.0 - static_cast<double>(84 + m.overhead_floats) / 300.0,
              1e-12);
  EXPECT_GT(m.wire_bytes_mean, 0.0);
  EXPECT_LT(m.wire_bytes_mean, m.raw_wire_bytes);
}

void formationAndSmallGainAreDefined(const RunMetrics& m) {
  EXPECT_GT(m.formation_error_samples, 0);
  EXPECT_TRUE(std::isfinite(m.formation_error_rms_m));
  EXPECT_GE(m.formation_error_rms_m, 0.0);
  EXPECT_LE(m.formation_error_rms_m, m.formation_error_max_m + 1e-12);
  EXPECT_GE(m.small_gain_pointwise_lemma2_fraction, 0.0);
  EXPECT_LE(m.small_gain_pointwise_lemma2_fraction, 1.0);
  // Lemma 2 asks less than the condition over all neighbours.
  EXPECT_GE(m.small_gain_pointwise_lemma2_fraction, m.small_gain_pointwise_all_fraction);
  EXPECT_FALSE(m.strongly_connected);
  ASSERT_EQ(m.blocks.size(), 3u);
  EXPECT_EQ(m.blocks.back(), (std::vector<int>{1, 2, 3}));
}

TEST_F(ClosedLoopMetricsTest, MetricsOfATwoSecondPaperRun) {
  const RunMetrics& m = analysis_->metrics;
  {
    SCOPED_TRACE("counts match the closed loop");
    countsMatchTheClosedLoop(m, result_);
  }
  {
    SCOPED_TRACE("separation and CPU agree with the reports");
    separationAndCpuAgreeWithTheReports(m, result_);
  }
  {
    SCOPED_TRACE("delays lie in the scenario's bounds");
    delaysLieInTheScenariosBounds(m, scenario_);
  }
  {
    SCOPED_TRACE("codec numbers are the paper's");
    codecNumbersAreThePapers(m);
  }
  {
    SCOPED_TRACE("formation and small gain are defined");
    formationAndSmallGainAreDefined(m);
  }
}

}  // namespace
}  // namespace dnmpc
