// The web page's data (tools/monitor/web/monitor.html reads exactly these keys): the fleet's
// fixed description ("meta": agents, links, R_min) and one frame per snapshot. Positions are
// rounded to 0.1 mm, which keeps a 50-agent frame near 100 kB; NaN is written as null.
#pragma once

#include <map>
#include <string>

#include "tools/monitor/fleet_view.h"

namespace dnmpc::monitor {

enum class PageMode { kLive, kReplay };

// {"mode", "scenario", "r_min_m", "sample_time_s", "agents": [ids], "links": [[from, to]]}:
// a link from an in-neighbour to the agent that receives its plans.
std::string metaJson(const FleetLayout& layout, PageMode mode);

// One frame: {"step", "t_s", "records", "dropped", "all_finished", "closest", "too_close",
// "agents": [{"id", "heard", "state", "step", "t_s", "x_m", "y_m", "theta_rad", "speed_mps",
// "solve_ms", "fallbacks", "overruns", "wall_age_s", "plan_age_s", "nearest_id", "nearest_m",
// "delivered_from", "plan_stamp_s", "plan", "beliefs"}]}. With `plan_stamps` (replay: the
// frames go out together) an agent's plan and beliefs are left out while its plan stamp is the
// one already in *plan_stamps, which is updated; the page keeps the last one it got.
std::string frameJson(const Snapshot& snapshot, std::map<int, double>* plan_stamps = nullptr);

}  // namespace dnmpc::monitor
