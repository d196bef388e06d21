// The page's data (tools/monitor/snapshot_json.h): the keys the page reads, NaN as null, and a
// replay's plans sent only when they changed.
#include "tools/monitor/snapshot_json.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace dnmpc::monitor {
namespace {

using nlohmann::json;

FleetLayout twoAgents() {
  FleetLayout layout;
  layout.scenario_name = "two";
  layout.agent_ids = {1, 2};
  layout.in_neighbours = {{1, {}}, {2, {1}}};
  layout.safety_radius_m = 5.0;
  layout.sample_time_s = 0.1;
  return layout;
}

AgentStepLog withPlan(int id, std::uint64_t step, std::int64_t plan_stamp_ns) {
  AgentStepLog log;
  log.agent_id = id;
  log.step = step;
  log.report.stamp_ns = static_cast<std::int64_t>(step) * 100'000'000;
  log.report.state << 1.23456789, 0.0, -2.0, 0.0, 0.25, 0.0;
  log.has_plan = true;
  log.plan.stamp_ns = plan_stamp_ns;
  log.plan.states = StateSamples::Zero(kStateSize, 2);
  return log;
}

TEST(SnapshotJson, MetaListsTheAgentsAndTheLinks) {
  const json meta = json::parse(metaJson(twoAgents(), PageMode::kReplay));
  EXPECT_EQ(meta["mode"], "replay");
  EXPECT_EQ(meta["scenario"], "two");
  EXPECT_EQ(meta["agents"], json::array({1, 2}));
  EXPECT_EQ(meta["links"], json::parse("[[1, 2]]"));
  EXPECT_DOUBLE_EQ(meta["r_min_m"].get<double>(), 5.0);
}

TEST(SnapshotJson, AFrameCarriesWhatThePageDraws) {
  FleetView view(twoAgents());
  view.add(withPlan(2, 3, 300'000'000), 0.0);
  const json frame = json::parse(frameJson(view.snapshot(0.0)));
  EXPECT_EQ(frame["step"], 3);
  ASSERT_EQ(frame["agents"].size(), 2u);
  EXPECT_EQ(frame["agents"][0]["heard"], false);
  const json& agent = frame["agents"][1];
  EXPECT_EQ(agent["id"], 2);
  EXPECT_EQ(agent["state"], "flying");
  EXPECT_DOUBLE_EQ(agent["x_m"].get<double>(), 1.2346);  // rounded to 0.1 mm
  EXPECT_DOUBLE_EQ(agent["y_m"].get<double>(), -2.0);
  EXPECT_DOUBLE_EQ(agent["theta_rad"].get<double>(), 0.25);
  EXPECT_TRUE(agent["plan_age_s"]["1"].is_null());  // NaN: nothing from 1 yet
  EXPECT_TRUE(agent["nearest_m"].is_null());
  EXPECT_EQ(agent["plan"].size(), 2u);
  EXPECT_TRUE(frame["closest"].is_null());
}

TEST(SnapshotJson, AReplaySendsAPlanOnlyWhenItChanged) {
  FleetView view(twoAgents());
  std::map<int, double> plan_stamps;
  view.add(withPlan(2, 3, 300'000'000), 0.0);
  EXPECT_TRUE(json::parse(frameJson(view.snapshot(0.0), &plan_stamps))["agents"][1].contains("plan"));
  AgentStepLog next = withPlan(2, 4, 300'000'000);
  next.has_plan = false;  // the plan of step 3 still stands
  view.add(next, 0.0);
  EXPECT_FALSE(json::parse(frameJson(view.snapshot(0.0), &plan_stamps))["agents"][1].contains("plan"));
  view.add(withPlan(2, 5, 500'000'000), 0.0);
  EXPECT_TRUE(json::parse(frameJson(view.snapshot(0.0), &plan_stamps))["agents"][1].contains("plan"));
  // Live frames (no plan_stamps) always carry it.
  EXPECT_TRUE(json::parse(frameJson(view.snapshot(0.0)))["agents"][1].contains("plan"));
}

}  // namespace
}  // namespace dnmpc::monitor
