#include "common/dds/conversions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/dds/endpoints.h"
#include "tests/common/dds/cdr_round_trip.h"

namespace dnmpc {
namespace {

TrajectoryPacket makePacket(int payload_size, int normalisation_size) {
  TrajectoryPacket packet;
  packet.origin_id = 4;
  packet.sender_id = 2;
  packet.hop_count = 1;
  packet.sequence = 0x1234567890ull;
  packet.trajectory.codec = CodecKind::kNeuralNetwork;
  packet.trajectory.stamp_ns = -1'234'567'890'123ll;
  packet.trajectory.sample_time_s = 0.1;
  packet.trajectory.horizon_steps = 50;
  for (int i = 0; i < payload_size; ++i) packet.trajectory.payload.push_back(0.25f * i - 3.0f);
  for (int i = 0; i < normalisation_size; ++i) {
    packet.trajectory.normalisation.push_back(1.0f / (i + 1));
  }
  packet.trajectory.error_bound_m = 0.042f;
  return packet;
}

void expectEqual(const TrajectoryPacket& expected, const TrajectoryPacket& actual) {
  EXPECT_EQ(expected.origin_id, actual.origin_id);
  EXPECT_EQ(expected.sender_id, actual.sender_id);
  EXPECT_EQ(expected.hop_count, actual.hop_count);
  EXPECT_EQ(expected.sequence, actual.sequence);
  EXPECT_EQ(expected.trajectory.codec, actual.trajectory.codec);
  EXPECT_EQ(expected.trajectory.stamp_ns, actual.trajectory.stamp_ns);
  EXPECT_EQ(expected.trajectory.sample_time_s, actual.trajectory.sample_time_s);
  EXPECT_EQ(expected.trajectory.horizon_steps, actual.trajectory.horizon_steps);
  EXPECT_EQ(expected.trajectory.payload, actual.trajectory.payload);
  EXPECT_EQ(expected.trajectory.normalisation, actual.trajectory.normalisation);
  EXPECT_EQ(expected.trajectory.error_bound_m, actual.trajectory.error_bound_m);
  EXPECT_EQ(expected.signature, actual.signature);
}

using testing::throughCdr;

TEST(TrajectoryPacketConversion, RoundTripKeepsEveryField) {
  TrajectoryPacket packet = makePacket(84, 12);
  packet.signature = {0x30, 0x45, 0x02, 0x21, 0xff, 0x00, 0x7f};
  dnmpc_idl::TrajectoryPacket idl;
  toIdl(packet, &idl);
  EXPECT_EQ(idl.origin_id(), 4);
  EXPECT_EQ(idl.sender_id(), 2);
  EXPECT_EQ(idl.codec_id(), 1);
  EXPECT_EQ(idl.payload().size(), 84u);
  TrajectoryPacket back;
  fromIdl(idl, &back);
  expectEqual(packet, back);
  expectEqual(packet, throughCdr(packet));
}

TEST(TrajectoryPacketConversion, FromIdlCopiesUntrustedSizesAndCodecIdsAsTheyAre) {
  // A packet from the network may carry anything; validation is the decoder's job.
  dnmpc_idl::TrajectoryPacket idl;
  idl.codec_id(200);
  idl.horizon_steps(-5);
  idl.payload() = {1.0f, std::numeric_limits<float>::quiet_NaN()};
  TrajectoryPacket packet = makePacket(84, 12);  // stale buffers must be replaced, not kept
  fromIdl(idl, &packet);
  EXPECT_EQ(static_cast<int>(packet.trajectory.codec), 200);
  EXPECT_EQ(packet.trajectory.horizon_steps, -5);
  ASSERT_EQ(packet.trajectory.payload.size(), 2u);
  EXPECT_TRUE(std::isnan(packet.trajectory.payload[1]));
  EXPECT_TRUE(packet.trajectory.normalisation.empty());
}

TEST(TrajectoryPacketConversion, WireSizeOfThePapersCodecPacket) {
  // 84 network parameters + 12 normalisation floats. CDR: encapsulation 4, four ids and the
  // sequence number 24 (with padding), stamp 8, sample time 8, horizon 4, codec 1 (+3 pad),
  // two sequences 4 + 336 and 4 + 48, error bound 4, an empty signature 4: 452 bytes.
  const TrajectoryPacket packet = makePacket(84, 12);
  const std::uint32_t size_bytes = serializedSizeBytes(packet);
  EXPECT_EQ(size_bytes, 452u);
  ::testing::Test::RecordProperty("trajectory_packet_84_12_serialized_bytes",
                                  std::to_string(size_bytes));
  // Every extra payload float costs exactly 4 bytes: no per-element overhead.
  EXPECT_EQ(serializedSizeBytes(makePacket(85, 12)), size_bytes + 4);
  // A signature (DER ECDSA P-256, 70 to 72 bytes) costs its bytes.
  TrajectoryPacket signed_packet = packet;
  signed_packet.signature.assign(71, 0x5a);
  EXPECT_EQ(serializedSizeBytes(signed_packet), size_bytes + 71);
}

TEST(AgentStepReportConversion, RoundTripKeepsEveryField) {
  AgentStepReport report;
  report.agent_id = 3;
  report.stamp_ns = 987'654'321;
  report.state << 1.0, 2.0, 3.0, 4.0, 0.5, -0.25;
  report.input << 5.5, -6.0;
  report.cost = 12.5;
  report.potential = 0.125;
  report.solver_status = -2;
  report.iterations = 17;
  report.solve_time_s = 0.0123;
  report.fallback = true;

  dnmpc_idl::AgentStepReport idl;
  toIdl(report, &idl);
  EXPECT_EQ(idl.state().y_m(), 3.0);  // order x, vx, y, vy, theta, omega
  EXPECT_EQ(idl.state().omega_radps(), -0.25);
  EXPECT_EQ(idl.input().left_thrust_n(), -6.0);
  for (const AgentStepReport& back : {throughCdr(report), [&] {
                                        AgentStepReport converted;
                                        fromIdl(idl, &converted);
                                        return converted;
                                      }()}) {
    EXPECT_EQ(back.agent_id, report.agent_id);
    EXPECT_EQ(back.stamp_ns, report.stamp_ns);
    EXPECT_EQ(back.state, report.state);
    EXPECT_EQ(back.input, report.input);
    EXPECT_EQ(back.cost, report.cost);
    EXPECT_EQ(back.potential, report.potential);
    EXPECT_EQ(back.solver_status, report.solver_status);
    EXPECT_EQ(back.iterations, report.iterations);
    EXPECT_EQ(back.solve_time_s, report.solve_time_s);
    EXPECT_EQ(back.fallback, report.fallback);
  }
}

TEST(VehicleStateSampleConversion, RoundTripKeepsEveryField) {
  VehicleStateSample sample;
  sample.agent_id = 42;
  sample.stamp_ns = -9'876'543'210'123ll;
  sample.state << 1.5, -2.25, 3.0e6, 4.125, -3.1, 0.0625;

  dnmpc_idl::VehicleStateSample idl;
  toIdl(sample, &idl);
  EXPECT_EQ(idl.agent_id(), 42);
  EXPECT_EQ(idl.stamp_ns(), sample.stamp_ns);
  EXPECT_EQ(idl.state().x_m(), 1.5);  // order x, vx, y, vy, theta, omega
  EXPECT_EQ(idl.state().vx_mps(), -2.25);
  EXPECT_EQ(idl.state().y_m(), 3.0e6);
  EXPECT_EQ(idl.state().vy_mps(), 4.125);
  EXPECT_EQ(idl.state().theta_rad(), -3.1);
  EXPECT_EQ(idl.state().omega_radps(), 0.0625);
  for (const VehicleStateSample& back : {throughCdr(sample), [&] {
                                           VehicleStateSample converted;
                                           fromIdl(idl, &converted);
                                           return converted;
                                         }()}) {
    EXPECT_EQ(back.agent_id, sample.agent_id);
    EXPECT_EQ(back.stamp_ns, sample.stamp_ns);
    EXPECT_EQ(back.state, sample.state);  // bit-exact: lockstep runs compare bytes
  }
}

TEST(VehicleStateSampleConversion, NonFiniteStatesArriveAsSent) {
  // Validation is the consumer's (AgentCore::sense counts and drops them).
  VehicleStateSample sample;
  sample.agent_id = -1;
  sample.state << std::numeric_limits<double>::quiet_NaN(), 0.0,
      std::numeric_limits<double>::infinity(), 0.0, 0.0, -0.0;
  const VehicleStateSample back = throughCdr(sample);
  EXPECT_EQ(back.agent_id, -1);
  EXPECT_TRUE(std::isnan(back.state(kX)));
  EXPECT_TRUE(std::isinf(back.state(kY)));
  EXPECT_TRUE(std::signbit(back.state(kOmega)));
}

TEST(VehicleStateSampleConversion, WireSizeIsFixed) {
  // Encapsulation 4, agent id 4 (+4 pad), stamp 8, six doubles 48: 68 bytes.
  EXPECT_EQ(serializedSizeBytes(VehicleStateSample{}), 68u);
}

TEST(MissionMessageConversion, RoundTripKeepsEveryField) {
  MissionMessage mission;
  mission.leader_id = 1;
  mission.cruise_speed_mps = 3.0;
  mission.waypoints_m = {Vector2(0.0, 0.0), Vector2(100.0, 0.0), Vector2(100.0, 50.0)};
  mission.agent_ids = {1, 2, 3, 4, 5};
  mission.formation_offsets_m = {Vector2(0, 0), Vector2(-5, 5), Vector2(-5, -5), Vector2(-10, 10),
                                 Vector2(-10, -10)};
  const MissionMessage back = throughCdr(mission);
  EXPECT_EQ(back.leader_id, mission.leader_id);
  EXPECT_EQ(back.cruise_speed_mps, mission.cruise_speed_mps);
  EXPECT_EQ(back.waypoints_m, mission.waypoints_m);
  EXPECT_EQ(back.agent_ids, mission.agent_ids);
  EXPECT_EQ(back.formation_offsets_m, mission.formation_offsets_m);
}

TEST(MissionMessageConversion, MismatchedLengthsArriveAsSent) {
  dnmpc_idl::MissionMessage idl;
  idl.agent_ids() = {1, 2, 3};
  idl.formation_offsets().resize(1);
  MissionMessage mission;
  mission.waypoints_m = {Vector2(1, 1)};  // stale content is replaced
  fromIdl(idl, &mission);
  EXPECT_EQ(mission.agent_ids.size(), 3u);
  EXPECT_EQ(mission.formation_offsets_m.size(), 1u);
  EXPECT_TRUE(mission.waypoints_m.empty());
}

TEST(ClockTickConversion, RoundTripKeepsEveryField) {
  Rejoin rejoin;
  rejoin.agent_id = 4;
  rejoin.state << 1.5, -2.0, 3.25, 0.5, -0.125, 1e-3;
  const ClockTick tick{12345678901ull, -42, true, {{3, 2, 1}, {1, 4294967295u, 0}}, {rejoin}};
  const ClockTick back = throughCdr(tick);
  EXPECT_EQ(back.step, tick.step);
  EXPECT_EQ(back.stamp_ns, tick.stamp_ns);
  EXPECT_EQ(back.stop, tick.stop);
  EXPECT_EQ(back.previous_step, tick.previous_step);
  ASSERT_EQ(back.rejoining.size(), 1u);
  EXPECT_EQ(back.rejoining[0].agent_id, 4);
  EXPECT_EQ(back.rejoining[0].state, rejoin.state);
}

TEST(RunStartConversion, RoundTripKeepsEveryField) {
  RunStart start;
  start.start_unix_ns = 1'700'000'001'000'000'000;
  start.leader_id = 4;
  start.chosen_unix_ns = 1'700'000'000'000'000'123;
  const RunStart back = throughCdr(start);
  EXPECT_EQ(back.start_unix_ns, start.start_unix_ns);
  EXPECT_EQ(back.leader_id, start.leader_id);
  EXPECT_EQ(back.chosen_unix_ns, start.chosen_unix_ns);
}

TEST(ResumePointConversion, RoundTripKeepsEveryField) {
  ResumePoint point;
  point.agent_id = 3;
  point.recorded = true;
  point.step = 17;
  point.state << 10.0, 1.0, -5.0, 0.25, 0.5, -0.0625;
  point.input << 0.75, -0.5;
  point.start_unix_ns = 1'700'000'000'123'456'789;
  const ResumePoint back = throughCdr(point);
  EXPECT_EQ(back.agent_id, point.agent_id);
  EXPECT_EQ(back.recorded, point.recorded);
  EXPECT_EQ(back.step, point.step);
  EXPECT_EQ(back.state, point.state);
  EXPECT_EQ(back.input, point.input);
  EXPECT_EQ(back.start_unix_ns, point.start_unix_ns);
}

TEST(StepDoneConversion, RoundTripKeepsEveryField) {
  const StepDone done{7, 99ull, 3u, 1u};
  const StepDone back = throughCdr(done);
  EXPECT_EQ(back.agent_id, done.agent_id);
  EXPECT_EQ(back.step, done.step);
  EXPECT_EQ(back.packets, done.packets);
  EXPECT_EQ(back.states, done.states);
}

}  // namespace
}  // namespace dnmpc
