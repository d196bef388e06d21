#include "common/analysis/run_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/analysis/run_grid.h"
#include "common/core/angles.h"
#include "tests/common/analysis/synthetic_run.h"

namespace dnmpc {
namespace {

using testing::leaderFollowerScenario;
using testing::stepReport;

// The synthetic pair read back from disk, so the whole path file -> metrics is exercised.
RunAnalysis analysePair(const MetricsOptions& options) {
  const std::string dir = testing::freshDirectory("run_metrics_pair");
  const testing::SyntheticPairRun pair = testing::syntheticPairRun();
  testing::writeRun(dir, "", pair.steps, pair.packets);
  return analyseRun(leaderFollowerScenario(), readRunDirectory(dir), options);
}

MetricsOptions noSettling() {
  MetricsOptions options;
  options.settle_time_s = 0.0;
  return options;
}

TEST(RunMetricsTest, DurationSeparationAndViolationsOfThePair) {
  const RunMetrics m = analysePair(noSettling()).metrics;
  EXPECT_EQ(m.steps, 10);
  EXPECT_DOUBLE_EQ(m.sim_duration_s, 1.0);
  // (2t, 0) and (2t - 10, 3): sqrt(100 + 9) at every step.
  EXPECT_NEAR(m.min_separation_m, std::sqrt(109.0), 1e-9);
  EXPECT_EQ(m.min_separation_pair[0], 1);
  EXPECT_EQ(m.min_separation_pair[1], 2);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_NEAR(m.max_input_violation_n, 0.5, 1e-12);
  EXPECT_NEAR(m.max_yaw_rate_violation_radps, 0.25, 1e-12);
  EXPECT_EQ(m.input_violation_samples, 1);
  EXPECT_EQ(m.yaw_rate_violation_samples, 1);
}

TEST(RunMetricsTest, FormationErrorAgainstTheLeadersTrueTrajectory) {
  const RunAnalysis analysis = analysePair(noSettling());
  const RunMetrics& m = analysis.metrics;
  // The follower is 3 m beside its goal at all ten steps; the corner at t = 50 s is far away.
  EXPECT_NEAR(m.formation_error_rms_m, 3.0, 1e-9);
  EXPECT_NEAR(m.formation_error_max_m, 3.0, 1e-9);
  EXPECT_EQ(m.formation_error_samples, 10);
  ASSERT_EQ(m.corner_times_s.size(), 1u);
  EXPECT_DOUBLE_EQ(m.corner_times_s[0], 50.0);
  EXPECT_DOUBLE_EQ(m.corner_lead_s, 1.0);                      // N_p T = 10 x 0.1 s
  EXPECT_TRUE(std::isnan(m.agents[0].formation_error_rms_m));  // the leader has none
  EXPECT_NEAR(m.agents[1].formation_error_rms_m, 3.0, 1e-9);
  EXPECT_TRUE(std::isnan(m.synchronisation_time_s));  // never within 1 m

  MetricsOptions loose = noSettling();
  loose.sync_threshold_m = 3.5;
  EXPECT_DOUBLE_EQ(analysePair(loose).metrics.synchronisation_time_s, 0.0);
}

// The leader yawed a quarter turn while flying east: the slots turned by its true heading swing
// 10 m sideways, those turned by its path's heading (east) stay where the follower is 3 m off.
TEST(RunMetricsTest, PathFrameFormationErrorIgnoresTheLeadersYaw) {
  EXPECT_NEAR(analysePair(noSettling()).metrics.formation_error_path_frame_rms_m, 3.0, 1e-9);
  const std::string dir = testing::freshDirectory("run_metrics_yawed_leader");
  testing::SyntheticPairRun pair = testing::syntheticPairRun();
  for (AgentStepReport& r : pair.steps) {
    if (r.agent_id == 1) r.state(kTheta) = kPi / 2.0;
  }
  testing::writeRun(dir, "", pair.steps, pair.packets);
  const RunMetrics m =
      analyseRun(leaderFollowerScenario(), readRunDirectory(dir), noSettling()).metrics;
  // Follower (2t - 10, 3); true-heading goal (2t, 0) + R(90 deg) (-10, 0) = (2t, -10).
  EXPECT_NEAR(m.formation_error_rms_m, std::sqrt(100.0 + 169.0), 1e-9);
  EXPECT_NEAR(m.formation_error_path_frame_rms_m, 3.0, 1e-9);
}

TEST(RunMetricsTest, SettlingAndCornerWindowsExcludeSteps) {
  MetricsOptions options;
  options.settle_time_s = 0.45;  // steps 0.5 .. 0.9 remain
  EXPECT_EQ(analysePair(options).metrics.formation_error_samples, 5);
  // A corner window covering the whole run leaves nothing to count.
  options.settle_time_s = 0.0;
  options.corner_lead_s = 60.0;
  const RunMetrics m = analysePair(options).metrics;
  EXPECT_EQ(m.formation_error_samples, 0);
  EXPECT_TRUE(std::isnan(m.formation_error_rms_m));
  EXPECT_NEAR(m.formation_error_rms_after_settle_m, 3.0, 1e-9);
}

TEST(RunMetricsTest, PacketsDelaysCodecAndCpu) {
  const RunMetrics m = analysePair(noSettling()).metrics;
  EXPECT_EQ(m.packets_sent, 20);
  EXPECT_EQ(m.packets_delivered, 3);
  EXPECT_EQ(m.packets_dropped, 2);
  EXPECT_EQ(m.drop_reasons.at("late"), 1);
  EXPECT_EQ(m.drop_reasons.at("malformed"), 1);
  // Accepted ages 0.1, 0.3, 0.5 s; the dropped 2.0 s packet does not count.
  EXPECT_NEAR(m.mean_delay_s, 0.3, 1e-12);
  EXPECT_NEAR(m.max_delay_s, 0.5, 1e-12);
  EXPECT_NEAR(m.agents[1].mean_delay_s, 0.3, 1e-12);
  EXPECT_EQ(m.agents[1].packets_dropped, 2);
  EXPECT_EQ(m.payload_floats, 84);
  EXPECT_EQ(m.overhead_floats, 6);
  EXPECT_EQ(m.raw_floats, 60);  // n N_p = 6 x 10
  EXPECT_NEAR(m.compression_factor, 1.0 - 90.0 / 60.0, 1e-12);
  EXPECT_NEAR(m.compression_factor_payload_only, 1.0 - 84.0 / 60.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.wire_bytes_mean, 413.0);
  EXPECT_NEAR(m.codec_position_rms_m, 0.1, 1e-12);
  EXPECT_NEAR(m.codec_max_error_m, 0.2, 1e-12);
  // 20 agent-steps of 20 ms CPU over 1 s simulated.
  EXPECT_NEAR(m.cpu_s_per_sim_s, 0.4, 1e-9);
  EXPECT_NEAR(m.solve_ms_p50, 10.0, 1e-9);
  EXPECT_NEAR(m.solve_ms_p99, 10.0, 1e-9);
  EXPECT_EQ(m.solver_fallbacks, 0);
  EXPECT_EQ(m.solver_status_counts.at("optimal"), 20);
}

TEST(RunMetricsTest, SmallGainOfThePair) {
  const RunAnalysis analysis = analysePair(noSettling());
  const RunMetrics& m = analysis.metrics;
  // w_max of the leader: its neighbour A2's error norm, sqrt(3^2 + 1.25^2) = 3.25 at t = 0.5 s
  // (3 m off, yaw rate 1.25 rad/s); of A2: the leader's, 0 (it is on its reference).
  EXPECT_NEAR(m.agents[0].neighbour_bound_w_max, 3.25, 1e-9);
  EXPECT_NEAR(m.agents[1].neighbour_bound_w_max, 0.0, 1e-9);
  // gamma_12(4) = 2 a + 4 b, a = 9 * 3.25 * 0.05 / (5001 sqrt(0.1)) = 9.2478e-4,
  // b = 0.05 / 500.1 = 9.998e-5: 2.2495e-3 < V_1 = 1. A2 weighs the leader with S = 0.
  EXPECT_NEAR(analysis.series.small_gain_max_gain(0, 0), 2.2495e-3, 1e-7);
  EXPECT_DOUBLE_EQ(analysis.series.small_gain_max_gain(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(m.small_gain_pointwise_lemma2_fraction, 1.0);
  EXPECT_DOUBLE_EQ(m.small_gain_pointwise_all_fraction, 1.0);
  EXPECT_DOUBLE_EQ(m.small_gain_pointwise_network_fraction, 1.0);
  EXPECT_TRUE(m.strongly_connected);
}

// The local bound. At step 7 V_2 = 50 and V_1 = 0.0113; A2's error there is 3 m, the run's
// worst 3.25 m (step 5). gamma_12(50) = a sqrt(50) + b 50 with b = 9.998e-5 and
// a = 9 w 0.05 / (5001 sqrt(0.1)): 0.011538 with w = 3.25 (fails), 0.011035 with w = 3 (holds).
// Every other agent-step holds either way: 19 of 20 with the run's bound, 20 of 20 locally.
TEST(RunMetricsTest, LocalNeighbourBoundShrinksTheGainsWhereTheNeighboursAreOnTrack) {
  const std::string dir = testing::freshDirectory("run_metrics_local_bound");
  testing::SyntheticPairRun pair = testing::syntheticPairRun();
  for (AgentStepReport& r : pair.steps) {
    const int k = static_cast<int>(std::lround(static_cast<double>(r.stamp_ns) * 1e-8));
    if (k == 7) r.cost = r.agent_id == 1 ? 0.0113 : 50.0;
  }
  testing::writeRun(dir, "", pair.steps, pair.packets);
  const RunMetrics m =
      analyseRun(leaderFollowerScenario(), readRunDirectory(dir), noSettling()).metrics;
  EXPECT_DOUBLE_EQ(m.small_gain_pointwise_all_fraction, 19.0 / 20.0);
  EXPECT_DOUBLE_EQ(m.small_gain_pointwise_local_all_fraction, 1.0);
  EXPECT_DOUBLE_EQ(m.small_gain_pointwise_local_lemma2_fraction, 1.0);  // one block: the same
}

TEST(RunMetricsTest, FilterBoundCountsTheAgentStepsWhereItHeld) {
  const std::string dir = testing::freshDirectory("run_metrics_filter_bound");
  testing::SyntheticPairRun pair = testing::syntheticPairRun();
  int marked = 0;
  for (AgentStepReport& r : pair.steps) {
    r.filter_bound_met = r.agent_id == 2 && marked < 3;
    marked += r.filter_bound_met ? 1 : 0;
  }
  testing::writeRun(dir, "", pair.steps, pair.packets);
  const RunMetrics m =
      analyseRun(leaderFollowerScenario(), readRunDirectory(dir), noSettling()).metrics;
  EXPECT_EQ(m.filter_bound_met_steps, 3);
  EXPECT_EQ(m.agent_steps, 20);  // 10 steps of 2 agents
}

// The decrease test on hand-chosen costs. Leader V_1: 1, 0.5, then 0.8 (falls once, at t = 0);
// follower V_2: 4, except 1e8 at step 5 (falls once, at t = 5). At step 5 gamma_12(1e8) =
// a 1e4 + b 1e8 ~ 1e4 > V_1 = 0.8, so the leader is not eligible there; the follower (S = 0,
// gamma = 0, c = 0) always is. The last step has no successor. Eligible: 8 + 9 = 17, fell: 2.
TEST(RunMetricsTest, DecreaseTestCountsEligibleStepsAndSeparatesCorners) {
  const std::string dir = testing::freshDirectory("run_metrics_decrease");
  testing::SyntheticPairRun pair = testing::syntheticPairRun();
  for (AgentStepReport& r : pair.steps) {
    const int k = static_cast<int>(std::lround(static_cast<double>(r.stamp_ns) * 1e-8));
    if (r.agent_id == 1) r.cost = k == 0 ? 1.0 : k == 1 ? 0.5 : 0.8;
    if (r.agent_id == 2) r.cost = k == 5 ? 1e8 : 4.0;
  }
  testing::writeRun(dir, "", pair.steps, pair.packets);
  const RunData data = readRunDirectory(dir);
  const RunMetrics m = analyseRun(leaderFollowerScenario(), data, noSettling()).metrics;
  EXPECT_EQ(m.small_gain_decrease.steps, 17);
  EXPECT_DOUBLE_EQ(m.small_gain_decrease.fraction, 2.0 / 17.0);
  EXPECT_EQ(m.small_gain_decrease.corner_steps, 0);  // the corner is at t = 50 s
  EXPECT_TRUE(std::isnan(m.small_gain_decrease.corner_fraction));

  // A corner window from 0.35 s: steps 4..8 are near it. Away: steps 0..3 of both (8, the
  // leader's fall at 0); near: the leader's 4, 6, 7, 8 and the follower's 4..8 (9, its fall at 5).
  MetricsOptions early_corner = noSettling();
  early_corner.corner_lead_s = 50.0 - 0.35;
  const RunMetrics c = analyseRun(leaderFollowerScenario(), data, early_corner).metrics;
  EXPECT_EQ(c.small_gain_decrease.steps, 8);
  EXPECT_DOUBLE_EQ(c.small_gain_decrease.fraction, 1.0 / 8.0);
  EXPECT_EQ(c.small_gain_decrease.corner_steps, 9);
  EXPECT_DOUBLE_EQ(c.small_gain_decrease.corner_fraction, 1.0 / 9.0);
}

// Two independent agents on a line: A1 stays at the origin, A2 at x = d_k.
ScenarioSettings independentPair() {
  ScenarioSettings scenario;
  scenario.name = "synthetic_independent";
  scenario.horizon.prediction_steps = 10;
  scenario.horizon.control_steps = 5;
  scenario.mission.cruise_speed_mps = 1.0;
  for (int id : {1, 2}) {
    AgentSettings agent;
    agent.id = id;
    agent.role = AgentRole::kIndependent;
    agent.in_neighbours = {3 - id};
    agent.waypoints_m = {Vector2(0, 0), Vector2(10, 0)};
    scenario.agents.push_back(agent);
  }
  return scenario;
}

TEST(RunMetricsTest, CollisionsAreRunsOfStepsBelowTheSafetyRadius) {
  // R_min = 5 m; separations 10, 4, 3, 6, 4, 4, 10: two runs ({0.1, 0.2} and {0.4, 0.5}), four
  // samples below, minimum 3 m at t = 0.2 s.
  const std::vector<double> distances{10, 4, 3, 6, 4, 4, 10};
  RunData run;
  for (std::size_t k = 0; k < distances.size(); ++k) {
    const double t = 0.1 * static_cast<double>(k);
    run.steps.push_back(stepReport(1, t, 0.0, 0.0));
    AgentStepReport other = stepReport(2, t, distances[k], 0.0);
    other.collision_terms = k >= 1 ? 1 : 0;  // repulsion from t = 0.1 s, at 4 m
    run.steps.push_back(other);
  }
  const RunMetrics m = analyseRun(independentPair(), run).metrics;
  EXPECT_EQ(m.collisions, 2);
  EXPECT_EQ(m.collision_pairs, 1);
  EXPECT_EQ(m.collision_samples, 4);
  EXPECT_DOUBLE_EQ(m.min_separation_m, 3.0);
  EXPECT_NEAR(m.min_separation_time_s, 0.2, 1e-12);
  ASSERT_EQ(m.collision_events.size(), 2u);
  EXPECT_NEAR(m.collision_events[0].start_s, 0.1, 1e-12);
  EXPECT_NEAR(m.collision_events[0].end_s, 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(m.collision_events[0].min_separation_m, 3.0);
  EXPECT_NEAR(m.collision_events[1].start_s, 0.4, 1e-12);
  EXPECT_DOUBLE_EQ(m.collision_events[1].min_separation_m, 4.0);
  EXPECT_NEAR(m.first_repulsion_time_s, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(m.separation_at_first_repulsion_m, 4.0);
  EXPECT_EQ(m.first_repulsion_agent, 2);
  EXPECT_EQ(m.collision_term_steps, 6);
  EXPECT_TRUE(std::isnan(m.formation_error_rms_m));  // no followers
}

TEST(RunMetricsTest, AMissingSampleEndsACollision) {
  RunData run;
  const std::vector<double> distances{4, 4, 4};
  for (std::size_t k = 0; k < distances.size(); ++k) {
    const double t = 0.1 * static_cast<double>(k);
    run.steps.push_back(stepReport(1, t, 0.0, 0.0));
    if (k != 1) run.steps.push_back(stepReport(2, t, distances[k], 0.0));  // A2 silent at 0.1
  }
  const RunMetrics m = analyseRun(independentPair(), run).metrics;
  EXPECT_EQ(m.steps, 3);
  EXPECT_EQ(m.collisions, 2);
  EXPECT_EQ(m.collision_samples, 2);
}

TEST(RunGridTest, PlacesReportsAndRejectsStrangers) {
  const ScenarioSettings scenario = independentPair();
  std::vector<AgentStepReport> reports{stepReport(2, 0.1, 0, 0), stepReport(1, 0.0, 0, 0),
                                       stepReport(1, 0.1, 0, 0)};
  const RunGrid grid(scenario, reports);
  EXPECT_EQ(grid.timeCount(), 2);
  EXPECT_EQ(grid.at(1, 1), &reports[0]);
  EXPECT_EQ(grid.at(0, 1), nullptr);
  reports.push_back(stepReport(7, 0.1, 0, 0));
  EXPECT_THROW(RunGrid(scenario, reports), RunDataError);
  reports.back() = stepReport(1, 0.1, 0, 0);
  EXPECT_THROW(RunGrid(scenario, reports), RunDataError);
}

TEST(RunMetricsTest, QuantileInterpolates) {
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4, 5}, 0.99), 4.96);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
}

TEST(RunMetricsTest, BadOptionsAreRejected) {
  MetricsOptions options;
  options.sync_threshold_m = 0.0;
  EXPECT_THROW(analyseRun(independentPair(), RunData{}, options), std::invalid_argument);
}

}  // namespace
}  // namespace dnmpc
