// What dnmpc-monitor knows of a fleet: the newest step record of every agent, validated, and
// the snapshot both views draw (terminal_view.h, the web page through snapshot_json.h). Pure
// core: no DDS, no HTTP. The live monitor feeds it the agents' step logs as they arrive over
// DDS (monitor.h), the replay feeds it a run directory's rows (run_replay.h), so a live run and
// a recorded one produce the same snapshots.
//
// Records come from the network and are not trusted: a record of an agent not in the scenario,
// with a state or input that is not finite, a position beyond 1e6 m, a stamp that is not its
// step's (step x T, a step whose time fits in int64), or not newer than the agent's newest, is
// dropped and counted by reason; a packet event with an implausible time or age is ignored;
// a plan or a belief that is malformed (not finite, a size that does not fit) is dropped alone
// and counted, the record kept.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/bus/daemon_messages.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc::monitor {

// What the monitor takes from the scenario.
struct FleetLayout {
  std::string scenario_name;
  std::vector<int> agent_ids;                     // scenario order
  std::map<int, std::vector<int>> in_neighbours;  // per agent, ids it receives plans from
  double safety_radius_m = 5.0;                   // R_min
  double sample_time_s = 0.1;                     // T
};
FleetLayout fleetLayout(const ScenarioSettings& scenario);

inline constexpr double kNotAvailable = std::numeric_limits<double>::quiet_NaN();
// Positions farther from the origin than this are not a vehicle's (agent/packet validation's
// bound for plans).
inline constexpr double kMaxPositionM = 1e6;
// Points of a plan or a belief the monitor keeps at most (a horizon is N_p + 1 <= 682).
inline constexpr std::size_t kMaxPlanPoints = 1024;

struct Point2 {
  double x_m = 0.0;
  double y_m = 0.0;
};

struct NeighbourBelief {
  int neighbour_id = 0;
  std::vector<Point2> positions;  // the agent's decoded belief of the neighbour's plan
};

// One agent as the snapshot shows it.
struct AgentStatus {
  int id = 0;
  bool heard = false;         // a record of it was taken
  bool finished = false;      // its final record came (the run is over for it)
  std::uint64_t step = 0;     // of its newest record
  std::int64_t stamp_ns = 0;  // step x T
  double t_s = 0.0;           // stamp_ns in seconds
  State state = State::Zero();
  Input input = Input::Zero();
  double speed_mps = 0.0;
  double solve_ms = 0.0;           // newest solve's wall time
  double worst_solve_ms = 0.0;     // the worst seen
  std::uint64_t fallbacks = 0;     // steps seen whose input did not come from a solve
  bool fallback = false;           // the newest step's did not
  std::uint64_t overruns = 0;      // the agent's own count (real time; 0 in lockstep)
  std::uint64_t records = 0;       // records taken
  double wall_age_s = 0.0;         // wall time since its newest record arrived
  // Per in-neighbour (scenario order): the age of its newest accepted plan at this agent's step
  // [s]; NaN: none accepted yet.
  std::vector<std::pair<int, double>> plan_age_s;
  int nearest_id = -1;                  // nearest other vehicle (-1: none heard)
  double nearest_m = kNotAvailable;     // its distance
  std::vector<Point2> plan;             // newest own plan (every n-th step)
  double plan_stamp_s = kNotAvailable;  // its stamp
  std::vector<NeighbourBelief> beliefs;  // with the plan: what it took its neighbours' to be
  std::vector<int> delivered_from;      // origins whose plans it accepted in its newest step
};

struct PairDistance {
  int first_id = 0;
  int second_id = 0;
  double distance_m = 0.0;
};

// Records dropped, by reason ("unknown_agent", "not_finite", "bad_stamp", "stale",
// "implausible", "bad_plan", "bad_belief"); the keys are stable (docs/monitor.md).
using DropCounts = std::map<std::string, std::uint64_t>;

struct Snapshot {
  std::string scenario_name;
  double safety_radius_m = 0.0;
  std::uint64_t step = 0;  // the newest step any agent reported
  double t_s = 0.0;
  std::vector<AgentStatus> agents;  // scenario order, the unheard ones too
  std::optional<PairDistance> closest;   // among the heard agents
  std::vector<PairDistance> too_close;   // every pair closer than R_min
  std::uint64_t records = 0;             // taken
  // Steps of heard agents that never arrived (gaps between an agent's records): the reader is
  // best effort, so a record the network or a full socket lost stays lost.
  std::uint64_t missed_steps = 0;
  DropCounts dropped;
  bool all_finished = false;  // every agent sent its final record
};

class FleetView {
 public:
  explicit FleetView(FleetLayout layout);

  // Takes a record that arrived at wall time wall_s (any monotonic clock, seconds); returns
  // false when it was dropped (counted in drops()). A final record only marks the agent done.
  bool add(const AgentStepLog& log, double wall_s);
  // Counts a record dropped before it got here (e.g. the DDS reader's queue overflow).
  void countDrop(const std::string& reason, std::uint64_t count = 1);

  Snapshot snapshot(double wall_s) const;
  const DropCounts& drops() const { return drops_; }
  const FleetLayout& layout() const { return layout_; }

 private:
  struct Agent {
    AgentStatus status;
    double arrived_wall_s = 0.0;
    std::map<int, std::int64_t> newest_plan_stamp_ns;  // per origin accepted
  };
  bool drop(const std::string& reason);

  FleetLayout layout_;
  std::map<int, Agent> agents_;
  std::uint64_t records_ = 0;
  std::uint64_t missed_steps_ = 0;
  DropCounts drops_;
};

// Distance of two agents' positions in the plane [m].
double planarDistance(const State& a, const State& b);

}  // namespace dnmpc::monitor
