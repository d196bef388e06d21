// The NMPC issue's outcome targets, asserted on the closed loop's logs (the step reports that
// the run directory's trajectories.csv and steps.csv are written from).
#include "agent/closed_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <string>

#include "common/graph/formation.h"
#include "common/settings/scenario_validation.h"
#include "common/settings/scenario_yaml.h"

namespace dnmpc {
namespace {

std::string scenarioPath(const std::string& name) {
  const char* root = std::getenv("DNMPC_SOURCE_DIR");
  return std::string(root != nullptr ? root : ".") + "/scenarios/" + name;
}

// step index -> agent id -> report
using ByStep = std::map<long, std::map<int, AgentStepReport>>;

ByStep byStep(const ClosedLoopResult& result, double sample_time_s) {
  ByStep out;
  for (const AgentStepReport& r : result.reports) {
    out[std::lround(static_cast<double>(r.stamp_ns) * 1e-9 / sample_time_s)][r.agent_id] = r;
  }
  return out;
}

double minimumSeparation(const ByStep& steps) {
  double best = 1e300;
  for (const auto& [step, agents] : steps) {
    for (const auto& [i, a] : agents) {
      for (const auto& [j, b] : agents) {
        if (j <= i) continue;
        best = std::min(best, std::hypot(a.state(kX) - b.state(kX), a.state(kY) - b.state(kY)));
      }
    }
  }
  return best;
}

// Applied inputs and the simulated yaw rate against their bounds (Ipopt may relax a bound by
// its bound_relax_factor, 1e-8).
void expectConstraintsHold(const ScenarioSettings& scenario, const ClosedLoopResult& result) {
  double worst_input = 0.0;
  double worst_yaw_rate = 0.0;
  for (const AgentStepReport& r : result.reports) {
    worst_input = std::max(worst_input, r.input.cwiseAbs().maxCoeff());
    worst_yaw_rate = std::max(worst_yaw_rate, std::abs(r.state(kOmega)));
    ASSERT_TRUE(r.input.allFinite());
  }
  EXPECT_LE(worst_input, scenario.constraints.max_thrust_n + 1e-6);
  EXPECT_LE(worst_yaw_rate, scenario.constraints.max_yaw_rate_radps + 1e-6);
}

// Two delay seeds: the scenario's (1) and 2, on which the run without the cost floor J_0 came to
// 3.99 m at the second corner (seed 1 without it: 4.12 m), so the test tells the fix apart.
class PaperWeakClosedLoopTest : public ::testing::TestWithParam<unsigned> {};

TEST_P(PaperWeakClosedLoopTest, FliesInFormationThroughBothTurnsWithoutCollision) {
  ScenarioSettings scenario = loadScenarioFile(scenarioPath("paper_weak.yaml"));
  scenario.delay.seed = GetParam();
  validateScenario(scenario);
  // The scenario's full 80 s: both right-angle turns, at 30 s and at 60 s (the closer one).
  ClosedLoopOptions options;
  options.duration_s = scenario.duration_s;
  const ClosedLoopResult result = runClosedLoop(scenario, options);
  const ByStep steps = byStep(result, scenario.horizon.sample_time_s);
  ASSERT_EQ(steps.size(), static_cast<std::size_t>(std::lround(scenario.duration_s /
                                                                 scenario.horizon.sample_time_s)));
  ASSERT_GE(scenario.duration_s, 70.0) << "the run must include the second corner";

  const double r_min = scenario.collision.safety_radius_m;
  const double separation = minimumSeparation(steps);
  // What docs/reproducing-the-paper.md claims for the paper scenarios: no pair ever inside R_min.
  EXPECT_GE(separation, r_min);
  RecordProperty("min_separation_m", std::to_string(separation));
  expectConstraintsHold(scenario, result);

  // Formation error on the first straight segment once settled: from 12 s until the leader,
  // which sees the corner 5 s ahead, starts to turn (25 s). Followers against the leader's
  // true position plus their offsets rotated by its heading.
  std::map<int, Vector2> offsets;
  for (const AgentSettings& a : scenario.agents) offsets[a.id] = a.formation_offset_m;
  double sum_squares = 0.0;
  int samples = 0;
  for (const auto& [step, agents] : steps) {
    const double t = step * scenario.horizon.sample_time_s;
    if (t < 12.0 || t > 25.0) continue;
    const AgentStepReport& leader = agents.at(1);
    for (const auto& [id, report] : agents) {
      if (id == 1) continue;
      const State goal = formationGoalState(leader.state, offsets[id]);
      sum_squares += std::pow(report.state(kX) - goal(kX), 2) + std::pow(report.state(kY) - goal(kY), 2);
      ++samples;
    }
  }
  const double formation_rms = std::sqrt(sum_squares / samples);
  EXPECT_LE(formation_rms, 1.0);
  RecordProperty("formation_error_rms_m", std::to_string(formation_rms));

  int fallbacks = 0;
  for (const AgentStepReport& r : result.reports) fallbacks += r.fallback ? 1 : 0;
  EXPECT_LE(fallbacks, static_cast<int>(result.reports.size()) / 100) << "fallbacks are counted";
  EXPECT_GT(result.packets_accepted, 0u);
}

INSTANTIATE_TEST_SUITE_P(DelaySeeds, PaperWeakClosedLoopTest, ::testing::Values(1u, 2u));

ClosedLoopResult runCrossing(bool potential, ScenarioSettings* scenario) {
  *scenario = loadScenarioFile(scenarioPath("crossing_potential.yaml"));
  scenario->collision.enabled = potential;
  validateScenario(*scenario);
  ClosedLoopOptions options;
  options.duration_s = 14.0;  // they meet at the centre at 10 s
  return runClosedLoop(*scenario, options);
}

// What docs/reproducing-the-paper.md claims for the paper's potential on a crossing: it pushes the
// agents apart
// (further than without it, which passes within 2 m), but it is a soft penalty and does not keep
// R_min there; the constraint mode does (collision_constraints_test).
TEST(ClosedLoopTest, PotentialPushesCrossingAgentsApart) {
  ScenarioSettings scenario;
  const ClosedLoopResult with = runCrossing(true, &scenario);
  const double r_min = scenario.collision.safety_radius_m;
  const double separation_with = minimumSeparation(byStep(with, scenario.horizon.sample_time_s));
  expectConstraintsHold(scenario, with);

  const ClosedLoopResult without = runCrossing(false, &scenario);
  const double separation_without =
      minimumSeparation(byStep(without, scenario.horizon.sample_time_s));
  EXPECT_LT(separation_without, 0.5 * r_min);
  EXPECT_GT(separation_with, separation_without);
  RecordProperty("min_separation_with_potential_m", std::to_string(separation_with));
  RecordProperty("min_separation_without_potential_m", std::to_string(separation_without));
}

TEST(ClosedLoopTest, RunsAreDeterministicForASeed) {
  ScenarioSettings scenario = loadScenarioFile(scenarioPath("paper_weak.yaml"));
  ClosedLoopOptions options;
  options.duration_s = 1.5;
  const ClosedLoopResult first = runClosedLoop(scenario, options);
  const ClosedLoopResult second = runClosedLoop(scenario, options);
  ASSERT_EQ(first.reports.size(), second.reports.size());
  for (std::size_t k = 0; k < first.reports.size(); ++k) {
    EXPECT_EQ(first.reports[k].state, second.reports[k].state) << k;
    EXPECT_EQ(first.reports[k].input, second.reports[k].input) << k;
    EXPECT_EQ(first.reports[k].iterations, second.reports[k].iterations) << k;
  }
  EXPECT_EQ(first.packets_accepted, second.packets_accepted);
}

}  // namespace
}  // namespace dnmpc
