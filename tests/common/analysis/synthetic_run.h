// Small run directories with hand-computable numbers, written through the real RunWriter so the
// tests also pin the writer/reader contract. Shared by the analysis and report tests.
#pragma once

#include <cstdint>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "common/bus/packets.h"
#include "common/rundir/run_writer.h"
#include "common/settings/scenario_settings.h"

namespace dnmpc::testing {

inline std::int64_t nanoseconds(double seconds) {
  return static_cast<std::int64_t>(seconds * 1e9 + (seconds >= 0 ? 0.5 : -0.5));
}

// A fresh directory under the system temp dir, removed first if it exists.
inline std::string freshDirectory(const std::string& name) {
  // Per process: ctest runs every case of a suite as its own process, in parallel.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("dnmpc_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// Leader 1 flies the mission (0, 0) -> (100, 0) -> (100, 100) at 2 m/s; follower 2 hears it and
// has the offset (-10, 0). T = 0.1 s, N_p = 10 (n N_p = 60 raw floats).
inline ScenarioSettings leaderFollowerScenario() {
  ScenarioSettings scenario;
  scenario.name = "synthetic_pair";
  scenario.duration_s = 1.0;
  scenario.horizon.sample_time_s = 0.1;
  scenario.horizon.prediction_steps = 10;
  scenario.horizon.control_steps = 5;
  scenario.mission.waypoints_m = {Vector2(0, 0), Vector2(100, 0), Vector2(100, 100)};
  scenario.mission.cruise_speed_mps = 2.0;
  AgentSettings leader;
  leader.id = 1;
  leader.role = AgentRole::kLeader;
  leader.in_neighbours = {2};
  AgentSettings follower;
  follower.id = 2;
  follower.role = AgentRole::kFollower;
  follower.formation_offset_m = Vector2(-10.0, 0.0);
  follower.in_neighbours = {1};
  scenario.agents = {leader, follower};
  return scenario;
}

// A report with the fields the metrics read; the rest keep their defaults.
inline AgentStepReport stepReport(int agent, double t_s, double x_m, double y_m) {
  AgentStepReport r;
  r.agent_id = agent;
  r.stamp_ns = nanoseconds(t_s);
  r.state << x_m, 2.0, y_m, 0.0, 0.0, 0.0;
  r.input << 1.0, 1.0;
  r.cost = 1.0;
  r.solve_time_s = 0.010;
  r.codec_rms_m = 0.1;
  r.codec_max_error_m = 0.2;
  r.payload_floats = 84;
  r.overhead_floats = 6;
  r.wire_bytes = 413;
  r.step_cpu_time_s = 0.020;
  return r;
}

inline PacketEvent packetEvent(PacketEventKind kind, double t_s, int agent, int origin,
                               double age_s, const std::string& reason = "", int hop = 0) {
  PacketEvent e;
  e.kind = kind;
  e.time_ns = nanoseconds(t_s);
  e.agent_id = agent;
  e.origin_id = origin;
  e.sender_id = hop > 0 ? agent : origin;
  e.hop_count = hop;
  e.age_s = age_s;
  e.wire_bytes = 413;
  e.reason = reason;
  return e;
}

// Writes scenario_yaml (may be empty: no scenario.yaml), the steps and the packets.
inline void writeRun(const std::string& directory, const std::string& scenario_yaml,
                     const std::vector<AgentStepReport>& steps,
                     const std::vector<PacketEvent>& packets) {
  RunWriter writer(directory, 0);
  if (!scenario_yaml.empty()) writer.writeScenarioYaml(scenario_yaml);
  for (const AgentStepReport& r : steps) writer.writeStep(r);
  for (const PacketEvent& e : packets) writer.writePacketEvent(e);
  writer.flush();
}

// Ten steps (t = 0 .. 0.9 s) of the leader-follower pair: the leader on its reference (x = 2 t,
// y = 0), the follower 3 m to the side of its goal (x = 2 t - 10, y = 3): a formation error of
// exactly 3 m and a separation of sqrt(109) m throughout. Every step costs 20 ms CPU. At t =
// 0.5 s the follower applies u_R = 6.5 N (0.5 N over the bound) and turns at 1.25 rad/s (0.25
// over). Packets: 20 sent; at agent 2 accepted with ages 0.1, 0.3, 0.5 s, dropped late (2.0 s)
// and malformed.
struct SyntheticPairRun {
  std::vector<AgentStepReport> steps;
  std::vector<PacketEvent> packets;
};

inline SyntheticPairRun syntheticPairRun() {
  SyntheticPairRun run;
  for (int k = 0; k < 10; ++k) {
    const double t = 0.1 * k;
    run.steps.push_back(stepReport(1, t, 2.0 * t, 0.0));
    AgentStepReport follower = stepReport(2, t, 2.0 * t - 10.0, 3.0);
    follower.cost = 4.0;
    if (k == 5) {
      follower.input << 6.5, -2.0;
      follower.state(kOmega) = 1.25;
    }
    run.steps.push_back(follower);
    run.packets.push_back(packetEvent(PacketEventKind::kSent, t, 1, 1, 0.0));
    run.packets.push_back(packetEvent(PacketEventKind::kSent, t, 2, 2, 0.0));
  }
  run.packets.push_back(packetEvent(PacketEventKind::kAccepted, 0.2, 2, 1, 0.1));
  run.packets.push_back(packetEvent(PacketEventKind::kAccepted, 0.5, 2, 1, 0.3));
  run.packets.push_back(packetEvent(PacketEventKind::kAccepted, 0.9, 2, 1, 0.5));
  run.packets.push_back(packetEvent(PacketEventKind::kDropped, 0.9, 2, 1, 2.0, "late"));
  run.packets.push_back(
      packetEvent(PacketEventKind::kDropped, 0.9, 2, 1, 0.1, "malformed: payload size"));
  return run;
}

}  // namespace dnmpc::testing
