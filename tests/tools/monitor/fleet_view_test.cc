// What the monitor makes of the agents' step records (tools/monitor/fleet_view.h): the table's
// values, the nearest vehicles and the pairs, the plans' ages, and every kind of bad record
// dropped and counted without touching what was known.
#include "tools/monitor/fleet_view.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace dnmpc::monitor {
namespace {

constexpr double kSampleTimeS = 0.1;
constexpr std::int64_t kSampleTimeNs = 100'000'000;

FleetLayout threeAgents() {
  FleetLayout layout;
  layout.scenario_name = "three";
  layout.agent_ids = {1, 2, 3};
  layout.in_neighbours = {{1, {}}, {2, {1}}, {3, {1, 2}}};
  layout.safety_radius_m = 5.0;
  layout.sample_time_s = kSampleTimeS;
  return layout;
}

AgentStepLog record(int id, std::uint64_t step, double x_m, double y_m) {
  AgentStepLog log;
  log.agent_id = id;
  log.step = step;
  log.report.agent_id = id;
  log.report.stamp_ns = static_cast<std::int64_t>(step) * kSampleTimeNs;
  log.report.state << x_m, 3.0, y_m, 4.0, 0.5, 0.0;
  log.report.input << 1.0, 2.0;
  log.report.solve_time_s = 0.012;
  return log;
}

const AgentStatus& agentOf(const Snapshot& snapshot, int id) {
  for (const AgentStatus& agent : snapshot.agents) {
    if (agent.id == id) return agent;
  }
  throw std::runtime_error("no agent " + std::to_string(id));
}

TEST(FleetView, ARecordFillsTheAgentsRow) {
  FleetView view(threeAgents());
  AgentStepLog log = record(2, 7, 10.0, 20.0);
  log.report.fallback = true;
  log.overrun_count = 3;
  ASSERT_TRUE(view.add(log, 1.0));
  const Snapshot snapshot = view.snapshot(1.5);
  const AgentStatus& agent = agentOf(snapshot, 2);
  EXPECT_TRUE(agent.heard);
  EXPECT_EQ(agent.step, 7u);
  EXPECT_DOUBLE_EQ(agent.t_s, 0.7);
  EXPECT_DOUBLE_EQ(agent.speed_mps, 5.0);  // |(3, 4)|
  EXPECT_DOUBLE_EQ(agent.solve_ms, 12.0);
  EXPECT_EQ(agent.fallbacks, 1u);
  EXPECT_TRUE(agent.fallback);
  EXPECT_EQ(agent.overruns, 3u);
  EXPECT_DOUBLE_EQ(agent.wall_age_s, 0.5);
  EXPECT_FALSE(agentOf(snapshot, 1).heard);
  EXPECT_EQ(snapshot.step, 7u);
  EXPECT_EQ(snapshot.records, 1u);
  EXPECT_FALSE(snapshot.closest.has_value());  // one vehicle heard: no pair
}

TEST(FleetView, NearestVehiclesClosestPairAndPairsInsideRMin) {
  FleetView view(threeAgents());
  view.add(record(1, 4, 0.0, 0.0), 0.0);
  view.add(record(2, 4, 3.0, 4.0), 0.0);   // 5 m from 1: not inside R_min = 5
  view.add(record(3, 4, 3.0, 7.0), 0.0);   // 3 m from 2: inside
  const Snapshot snapshot = view.snapshot(0.0);
  EXPECT_EQ(agentOf(snapshot, 1).nearest_id, 2);
  EXPECT_DOUBLE_EQ(agentOf(snapshot, 1).nearest_m, 5.0);
  EXPECT_EQ(agentOf(snapshot, 2).nearest_id, 3);
  EXPECT_DOUBLE_EQ(agentOf(snapshot, 2).nearest_m, 3.0);
  EXPECT_EQ(agentOf(snapshot, 3).nearest_id, 2);
  ASSERT_TRUE(snapshot.closest.has_value());
  EXPECT_EQ(snapshot.closest->first_id, 2);
  EXPECT_EQ(snapshot.closest->second_id, 3);
  ASSERT_EQ(snapshot.too_close.size(), 1u);
  EXPECT_EQ(snapshot.too_close[0].first_id, 2);
  EXPECT_DOUBLE_EQ(snapshot.too_close[0].distance_m, 3.0);
}

// The age of an in-neighbour's newest plan at the agent's step: the step time minus the stamp of
// the newest plan accepted from it so far (an accepted event's time minus its age).
TEST(FleetView, PlanAgesComeFromTheNewestAcceptedPlans) {
  FleetView view(threeAgents());
  AgentStepLog first = record(3, 10, 0.0, 0.0);
  PacketEvent accepted;
  accepted.kind = PacketEventKind::kAccepted;
  accepted.agent_id = 3;
  accepted.origin_id = 1;
  accepted.time_ns = 10 * kSampleTimeNs;
  accepted.age_s = 0.3;  // stamped at step 7
  first.events.push_back(accepted);
  PacketEvent foreign = accepted;  // not an in-neighbour of 3's: ignored
  foreign.origin_id = 9;
  first.events.push_back(foreign);
  PacketEvent ancient = accepted;  // a time no step has (and no overflow): ignored
  ancient.origin_id = 2;
  ancient.time_ns = std::numeric_limits<std::int64_t>::min();
  first.events.push_back(ancient);
  ASSERT_TRUE(view.add(first, 0.0));
  Snapshot snapshot = view.snapshot(0.0);
  const auto& ages = agentOf(snapshot, 3).plan_age_s;
  ASSERT_EQ(ages.size(), 2u);
  EXPECT_EQ(ages[0].first, 1);
  EXPECT_NEAR(ages[0].second, 0.3, 1e-12);
  EXPECT_EQ(ages[1].first, 2);
  EXPECT_TRUE(std::isnan(ages[1].second));  // nothing from 2 yet
  EXPECT_EQ(agentOf(snapshot, 3).delivered_from, std::vector<int>{1});
  // Two steps later, nothing new: the same plan is 0.2 s older.
  ASSERT_TRUE(view.add(record(3, 12, 0.0, 0.0), 0.0));
  snapshot = view.snapshot(0.0);
  EXPECT_NEAR(agentOf(snapshot, 3).plan_age_s[0].second, 0.5, 1e-12);
  EXPECT_TRUE(agentOf(snapshot, 3).delivered_from.empty());
}

TEST(FleetView, PlansAndBeliefsAreKeptWithTheRecordThatCarriedThem) {
  FleetView view(threeAgents());
  AgentStepLog log = record(2, 10, 1.0, 2.0);
  log.has_plan = true;
  log.plan.stamp_ns = log.report.stamp_ns;
  log.plan.states = StateSamples::Zero(kStateSize, 3);
  log.plan.states(kX, 2) = 5.0;
  log.neighbour_plans.push_back({1, 0.9, {0.0, 0.0, 1.0, 1.0}});
  ASSERT_TRUE(view.add(log, 0.0));
  const Snapshot snapshot = view.snapshot(0.0);
  const AgentStatus& agent = agentOf(snapshot, 2);
  ASSERT_EQ(agent.plan.size(), 3u);
  EXPECT_DOUBLE_EQ(agent.plan[2].x_m, 5.0);
  EXPECT_DOUBLE_EQ(agent.plan_stamp_s, 1.0);
  ASSERT_EQ(agent.beliefs.size(), 1u);
  EXPECT_EQ(agent.beliefs[0].neighbour_id, 1);
  EXPECT_DOUBLE_EQ(agent.beliefs[0].positions[1].y_m, 1.0);
}

// Bad records are dropped by reason and change nothing the view knew; a malformed plan or
// belief is dropped alone.
TEST(FleetView, BadRecordsAreCountedAndDropped) {
  FleetView view(threeAgents());
  ASSERT_TRUE(view.add(record(1, 5, 1.0, 1.0), 0.0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(view.add(record(9, 6, 1.0, 1.0), 0.0));    // not in the scenario
  EXPECT_FALSE(view.add(record(1, 6, nan, 1.0), 0.0));    // not finite
  AgentStepLog infinite_input = record(1, 6, 1.0, 1.0);
  infinite_input.report.input(0) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(view.add(infinite_input, 0.0));
  EXPECT_FALSE(view.add(record(1, 6, 2e6, 1.0), 0.0));    // beyond 1e6 m
  AgentStepLog wrong_stamp = record(1, 6, 1.0, 1.0);
  wrong_stamp.report.stamp_ns += 1;
  EXPECT_FALSE(view.add(wrong_stamp, 0.0));
  AgentStepLog huge_step = record(1, 6, 1.0, 1.0);
  huge_step.step = std::numeric_limits<std::uint64_t>::max();
  EXPECT_FALSE(view.add(huge_step, 0.0));
  huge_step.step = 100'000'000'000ull;  // x 1e8 ns overflows int64
  EXPECT_FALSE(view.add(huge_step, 0.0));
  EXPECT_FALSE(view.add(record(1, 5, 1.0, 1.0), 0.0));    // a repeat
  EXPECT_FALSE(view.add(record(1, 4, 1.0, 1.0), 0.0));    // older
  AgentStepLog bad_plan = record(1, 7, 3.0, 1.0);
  bad_plan.has_plan = true;
  bad_plan.plan.states = StateSamples::Zero(kStateSize, 2);
  bad_plan.plan.states(kY, 1) = nan;
  bad_plan.neighbour_plans.push_back({2, 0.6, {1.0, 2.0, 3.0}});     // odd count
  bad_plan.neighbour_plans.push_back({42, 0.6, {1.0, 2.0}});         // unknown neighbour
  EXPECT_TRUE(view.add(bad_plan, 0.0));  // the state is good: kept
  const Snapshot snapshot = view.snapshot(0.0);
  EXPECT_EQ((DropCounts{{"unknown_agent", 1},
                        {"not_finite", 2},
                        {"implausible", 1},
                        {"bad_stamp", 3},
                        {"stale", 2},
                        {"bad_plan", 1},
                        {"bad_belief", 2}}),
            snapshot.dropped);
  const AgentStatus& agent = agentOf(snapshot, 1);
  EXPECT_EQ(agent.step, 7u);
  EXPECT_DOUBLE_EQ(agent.state(kX), 3.0);
  EXPECT_TRUE(agent.plan.empty());
  EXPECT_TRUE(agent.beliefs.empty());
  EXPECT_EQ(snapshot.records, 2u);
  EXPECT_EQ(snapshot.missed_steps, 1u);  // step 6 of agent 1 never came
}

TEST(FleetView, TheRunIsFinishedOnceEveryAgentSentItsFinalRecord) {
  FleetView view(threeAgents());
  AgentStepLog final_record;
  final_record.final_record = true;
  for (int id : {1, 2}) {
    final_record.agent_id = id;
    view.add(final_record, 0.0);
  }
  EXPECT_FALSE(view.snapshot(0.0).all_finished);
  final_record.agent_id = 3;
  view.add(final_record, 0.0);
  EXPECT_TRUE(view.snapshot(0.0).all_finished);
}

}  // namespace
}  // namespace dnmpc::monitor
