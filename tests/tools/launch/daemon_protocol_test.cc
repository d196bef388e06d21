// The rules the daemons, the recorder and the launcher share (agent/daemon_protocol.h).
#include "agent/daemon_protocol.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <stdexcept>

#include "common/core/vehicle_model.h"
#include "common/settings/scenario_yaml.h"

namespace dnmpc {
namespace {

ScenarioSettings paperWeak() {
  const char* root = std::getenv("DNMPC_SOURCE_DIR");
  return loadScenarioFile(std::string(root != nullptr ? root : ".") + "/scenarios/paper_weak.yaml");
}

// A vehicle left without input drifts: it keeps the step its last input made, then coasts
// with zero thrust, losing speed to the damping, along its heading.
TEST(DaemonProtocol, AResumedVehicleHasDriftedWithoutInputSinceItsLastRecord) {
  const ScenarioSettings scenario = paperWeak();
  const AgentSettings& agent = scenario.agents.at(2);
  const VehicleModel model(agent.vehicle, scenario.horizon.sample_time_s);
  ResumePoint point;
  point.agent_id = agent.id;
  point.recorded = true;
  point.step = 10;
  point.state << 5.0, 1.2, -3.0, 0.4, 0.3, 0.0;  // heading 0.3 rad, moving at 1.26 m/s
  point.input << 0.8, 0.8;
  // One step on: exactly the step its last input made.
  EXPECT_EQ(resumeState(scenario, point, 11), model.step(point.state, point.input));
  // Thirty steps on: slower, farther along, and no thrust has turned it.
  const State after = resumeState(scenario, point, 41);
  const State first = model.step(point.state, point.input);
  const double speed_first = std::hypot(first(1), first(3));
  const double speed_after = std::hypot(after(1), after(3));
  EXPECT_LT(speed_after, speed_first);
  EXPECT_GT(speed_after, 0.0);
  EXPECT_GT(after(0), first(0));
  EXPECT_GT(after(2), first(2));
  EXPECT_NEAR(after(4), first(4), 1e-12);
  // Without a recorded step: from the scenario's initial state at step 0.
  ResumePoint unrecorded;
  unrecorded.agent_id = agent.id;
  EXPECT_EQ(resumeState(scenario, unrecorded, 0), agent.initial_state);
  EXPECT_EQ(resumeState(scenario, unrecorded, 1), model.step(agent.initial_state, Input::Zero()));
  // Not after the last record, or an agent of another scenario: refused.
  EXPECT_THROW(resumeState(scenario, point, 10), std::invalid_argument);
  point.agent_id = 99;
  EXPECT_THROW(resumeState(scenario, point, 20), std::invalid_argument);
}

TEST(DaemonProtocol, ParticipantNamesCarryThePartition) {
  EXPECT_EQ(agentParticipantName(3, ""), "dnmpc_agent_3");
  EXPECT_EQ(agentParticipantName(3, "run7"), "dnmpc_agent_3@run7");
  EXPECT_EQ(recorderParticipantName(""), "dnmpc_record");
  EXPECT_EQ(recorderParticipantName("run7"), "dnmpc_record@run7");
}

TEST(DaemonProtocol, StepCountAndSampleTimeAsTheClosedLoop) {
  ScenarioSettings scenario = paperWeak();
  EXPECT_EQ(runStepCount(scenario, -1.0), 800u);  // 80 s at T = 0.1 s
  EXPECT_EQ(runStepCount(scenario, 3.0), 30u);    // 3.0 / 0.1 is 29.999... in doubles
  EXPECT_EQ(runStepCount(scenario, 0.05), 0u);
  EXPECT_EQ(sampleTimeNs(scenario), 100'000'000);
  // Weak topology: 1 hears 2, 3; 2 hears 1, 3; 3 hears 1, 2; 4 hears 2; 5 hears 3.
  EXPECT_EQ(trajectoryReaderCount(scenario, 1), 2);
  EXPECT_EQ(trajectoryReaderCount(scenario, 2), 3);
  EXPECT_EQ(trajectoryReaderCount(scenario, 4), 0);
  scenario.agents[0].in_neighbours.clear();
  EXPECT_EQ(trajectoryReaderCount(scenario, 2), 2);
}

TEST(DaemonProtocol, MissionComesFromTheScenarioAndMismatchesAreNamed) {
  const ScenarioSettings scenario = paperWeak();
  const MissionMessage mission = missionFromScenario(scenario);
  EXPECT_EQ(mission.leader_id, 1);
  EXPECT_EQ(mission.agent_ids, (std::vector<std::int32_t>{1, 2, 3, 4, 5}));
  ASSERT_EQ(mission.formation_offsets_m.size(), 5u);
  EXPECT_EQ(mission.formation_offsets_m[3], scenario.agents[3].formation_offset_m);
  EXPECT_EQ(missionMismatch(mission, mission), "");

  MissionMessage other = mission;
  other.waypoints_m[2].y() += 1.0;
  EXPECT_NE(missionMismatch(mission, other).find("waypoint 2"), std::string::npos);
  other = mission;
  other.cruise_speed_mps = 4.0;
  EXPECT_NE(missionMismatch(mission, other).find("cruise speed"), std::string::npos);
  other = mission;
  other.formation_offsets_m[4].x() = 0.0;
  EXPECT_NE(missionMismatch(mission, other).find("formation offset of agent 5"), std::string::npos);
  other = mission;
  other.agent_ids.pop_back();
  EXPECT_NE(missionMismatch(mission, other).find("agents [1, 2, 3, 4]"), std::string::npos);
  other = mission;
  other.leader_id = 2;
  EXPECT_NE(missionMismatch(mission, other).find("leader id 2"), std::string::npos);

  ScenarioSettings leaderless = scenario;
  for (AgentSettings& agent : leaderless.agents) agent.role = AgentRole::kIndependent;
  EXPECT_THROW(missionFromScenario(leaderless), std::invalid_argument);
}

// A live change (dnmpc-mission) is checked against the mission in force: every reason the
// leader refuses one is named; agents may come in another order, their offsets with them.
TEST(DaemonProtocol, AMissionChangeTheFleetCannotTakeIsRefusedWithItsReason) {
  const MissionMessage current = missionFromScenario(paperWeak());
  MissionMessage change = current;
  change.mission_id = 1;
  change.waypoints_m = {Vector2(50.0, 20.0)};
  std::reverse(change.agent_ids.begin(), change.agent_ids.end());
  std::reverse(change.formation_offsets_m.begin(), change.formation_offsets_m.end());
  EXPECT_EQ(missionChangeProblem(current, change), "");
  EXPECT_EQ(offsetsById(change).at(4), current.formation_offsets_m[3]);
  const auto problem = [&](const std::function<void(MissionMessage*)>& edit) {
    MissionMessage bad = change;
    edit(&bad);
    return missionChangeProblem(current, bad);
  };
  EXPECT_NE(problem([](MissionMessage* m) { m->mission_id = 0; }).find("mission_id 0"),
            std::string::npos);
  EXPECT_NE(problem([](MissionMessage* m) { m->leader_id = 2; }).find("leader 2"),
            std::string::npos);
  EXPECT_NE(problem([](MissionMessage* m) { m->agent_ids.back() = 9; }).find("agents"),
            std::string::npos);
  EXPECT_NE(problem([](MissionMessage* m) { m->formation_offsets_m.pop_back(); })
                .find("formation offsets: 4 for 5 agents"),
            std::string::npos);
  EXPECT_NE(problem([](MissionMessage* m) { m->waypoints_m.clear(); }).find("waypoints_m: none"),
            std::string::npos);
  EXPECT_NE(problem([](MissionMessage* m) { m->waypoints_m[0].x() = std::nan(""); })
                .find("not finite"),
            std::string::npos);
  EXPECT_NE(problem([](MissionMessage* m) {
              m->formation_offsets_m[1].y() = std::numeric_limits<double>::infinity();
            }).find("formation_offset_m"),
            std::string::npos);
  EXPECT_NE(problem([](MissionMessage* m) { m->cruise_speed_mps = 4.0; }).find("cruise_speed"),
            std::string::npos);
}

TrajectoryPacket packet(int origin, int sender, int hop, std::uint64_t sequence) {
  TrajectoryPacket p;
  p.origin_id = origin;
  p.sender_id = sender;
  p.hop_count = hop;
  p.sequence = sequence;
  return p;
}

TEST(DaemonProtocol, ArrivalsAreOrderedAsTheInMemoryBusDeliversThem) {
  // Senders in scenario order (5, 2, 3); each sender's relays (sequence order) before its own.
  std::vector<TrajectoryPacket> packets = {packet(3, 3, 0, 7), packet(1, 2, 1, 6),
                                           packet(2, 2, 0, 7), packet(1, 2, 1, 5),
                                           packet(5, 5, 0, 7), packet(9, 9, 0, 1)};
  sortAsInMemoryBus({5, 2, 3}, &packets);
  ASSERT_EQ(packets.size(), 6u);
  EXPECT_EQ(packets[0].sender_id, 5);
  EXPECT_EQ(packets[1].sequence, 5u);  // sender 2's relays first, in sequence order
  EXPECT_EQ(packets[2].sequence, 6u);
  EXPECT_EQ(packets[3].origin_id, 2);  // then its own
  EXPECT_EQ(packets[4].sender_id, 3);
  EXPECT_EQ(packets[5].sender_id, 9);  // an unknown sender last
}

PacketEvent heard(PacketEventKind kind, int sender, std::int64_t time_ns) {
  PacketEvent e;
  e.kind = kind;
  e.sender_id = sender;
  e.origin_id = sender;
  e.time_ns = time_ns;
  return e;
}

TEST(DaemonProtocol, ANeighbourUnheardForLongerThanTheThresholdIsSilent) {
  NeighbourWatch watch({2, 3}, 1.5);
  EXPECT_TRUE(watch.silent(1'000'000'000).empty());
  watch.observe({heard(PacketEventKind::kAccepted, 2, 1'000'000'000),
                 heard(PacketEventKind::kDropped, 3, 1'100'000'000),
                 heard(PacketEventKind::kSent, 2, 9'000'000'000),        // not hearing
                 heard(PacketEventKind::kAccepted, 7, 9'000'000'000)});  // not a neighbour
  EXPECT_TRUE(watch.silent(2'500'000'000).empty());
  EXPECT_EQ(watch.silent(2'550'000'000), (std::vector<std::int32_t>{2}));
  const std::vector<NeighbourWatch::Change> first = watch.changes(2'700'000'000);
  ASSERT_EQ(first.size(), 2u);
  EXPECT_EQ(first[0].neighbour_id, 2);
  EXPECT_TRUE(first[0].silent);
  EXPECT_NEAR(first[0].unheard_s, 1.7, 1e-9);
  EXPECT_TRUE(watch.changes(2'800'000'000).empty());  // reported once
  watch.observe({heard(PacketEventKind::kAccepted, 2, 2'900'000'000)});
  const std::vector<NeighbourWatch::Change> back = watch.changes(2'900'000'000);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].neighbour_id, 2);
  EXPECT_FALSE(back[0].silent);
}

}  // namespace
}  // namespace dnmpc
