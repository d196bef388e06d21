// A bad packet is counted and dropped, never crashes an agent; relays forward the leader.
#include "agent/agent_core.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

#include "common/codec/codec_layout.h"
#include "common/codec/trajectory_encoder.h"
#include "common/ipopt/ipopt_solver.h"
#include "common/settings/scenario_yaml.h"

namespace dnmpc {
namespace {

ScenarioSettings paperWeak() {
  const char* root = std::getenv("DNMPC_SOURCE_DIR");
  return loadScenarioFile(std::string(root != nullptr ? root : ".") + "/scenarios/paper_weak.yaml");
}

// A straight eastward plan of `origin` from (x0_m, y0_m) at 3 m/s, encoded with the raw codec,
// stamped at stamp_ns.
TrajectoryPacket planPacketFrom(int origin, int sender, int hop, std::uint64_t sequence,
                                std::int64_t stamp_ns, double x0_m, double y0_m) {
  PlannedTrajectory plan;
  plan.stamp_ns = stamp_ns;
  plan.sample_time_s = 0.1;
  plan.states.setZero(kStateSize, 51);
  for (int k = 0; k <= 50; ++k) {
    plan.states(kX, k) = x0_m + 0.3 * k;
    plan.states(kVx, k) = 3.0;
    plan.states(kY, k) = y0_m;
  }
  CodecSettings raw;
  raw.kind = CodecKind::kRaw;
  TrajectoryPacket p;
  p.origin_id = origin;
  p.sender_id = sender;
  p.hop_count = hop;
  p.sequence = sequence;
  p.sent_ns = stamp_ns;
  p.trajectory = makeEncoder(raw)->encode(plan);
  return p;
}

// The same from where `origin` starts in paper_weak (origins not in it: from (-20, 5 id)), so
// that its first plan is plausible for a receiver (AgentCore holds it against that place).
TrajectoryPacket planPacket(int origin, int sender, int hop, std::uint64_t sequence,
                            std::int64_t stamp_ns) {
  static const ScenarioSettings scenario = paperWeak();
  for (const AgentSettings& agent : scenario.agents) {
    if (agent.id == origin) {
      return planPacketFrom(origin, sender, hop, sequence, stamp_ns, agent.initial_state(kX),
                            agent.initial_state(kY));
    }
  }
  return planPacketFrom(origin, sender, hop, sequence, stamp_ns, -20.0, 5.0 * origin);
}

std::string verdict(const AgentStepOutput& out) {
  const PacketEvent& e = out.events.front();  // a relay adds a "relayed" event after it
  return e.kind == PacketEventKind::kAccepted ? "accepted" : e.reason;
}

class AgentCoreReceiveTest : public ::testing::Test {
 protected:
  std::string receive(AgentCore& core, const TrajectoryPacket& packet, std::int64_t now_ns) {
    AgentStepOutput out;
    core.receive({packet}, now_ns, &out);
    last_ = out;
    return verdict(out);
  }
  ScenarioSettings scenario_ = paperWeak();
  AgentStepOutput last_;
};

TEST_F(AgentCoreReceiveTest, ValidatesEveryPacketAndDropsTheBadOnes) {
  // A4 hears only A2 (and the leader through A2).
  AgentCore core(scenario_, 4, std::make_unique<IpoptSolver>());
  const std::int64_t now = 500'000'000;
  EXPECT_EQ(receive(core, planPacket(9, 2, 0, 1, 0), now), "unknown_origin");
  EXPECT_EQ(receive(core, planPacket(3, 3, 0, 1, 0), now), "not_in_neighbour");
  EXPECT_EQ(receive(core, planPacket(1, 1, 0, 1, 0), now), "not_in_neighbour");
  EXPECT_EQ(receive(core, planPacket(2, 2, -1, 1, 0), now), "bad_hop");
  EXPECT_EQ(receive(core, planPacket(2, 2, 99, 1, 0), now), "bad_hop");
  EXPECT_EQ(receive(core, planPacket(3, 2, 1, 1, 0), now), "bad_hop")
      << "only the leader is relayed";
  EXPECT_EQ(receive(core, planPacket(2, 2, 0, 1, now + 1), now),
            "malformed: stamp or send time in the future");

  TrajectoryPacket nan_payload = planPacket(2, 2, 0, 1, 0);
  nan_payload.trajectory.payload[17] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(receive(core, nan_payload, now).rfind("malformed: ", 0), 0u);
  TrajectoryPacket short_payload = planPacket(2, 2, 0, 1, 0);
  short_payload.trajectory.payload.pop_back();
  EXPECT_EQ(receive(core, short_payload, now).rfind("malformed: ", 0), 0u);
  TrajectoryPacket bad_codec = planPacket(2, 2, 0, 1, 0);
  bad_codec.trajectory.codec = static_cast<CodecKind>(77);
  EXPECT_EQ(receive(core, bad_codec, now).rfind("malformed: ", 0), 0u);

  EXPECT_EQ(receive(core, planPacket(2, 2, 0, 3, 0), now), "accepted");
  EXPECT_EQ(receive(core, planPacket(2, 2, 0, 3, 0), now), "duplicate");
  EXPECT_EQ(receive(core, planPacket(2, 2, 0, 2, 0), now), "stale");
  EXPECT_EQ(receive(core, planPacket(1, 2, 1, 4, 0), now), "accepted") << "relayed leader plan";

  // After all that the agent still steps normally, with finite inputs within bounds.
  AgentStepOutput out;
  core.step(5, now, scenario_.agents[3].initial_state, &out);
  EXPECT_TRUE(out.input.allFinite());
  EXPECT_LE(out.input.cwiseAbs().maxCoeff(), scenario_.constraints.max_thrust_n + 1e-9);
  ASSERT_FALSE(out.outgoing.empty());
  EXPECT_EQ(out.outgoing.back().origin_id, 4);
  EXPECT_EQ(out.outgoing.back().sequence, 5u);
}

// neighbour_plans.csv logs what the controller used: each in-neighbour's decoded plan at the
// receiver's own horizon times, with the stamp of the plan it came from.
TEST_F(AgentCoreReceiveTest, NeighbourBeliefsAreTheReceivedPlansOnTheOwnHorizon) {
  AgentCore core(scenario_, 2, std::make_unique<IpoptSolver>());  // hears 1 and 3
  const AgentSettings& three = scenario_.agents[2];
  const std::int64_t now = 200'000'000;
  ASSERT_EQ(receive(core, planPacket(3, 3, 0, 1, 0), now), "accepted");
  AgentStepOutput out;
  core.step(2, now, scenario_.agents[1].initial_state, &out);
  std::vector<NeighbourPlanBelief> beliefs;
  core.neighbourPlanBeliefs(&beliefs);
  ASSERT_EQ(beliefs.size(), 1u);  // nothing heard from 1 yet
  EXPECT_EQ(beliefs[0].neighbour_id, 3);
  EXPECT_DOUBLE_EQ(beliefs[0].plan_stamp_s, 0.0);
  const int n = scenario_.horizon.prediction_steps;
  ASSERT_EQ(beliefs[0].positions_m.size(), 2u * static_cast<std::size_t>(n + 1));
  // The plan moves east at 3 m/s from A3's start; sample k is at 0.2 s + k T. Past the plan's
  // end (t > 5 s) the decoder goes on at the end's velocity, so the line continues.
  for (int k = 0; k <= n; ++k) {
    const double t = 0.2 + 0.1 * k;
    EXPECT_NEAR(beliefs[0].positions_m[2 * k], three.initial_state(kX) + 3.0 * t, 1e-4) << k;
    EXPECT_NEAR(beliefs[0].positions_m[2 * k + 1], three.initial_state(kY), 1e-4) << k;
  }
  ASSERT_EQ(receive(core, planPacket(1, 1, 0, 1, 100'000'000), now + 100'000'000), "accepted");
  core.step(3, now + 100'000'000, scenario_.agents[1].initial_state, &out);
  core.neighbourPlanBeliefs(&beliefs);
  ASSERT_EQ(beliefs.size(), 2u);
  EXPECT_EQ(beliefs[0].neighbour_id, 1);  // in the order of in_neighbours
  EXPECT_DOUBLE_EQ(beliefs[0].plan_stamp_s, 0.1);
  EXPECT_EQ(beliefs[1].neighbour_id, 3);
  EXPECT_DOUBLE_EQ(beliefs[1].plan_stamp_s, 0.0);
}

// The attacks of the hostile-participant table that reach the core: a forged leader plan far
// away with a high sequence number, absurd weights, a stamp of INT64_MIN. Each is dropped with
// its reason, nothing is relayed, and the genuine plans that follow are still accepted.
// The first plan an agent hears from an origin is held against the origin's initial state: a
// forgery 400 m away that arrives before any genuine plan is dropped, and cannot lock the
// genuine plans out (they would be "implausible" against it).
TEST_F(AgentCoreReceiveTest, AForgeryHeardFirstIsHeldAgainstTheOriginsInitialState) {
  AgentCore core(scenario_, 2, std::make_unique<IpoptSolver>());  // hears 1 and 3
  const std::int64_t now = 600'000'000;
  const State& start = scenario_.agents.at(0).initial_state;
  const TrajectoryPacket far =
      planPacketFrom(1, 1, 0, 1'000'000, 500'000'000, start(kX) + 400.0, start(kY));
  const std::string verdict_far = receive(core, far, now);
  EXPECT_EQ(verdict_far.rfind("implausible: starts ", 0), 0u) << verdict_far;
  EXPECT_NE(verdict_far.find("initial state"), std::string::npos) << verdict_far;
  EXPECT_EQ(receive(core, planPacket(1, 1, 0, 5, 500'000'000), now), "accepted");
}

TEST_F(AgentCoreReceiveTest, DropsPlansNoVehicleCouldFlyAndKeepsTheGenuineOnes) {
  AgentCore core(scenario_, 2, std::make_unique<IpoptSolver>());  // hears 1 and 3, relays 1
  const std::int64_t now = 1'000'000'000;
  EXPECT_EQ(receive(core, planPacket(1, 1, 0, 1, 500'000'000), now), "accepted");

  const TrajectoryPacket far = planPacketFrom(1, 1, 0, 1'000'000, 600'000'000, 400.0, 0.0);
  const std::string verdict_far = receive(core, far, now);
  EXPECT_EQ(verdict_far.rfind("implausible: starts ", 0), 0u) << verdict_far;
  EXPECT_EQ(last_.events.size(), 1u) << "an implausible plan is not relayed";

  TrajectoryPacket huge = planPacket(1, 1, 0, 2'000'000, 600'000'000);
  for (float& w : huge.trajectory.payload) w = 3e38f;
  const std::string verdict_huge = receive(core, huge, now);
  EXPECT_EQ(verdict_huge.rfind("implausible: ", 0), 0u) << verdict_huge;

  TrajectoryPacket fast = planPacket(3, 3, 0, 5, 600'000'000);
  for (std::size_t i = 1; i < fast.trajectory.payload.size(); i += kStateSize) {
    fast.trajectory.payload[i] = 100.0f;  // vx = 100 m/s > 1.5 x 40 m/s
  }
  EXPECT_EQ(receive(core, fast, now), "implausible: a speed above 1.5 x constraints.max_speed_mps");

  TrajectoryPacket ancient = planPacket(3, 3, 0, 6, 0);
  ancient.trajectory.stamp_ns = std::numeric_limits<std::int64_t>::min();
  EXPECT_EQ(receive(core, ancient, now), "bad_stamp");
  EXPECT_TRUE(std::isfinite(last_.events.front().age_s));

  // The genuine leader's next plan: not locked out by the forged sequence numbers.
  EXPECT_EQ(receive(core, planPacket(1, 1, 0, 2, 600'000'000), now), "accepted");
  EXPECT_EQ(receive(core, planPacket(3, 3, 0, 1, 600'000'000), now), "accepted");
}

// Sensed states stamped far from the receiver's clock are dropped and counted: two from the
// future would otherwise take both kept slots of an agent and hide its real states.
TEST(AgentCoreSenseTest, DropsStatesStampedFarFromTheClock) {
  const ScenarioSettings scenario = paperWeak();
  AgentCore core(scenario, 2, std::make_unique<IpoptSolver>());
  const std::int64_t now = 5'000'000'000;
  VehicleStateSample future;
  future.agent_id = 3;
  future.stamp_ns = now + 3'600'000'000'000LL;
  VehicleStateSample later_future = future;
  later_future.stamp_ns += 1;
  VehicleStateSample ancient = future;
  ancient.stamp_ns = std::numeric_limits<std::int64_t>::min();
  core.sense({future, later_future, ancient}, now);
  EXPECT_EQ(core.sensingDrops(), 3u);
  VehicleStateSample genuine = future;
  genuine.stamp_ns = now;
  core.sense({genuine}, now);
  EXPECT_EQ(core.sensingDrops(), 3u) << "a state stamped now is kept";
}

// collision.sensed_plan_correction: a neighbour's plan is shifted by where a state sensed
// after the plan began shows it to be off; a state older than the plan, or one beyond the
// sensing radius, shifts nothing.
TEST(AgentCoreSenseTest, ShiftsANeighboursPlanByWhereItsSensedStateShowsItOff) {
  const char* root = std::getenv("DNMPC_SOURCE_DIR");
  ScenarioSettings scenario =
      loadScenarioFile(std::string(root != nullptr ? root : ".") + "/scenarios/crossing.yaml");
  scenario.collision.sensed_plan_correction = true;
  const auto stepOnce = [&](std::int64_t sensed_stamp_ns, double own_x_m) {
    AgentCore core(scenario, 1, std::make_unique<IpoptSolver>());
    AgentStepOutput received;
    // Agent 2's plan, stamped 100 ms, from its initial place (x0, y0): x = x0 + 3 t', y = y0
    // (t' since the stamp).
    const double x0 = scenario.agents.at(1).initial_state(kX);
    const double y0 = scenario.agents.at(1).initial_state(kY);
    core.receive({planPacketFrom(2, 2, 0, 1, 100'000'000, x0, y0)}, 300'000'000, &received);
    EXPECT_EQ(verdict(received), "accepted");
    VehicleStateSample sensed;
    sensed.agent_id = 2;
    sensed.stamp_ns = sensed_stamp_ns;
    const double since_plan_s = static_cast<double>(sensed_stamp_ns - 100'000'000) * 1e-9;
    sensed.state << x0 + 3.0 * since_plan_s, 3.0, y0 + 1.5, 0.0, 0.0, 0.0;  // 1.5 m off
    core.sense({sensed}, 300'000'000);
    AgentStepOutput out;
    State own = scenario.agents[0].initial_state;
    own(kX) = own_x_m;
    core.step(3, 300'000'000, own, &out);
    EXPECT_TRUE(out.input.allFinite());
    return std::make_pair(core.sensedCorrections(), core.sensedCorrectionSum_m());
  };
  const auto shifted = stepOnce(200'000'000, 0.0);
  EXPECT_EQ(shifted.first, 1u);
  EXPECT_NEAR(shifted.second, 1.5, 1e-9);
  EXPECT_EQ(stepOnce(50'000'000, 0.0).first, 0u) << "sensed before the plan began";
  EXPECT_EQ(stepOnce(200'000'000, 30.0).first, 0u) << "beyond the 40 m sensing radius";
}

TEST_F(AgentCoreReceiveTest, RelaysTheLeaderToAgentsThatHearItOnlyThroughThis) {
  AgentCore a2(scenario_, 2, std::make_unique<IpoptSolver>());
  EXPECT_TRUE(a2.relaysLeader());
  const std::int64_t now = 300'000'000;
  EXPECT_EQ(receive(a2, planPacket(1, 1, 0, 2, 100'000'000), now), "accepted");
  ASSERT_EQ(last_.outgoing.size(), 1u);
  const TrajectoryPacket& relay = last_.outgoing.front();
  EXPECT_EQ(relay.origin_id, 1);
  EXPECT_EQ(relay.sender_id, 2);
  EXPECT_EQ(relay.hop_count, 1);
  EXPECT_EQ(relay.sent_ns, now) << "the second hop's delay starts when the relay sends";
  EXPECT_EQ(relay.trajectory.stamp_ns, 100'000'000) << "the plan's own stamp is kept";
  // A3 relays to A5, A1 relays to nobody.
  EXPECT_TRUE(AgentCore(scenario_, 3, std::make_unique<IpoptSolver>()).relaysLeader());
  EXPECT_FALSE(AgentCore(scenario_, 1, std::make_unique<IpoptSolver>()).relaysLeader());
  // A dropped leader packet is not relayed.
  EXPECT_EQ(receive(a2, planPacket(1, 1, 0, 2, 100'000'000), now), "duplicate");
  EXPECT_TRUE(last_.outgoing.empty());
  // The leader hears its own plan relayed back by A2: dropped, not stored.
  AgentCore a1(scenario_, 1, std::make_unique<IpoptSolver>());
  EXPECT_EQ(receive(a1, planPacket(1, 2, 1, 2, 100'000'000), now), "own_plan");
}

TEST(AgentCoreTest, RejectsAnIdThatIsNotInTheScenario) {
  EXPECT_THROW(AgentCore(paperWeak(), 42, std::make_unique<IpoptSolver>()), std::invalid_argument);
}

// A packet carries at most kMaxPayloadFloats (idl/dnmpc.idl): raw samples fit N_p = 681.
TEST(AgentCoreTest, RefusesACodecWhosePlansExceedThePacketsBound) {
  ScenarioSettings scenario = paperWeak();
  scenario.codec.kind = CodecKind::kRaw;
  scenario.horizon.prediction_steps = 682;
  try {
    AgentCore core(scenario, 1, std::make_unique<IpoptSolver>());
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("horizon.prediction_steps = 682"), std::string::npos)
        << error.what();
    EXPECT_NE(std::string(error.what()).find("needs 4098 payload floats"), std::string::npos)
        << error.what();
    EXPECT_NE(std::string(error.what()).find("at most 4096"), std::string::npos) << error.what();
  }
  scenario.horizon.prediction_steps = 681;  // 4092 floats: the longest raw horizon that fits
  EXPECT_EQ(payloadFloats(scenario.codec, 681), 4092);
  EXPECT_LE(payloadFloats(scenario.codec, 681), kMaxPayloadFloats);
}

}  // namespace
}  // namespace dnmpc
