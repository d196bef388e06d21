#include "tools/monitor/snapshot_json.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "tools/monitor/terminal_view.h"

namespace dnmpc::monitor {
namespace {

using nlohmann::json;

json rounded(double value) {
  if (!std::isfinite(value)) return nullptr;
  return std::round(value * 1e4) / 1e4;
}

json points(const std::vector<Point2>& positions) {
  json list = json::array();
  for (const Point2& point : positions) list.push_back({rounded(point.x_m), rounded(point.y_m)});
  return list;
}

json pairJson(const PairDistance& pair) {
  return {{"a", pair.first_id}, {"b", pair.second_id}, {"distance_m", rounded(pair.distance_m)}};
}

}  // namespace

std::string metaJson(const FleetLayout& layout, PageMode mode) {
  json links = json::array();
  for (int id : layout.agent_ids) {
    for (int origin : layout.in_neighbours.at(id)) links.push_back({origin, id});
  }
  const json meta = {{"mode", mode == PageMode::kLive ? "live" : "replay"},
                     {"scenario", layout.scenario_name},
                     {"r_min_m", layout.safety_radius_m},
                     {"sample_time_s", layout.sample_time_s},
                     {"agents", layout.agent_ids},
                     {"links", links}};
  return meta.dump();
}

std::string frameJson(const Snapshot& snapshot, std::map<int, double>* plan_stamps) {
  json agents = json::array();
  for (const AgentStatus& agent : snapshot.agents) {
    json entry = {{"id", agent.id}, {"heard", agent.heard}, {"state", agentState(agent)}};
    if (agent.heard) {
      json ages = json::object();
      for (const auto& [origin, age_s] : agent.plan_age_s) {
        ages[std::to_string(origin)] = rounded(age_s);
      }
      entry.update({{"step", agent.step},
                    {"t_s", rounded(agent.t_s)},
                    {"x_m", rounded(agent.state(kX))},
                    {"y_m", rounded(agent.state(kY))},
                    {"theta_rad", rounded(agent.state(kTheta))},
                    {"speed_mps", rounded(agent.speed_mps)},
                    {"solve_ms", rounded(agent.solve_ms)},
                    {"fallbacks", agent.fallbacks},
                    {"overruns", agent.overruns},
                    {"wall_age_s", rounded(agent.wall_age_s)},
                    {"plan_age_s", ages},
                    {"nearest_id", agent.nearest_id},
                    {"nearest_m", rounded(agent.nearest_m)},
                    {"delivered_from", agent.delivered_from}});
      const bool same_plan = plan_stamps != nullptr && plan_stamps->count(agent.id) > 0 &&
                             plan_stamps->at(agent.id) == agent.plan_stamp_s;
      if (!agent.plan.empty() && !same_plan) {
        json beliefs = json::array();
        for (const NeighbourBelief& belief : agent.beliefs) {
          beliefs.push_back({{"id", belief.neighbour_id}, {"plan", points(belief.positions)}});
        }
        entry.update({{"plan_stamp_s", rounded(agent.plan_stamp_s)},
                      {"plan", points(agent.plan)},
                      {"beliefs", beliefs}});
        if (plan_stamps != nullptr) (*plan_stamps)[agent.id] = agent.plan_stamp_s;
      }
    }
    agents.push_back(std::move(entry));
  }
  json too_close = json::array();
  for (const PairDistance& pair : snapshot.too_close) too_close.push_back(pairJson(pair));
  const json frame = {{"step", snapshot.step},
                      {"t_s", rounded(snapshot.t_s)},
                      {"records", snapshot.records},
                      {"missed_steps", snapshot.missed_steps},
                      {"dropped", snapshot.dropped},
                      {"all_finished", snapshot.all_finished},
                      {"closest", snapshot.closest ? pairJson(*snapshot.closest) : json(nullptr)},
                      {"too_close", too_close},
                      {"agents", agents}};
  return frame.dump();
}

}  // namespace dnmpc::monitor
