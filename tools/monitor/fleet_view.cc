#include "tools/monitor/fleet_view.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "common/core/types.h"

namespace dnmpc::monitor {
namespace {

bool finitePosition(double x_m, double y_m) {
  return std::isfinite(x_m) && std::isfinite(y_m) && std::abs(x_m) <= kMaxPositionM &&
         std::abs(y_m) <= kMaxPositionM;
}

}  // namespace

FleetLayout fleetLayout(const ScenarioSettings& scenario) {
  FleetLayout layout;
  layout.scenario_name = scenario.name;
  layout.safety_radius_m = scenario.collision.safety_radius_m;
  layout.sample_time_s = scenario.horizon.sample_time_s;
  for (const AgentSettings& agent : scenario.agents) {
    layout.agent_ids.push_back(agent.id);
    layout.in_neighbours[agent.id] = agent.in_neighbours;
  }
  return layout;
}

double planarDistance(const State& a, const State& b) {
  return std::hypot(a(kX) - b(kX), a(kY) - b(kY));
}

FleetView::FleetView(FleetLayout layout) : layout_(std::move(layout)) {
  for (int id : layout_.agent_ids) {
    Agent& agent = agents_[id];
    agent.status.id = id;
    for (int origin : layout_.in_neighbours[id]) {
      agent.status.plan_age_s.emplace_back(origin, kNotAvailable);
    }
  }
}

bool FleetView::drop(const std::string& reason) {
  ++drops_[reason];
  return false;
}

void FleetView::countDrop(const std::string& reason, std::uint64_t count) {
  if (count > 0) drops_[reason] += count;
}

bool FleetView::add(const AgentStepLog& log, double wall_s) {
  const auto found = agents_.find(log.agent_id);
  if (found == agents_.end()) return drop("unknown_agent");
  Agent& agent = found->second;
  AgentStatus& status = agent.status;
  if (log.final_record) {
    status.finished = true;
    return true;
  }
  const AgentStepReport& report = log.report;
  if (!report.state.allFinite() || !report.input.allFinite() ||
      !std::isfinite(report.solve_time_s)) {
    return drop("not_finite");
  }
  if (!finitePosition(report.state(kX), report.state(kY))) return drop("implausible");
  const auto sample_time_ns =
      std::max<std::int64_t>(1, std::llround(layout_.sample_time_s * 1e9));
  // Steps whose time does not fit in int64 (with room for the plan ages below) are no run's.
  const auto max_step =
      static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max() / 4 / sample_time_ns);
  if (log.step > max_step ||
      report.stamp_ns != static_cast<std::int64_t>(log.step) * sample_time_ns) {
    return drop("bad_stamp");
  }
  if (status.heard && log.step <= status.step) return drop("stale");

  if (status.heard) missed_steps_ += log.step - status.step - 1;
  ++records_;
  ++status.records;
  status.heard = true;
  status.finished = false;  // a restarted agent's records start again
  status.step = log.step;
  status.stamp_ns = report.stamp_ns;
  status.t_s = static_cast<double>(report.stamp_ns) * 1e-9;
  status.state = report.state;
  status.input = report.input;
  status.speed_mps = std::hypot(report.state(kVx), report.state(kVy));
  status.solve_ms = report.solve_time_s * 1e3;
  status.worst_solve_ms = std::max(status.worst_solve_ms, status.solve_ms);
  status.fallback = report.fallback;
  if (report.fallback) ++status.fallbacks;
  status.overruns = log.overrun_count;
  agent.arrived_wall_s = wall_s;

  // Plans accepted in this step: the newest stamp per in-neighbour, and who delivered.
  status.delivered_from.clear();
  for (const PacketEvent& event : log.events) {
    if (event.kind != PacketEventKind::kAccepted || event.agent_id != log.agent_id) continue;
    auto age = std::find_if(status.plan_age_s.begin(), status.plan_age_s.end(),
                            [&](const auto& entry) { return entry.first == event.origin_id; });
    if (age == status.plan_age_s.end() || !std::isfinite(event.age_s) || event.age_s < 0.0 ||
        event.age_s > 1e6 || event.time_ns < 0 || event.time_ns > report.stamp_ns + sample_time_ns) {
      continue;  // not an in-neighbour's, or no plausible time and age: nothing to show
    }
    const std::int64_t stamp_ns =
        event.time_ns - static_cast<std::int64_t>(std::llround(event.age_s * 1e9));
    auto& newest = agent.newest_plan_stamp_ns[event.origin_id];
    newest = std::max(newest, stamp_ns);
    if (std::find(status.delivered_from.begin(), status.delivered_from.end(), event.origin_id) ==
        status.delivered_from.end()) {
      status.delivered_from.push_back(event.origin_id);
    }
  }
  for (auto& [origin, age_s] : status.plan_age_s) {
    const auto newest = agent.newest_plan_stamp_ns.find(origin);
    age_s = newest == agent.newest_plan_stamp_ns.end()
                ? kNotAvailable
                : static_cast<double>(report.stamp_ns - newest->second) * 1e-9;
  }

  if (log.has_plan) {
    const StateSamples& states = log.plan.states;
    bool good = states.rows() == kStateSize && states.cols() > 0 &&
                static_cast<std::size_t>(states.cols()) <= kMaxPlanPoints;
    std::vector<Point2> plan;
    for (Eigen::Index k = 0; good && k < states.cols(); ++k) {
      good = finitePosition(states(kX, k), states(kY, k));
      plan.push_back({states(kX, k), states(kY, k)});
    }
    if (good) {
      status.plan = std::move(plan);
      status.plan_stamp_s = static_cast<double>(log.plan.stamp_ns) * 1e-9;
    } else {
      drop("bad_plan");
    }
    status.beliefs.clear();
    for (const NeighbourPlanBelief& belief : log.neighbour_plans) {
      const std::size_t values = belief.positions_m.size();
      bool fits = agents_.count(belief.neighbour_id) > 0 && values % 2 == 0 && values > 0 &&
                  values / 2 <= kMaxPlanPoints;
      NeighbourBelief kept{belief.neighbour_id, {}};
      for (std::size_t i = 0; fits && i < values; i += 2) {
        fits = finitePosition(belief.positions_m[i], belief.positions_m[i + 1]);
        kept.positions.push_back({belief.positions_m[i], belief.positions_m[i + 1]});
      }
      if (fits) {
        status.beliefs.push_back(std::move(kept));
      } else {
        drop("bad_belief");
      }
    }
  }
  return true;
}

Snapshot FleetView::snapshot(double wall_s) const {
  Snapshot snapshot;
  snapshot.scenario_name = layout_.scenario_name;
  snapshot.safety_radius_m = layout_.safety_radius_m;
  snapshot.records = records_;
  snapshot.missed_steps = missed_steps_;
  snapshot.dropped = drops_;
  snapshot.all_finished = !layout_.agent_ids.empty();
  for (int id : layout_.agent_ids) {
    const Agent& agent = agents_.at(id);
    AgentStatus status = agent.status;
    status.wall_age_s = status.heard ? std::max(0.0, wall_s - agent.arrived_wall_s) : 0.0;
    snapshot.all_finished = snapshot.all_finished && status.finished;
    if (status.heard) snapshot.step = std::max(snapshot.step, status.step);
    snapshot.agents.push_back(std::move(status));
  }
  snapshot.t_s = static_cast<double>(snapshot.step) * layout_.sample_time_s;
  // Nearest neighbour of each agent and the pairs, from every heard agent's newest state.
  for (std::size_t i = 0; i < snapshot.agents.size(); ++i) {
    AgentStatus& a = snapshot.agents[i];
    if (!a.heard) continue;
    for (std::size_t j = i + 1; j < snapshot.agents.size(); ++j) {
      AgentStatus& b = snapshot.agents[j];
      if (!b.heard) continue;
      const double distance = planarDistance(a.state, b.state);
      if (a.nearest_id < 0 || distance < a.nearest_m) {
        a.nearest_id = b.id;
        a.nearest_m = distance;
      }
      if (b.nearest_id < 0 || distance < b.nearest_m) {
        b.nearest_id = a.id;
        b.nearest_m = distance;
      }
      const PairDistance pair{a.id, b.id, distance};
      if (!snapshot.closest || distance < snapshot.closest->distance_m) snapshot.closest = pair;
      if (distance < layout_.safety_radius_m) snapshot.too_close.push_back(pair);
    }
  }
  return snapshot;
}

}  // namespace dnmpc::monitor
