#include "agent/daemon_protocol.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "agent/vehicle_simulator.h"
#include "common/settings/scenario_graph.h"

namespace dnmpc {
namespace {

std::string withPartition(const std::string& base, const std::string& partition) {
  return partition.empty() ? base : base + "@" + partition;
}

std::string numberText(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string point(const Vector2& p) {
  std::ostringstream out;
  out.precision(17);
  out << "(" << p.x() << ", " << p.y() << ")";
  return out.str();
}

}  // namespace

std::string agentParticipantName(int agent_id, const std::string& partition) {
  return withPartition("dnmpc_agent_" + std::to_string(agent_id), partition);
}

std::string recorderParticipantName(const std::string& partition) {
  return withPartition("dnmpc_record", partition);
}

std::string simulatorParticipantName(const std::string& partition) {
  return withPartition("dnmpc_sim", partition);
}

std::string missionToolParticipantName(const std::string& partition) {
  return withPartition("dnmpc_mission", partition);
}

std::int64_t unixNow_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::uint64_t runStepCount(const ScenarioSettings& scenario, double duration_s) {
  const double run_s = duration_s >= 0.0 ? duration_s : scenario.duration_s;
  return static_cast<std::uint64_t>(std::floor(run_s / scenario.horizon.sample_time_s + 1e-9));
}

std::int64_t sampleTimeNs(const ScenarioSettings& scenario) {
  return static_cast<std::int64_t>(std::llround(scenario.horizon.sample_time_s * 1e9));
}

int trajectoryReaderCount(const ScenarioSettings& scenario, int agent_id) {
  return static_cast<int>(std::count_if(
      scenario.agents.begin(), scenario.agents.end(), [&](const AgentSettings& agent) {
        return std::find(agent.in_neighbours.begin(), agent.in_neighbours.end(), agent_id) !=
               agent.in_neighbours.end();
      }));
}

MissionMessage missionFromScenario(const ScenarioSettings& scenario) {
  const int leader = leaderId(scenario);
  if (leader < 0) {
    throw std::invalid_argument("scenario '" + scenario.name +
                                "' has no leader; a mission needs an agent with role leader");
  }
  MissionMessage mission;
  mission.leader_id = leader;
  mission.cruise_speed_mps = scenario.mission.cruise_speed_mps;
  mission.waypoints_m = scenario.mission.waypoints_m;
  for (const AgentSettings& agent : scenario.agents) {
    mission.agent_ids.push_back(agent.id);
    mission.formation_offsets_m.push_back(agent.formation_offset_m);
  }
  return mission;
}

State resumeState(const ScenarioSettings& scenario, const ResumePoint& point, std::uint64_t step) {
  const auto agent = std::find_if(scenario.agents.begin(), scenario.agents.end(),
                                  [&](const AgentSettings& a) { return a.id == point.agent_id; });
  if (agent == scenario.agents.end()) {
    throw std::invalid_argument("resume point of agent " + std::to_string(point.agent_id) +
                                ", which is not in scenario '" + scenario.name + "'");
  }
  if (point.recorded && step <= point.step) {
    throw std::invalid_argument("agent " + std::to_string(point.agent_id) + " resumes at step " +
                                std::to_string(step) + ", not after its last recorded step " +
                                std::to_string(point.step));
  }
  const VehicleSimulator plant(scenario, point.agent_id);
  State x = agent->initial_state;
  std::uint64_t from = 0;
  if (point.recorded) {
    x = plant.step(point.step, point.state, point.input);
    from = point.step + 1;
  }
  for (std::uint64_t n = from; n < step; ++n) x = plant.step(n, x, Input::Zero());
  return x;
}

std::string missionChangeProblem(const MissionMessage& current, const MissionMessage& change) {
  if (change.mission_id <= current.mission_id) {
    return "mission_id " + std::to_string(change.mission_id) + " is not above the one in force (" +
           std::to_string(current.mission_id) + ")";
  }
  if (change.leader_id != current.leader_id) {
    return "leader " + std::to_string(change.leader_id) + ", the fleet's is " +
           std::to_string(current.leader_id);
  }
  std::vector<std::int32_t> ids = change.agent_ids;
  std::vector<std::int32_t> fleet = current.agent_ids;
  std::sort(ids.begin(), ids.end());
  std::sort(fleet.begin(), fleet.end());
  if (ids != fleet) return "agents: not the fleet's (the same ids, each once, are needed)";
  if (change.formation_offsets_m.size() != change.agent_ids.size()) {
    return "formation offsets: " + std::to_string(change.formation_offsets_m.size()) + " for " +
           std::to_string(change.agent_ids.size()) + " agents";
  }
  if (change.waypoints_m.empty()) return "mission.waypoints_m: none";
  for (const Vector2& p : change.waypoints_m) {
    if (!p.allFinite()) return "mission.waypoints_m: a coordinate that is not finite";
  }
  for (const Vector2& p : change.formation_offsets_m) {
    if (!p.allFinite()) return "formation_offset_m: a coordinate that is not finite";
  }
  if (change.cruise_speed_mps != current.cruise_speed_mps) {
    return "mission.cruise_speed_mps " + numberText(change.cruise_speed_mps) +
           " m/s: a running fleet keeps " + numberText(current.cruise_speed_mps) +
           " m/s (its terminal ingredients are designed at it)";
  }
  return "";
}

std::map<int, Vector2> offsetsById(const MissionMessage& mission) {
  std::map<int, Vector2> offsets;
  for (std::size_t i = 0; i < mission.agent_ids.size() && i < mission.formation_offsets_m.size();
       ++i) {
    offsets[mission.agent_ids[i]] = mission.formation_offsets_m[i];
  }
  return offsets;
}

std::string missionMismatch(const MissionMessage& expected, const MissionMessage& received) {
  if (received.leader_id != expected.leader_id) {
    return "leader id " + std::to_string(received.leader_id) + ", expected " +
           std::to_string(expected.leader_id);
  }
  if (received.cruise_speed_mps != expected.cruise_speed_mps) {
    return "cruise speed " + std::to_string(received.cruise_speed_mps) + " m/s, expected " +
           std::to_string(expected.cruise_speed_mps) + " m/s";
  }
  if (received.waypoints_m.size() != expected.waypoints_m.size()) {
    return std::to_string(received.waypoints_m.size()) + " waypoints, expected " +
           std::to_string(expected.waypoints_m.size());
  }
  for (std::size_t i = 0; i < expected.waypoints_m.size(); ++i) {
    if (received.waypoints_m[i] != expected.waypoints_m[i]) {
      return "waypoint " + std::to_string(i) + " is " + point(received.waypoints_m[i]) +
             ", expected " + point(expected.waypoints_m[i]);
    }
  }
  if (received.agent_ids != expected.agent_ids ||
      received.formation_offsets_m.size() != received.agent_ids.size()) {
    std::string ids;
    for (int id : received.agent_ids) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
    std::string wanted;
    for (int id : expected.agent_ids) wanted += (wanted.empty() ? "" : ", ") + std::to_string(id);
    return "agents [" + ids + "] with " + std::to_string(received.formation_offsets_m.size()) +
           " formation offsets, expected agents [" + wanted + "] with as many offsets";
  }
  for (std::size_t i = 0; i < expected.formation_offsets_m.size(); ++i) {
    if (received.formation_offsets_m[i] != expected.formation_offsets_m[i]) {
      return "formation offset of agent " + std::to_string(expected.agent_ids[i]) + " is " +
             point(received.formation_offsets_m[i]) + ", expected " +
             point(expected.formation_offsets_m[i]);
    }
  }
  return "";
}

void sortAsInMemoryBus(const std::vector<int>& scenario_order,
                       std::vector<TrajectoryPacket>* packets) {
  auto rank = [&](int sender_id) {
    const auto at = std::find(scenario_order.begin(), scenario_order.end(), sender_id);
    return static_cast<std::size_t>(at - scenario_order.begin());  // unknown senders last
  };
  // AgentCore::receive appends relays in release order, in which accepted copies of one
  // origin have increasing sequence numbers; step() appends the own packet last.
  std::stable_sort(packets->begin(), packets->end(),
                   [&](const TrajectoryPacket& a, const TrajectoryPacket& b) {
                     const bool a_own = a.origin_id == a.sender_id && a.hop_count == 0;
                     const bool b_own = b.origin_id == b.sender_id && b.hop_count == 0;
                     return std::make_tuple(rank(a.sender_id), a_own, a.sequence) <
                            std::make_tuple(rank(b.sender_id), b_own, b.sequence);
                   });
}

NeighbourWatch::NeighbourWatch(std::vector<int> in_neighbours, double silence_threshold_s)
    : in_neighbours_(std::move(in_neighbours)),
      threshold_ns_(static_cast<std::int64_t>(std::llround(silence_threshold_s * 1e9))) {
  for (int id : in_neighbours_) {
    last_heard_ns_[id] = 0;
    reported_silent_[id] = false;
  }
}

void NeighbourWatch::observe(const std::vector<PacketEvent>& events) {
  for (const PacketEvent& e : events) {
    if (e.kind != PacketEventKind::kAccepted && e.kind != PacketEventKind::kDropped) continue;
    const auto known = last_heard_ns_.find(e.sender_id);
    if (known != last_heard_ns_.end()) known->second = std::max(known->second, e.time_ns);
  }
}

std::vector<std::int32_t> NeighbourWatch::silent(std::int64_t now_ns) const {
  std::vector<std::int32_t> result;
  for (int id : in_neighbours_) {
    if (now_ns - last_heard_ns_.at(id) > threshold_ns_) result.push_back(id);
  }
  return result;
}

std::vector<NeighbourWatch::Change> NeighbourWatch::changes(std::int64_t now_ns) {
  std::vector<Change> result;
  for (int id : in_neighbours_) {
    const std::int64_t unheard_ns = now_ns - last_heard_ns_.at(id);
    const bool silent_now = unheard_ns > threshold_ns_;
    if (silent_now != reported_silent_[id]) {
      reported_silent_[id] = silent_now;
      result.push_back({id, silent_now, static_cast<double>(unheard_ns) * 1e-9});
    }
  }
  return result;
}

}  // namespace dnmpc
