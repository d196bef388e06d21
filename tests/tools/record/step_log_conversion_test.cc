// The daemons' messages through the generated CDR code, as on the wire: the step log with its
// events and raw plan, the real-time start, the full step report, and a relayed packet's send
// time (a microsecond offset in the padding before the sequence number). Also the wire size of
// a packet of the paper's codec from a real encode.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "common/codec/trajectory_encoder.h"
#include "common/dds/conversions.h"
#include "common/dds/endpoints.h"
#include "common/settings/scenario_settings.h"
#include "tests/common/dds/dds_test_support.h"
#include "tests/common/dds/cdr_round_trip.h"

namespace dnmpc {
namespace {

using testing::throughCdr;

void expectEqual(const PacketEvent& a, const PacketEvent& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.time_ns, b.time_ns);
  EXPECT_EQ(a.agent_id, b.agent_id);
  EXPECT_EQ(a.origin_id, b.origin_id);
  EXPECT_EQ(a.sender_id, b.sender_id);
  EXPECT_EQ(a.sequence, b.sequence);
  EXPECT_EQ(a.hop_count, b.hop_count);
  EXPECT_EQ(a.age_s, b.age_s);
  EXPECT_EQ(a.wire_bytes, b.wire_bytes);
  EXPECT_EQ(a.reason, b.reason);
}

AgentStepReport fullReport() {
  AgentStepReport r;
  r.agent_id = 4;
  r.stamp_ns = 1'200'000'000;
  r.state << 1.5, 2.5, -3.5, 0.25, 0.125, -0.0625;
  r.input << 5.75, -6.0;
  r.cost = 3.25;
  r.potential = 0.5;
  r.solver_status = 1;
  r.iterations = 12;
  r.solve_time_s = 0.0234;
  r.fallback = true;
  r.fallback_reason = 2;
  r.fallback_plan = 1;
  r.solves = 2;
  r.solver_retries = 1;
  r.collision_terms = 1;
  r.plan_slack = 1e-3;
  r.separation_slack_m = 0.25;
  r.filter_bound_met = true;
  r.codec_max_error_m = 0.02;
  r.codec_rms_m = 0.01;
  r.codec_fit_time_s = 0.004;
  r.payload_floats = 84;
  r.overhead_floats = 6;
  r.wire_bytes = 424;
  r.step_cpu_time_s = 0.031;
  return r;
}

void expectEqual(const AgentStepReport& a, const AgentStepReport& b) {
  EXPECT_EQ(a.agent_id, b.agent_id);
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
  EXPECT_EQ(a.state, b.state);
  EXPECT_EQ(a.input, b.input);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.potential, b.potential);
  EXPECT_EQ(a.solver_status, b.solver_status);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.solve_time_s, b.solve_time_s);
  EXPECT_EQ(a.fallback, b.fallback);
  EXPECT_EQ(a.fallback_reason, b.fallback_reason);
  EXPECT_EQ(a.fallback_plan, b.fallback_plan);
  EXPECT_EQ(a.solves, b.solves);
  EXPECT_EQ(a.solver_retries, b.solver_retries);
  EXPECT_EQ(a.collision_terms, b.collision_terms);
  EXPECT_EQ(a.plan_slack, b.plan_slack);
  EXPECT_EQ(a.separation_slack_m, b.separation_slack_m);
  EXPECT_EQ(a.filter_bound_met, b.filter_bound_met);
  EXPECT_EQ(a.codec_max_error_m, b.codec_max_error_m);
  EXPECT_EQ(a.codec_rms_m, b.codec_rms_m);
  EXPECT_EQ(a.codec_fit_time_s, b.codec_fit_time_s);
  EXPECT_EQ(a.payload_floats, b.payload_floats);
  EXPECT_EQ(a.overhead_floats, b.overhead_floats);
  EXPECT_EQ(a.wire_bytes, b.wire_bytes);
  EXPECT_EQ(a.step_cpu_time_s, b.step_cpu_time_s);
}

TEST(AgentStepReportConversion, EveryFieldOfTheCoreReportTravels) {
  const AgentStepReport report = fullReport();
  expectEqual(report, throughCdr(report));
}

TEST(AgentStepLogConversion, RoundTripKeepsEveryField) {
  AgentStepLog log;
  log.agent_id = 4;
  log.step = 12;
  log.report = fullReport();
  PacketEvent accepted;
  accepted.kind = PacketEventKind::kAccepted;
  accepted.time_ns = 1'200'000'000;
  accepted.agent_id = 4;
  accepted.origin_id = 1;
  accepted.sender_id = 2;
  accepted.sequence = 9;
  accepted.hop_count = 1;
  accepted.age_s = 0.3;
  accepted.wire_bytes = 424;
  PacketEvent dropped = accepted;
  dropped.kind = PacketEventKind::kDropped;
  dropped.reason = "malformed: payload has 83 floats, expected 84";
  log.events = {accepted, dropped};
  PacketEvent late = accepted;
  late.kind = PacketEventKind::kDropped;
  late.reason = "late";
  log.arrival_drops = {late};
  log.has_plan = true;
  log.plan.stamp_ns = 1'200'000'000;
  log.plan.sample_time_s = 0.1;
  log.plan.states.resize(kStateSize, 4);
  for (Eigen::Index i = 0; i < log.plan.states.size(); ++i) {
    log.plan.states.data()[i] = 0.1 * static_cast<double>(i) - 1.0;
  }
  NeighbourPlanBelief heard;
  heard.neighbour_id = 2;
  heard.plan_stamp_s = 1.1;
  heard.positions_m = {1.0, 2.0, 1.5, 2.25};
  NeighbourPlanBelief sensed;
  sensed.neighbour_id = 7;
  sensed.plan_stamp_s = std::numeric_limits<double>::quiet_NaN();
  sensed.positions_m = {-3.0, 4.0};
  log.neighbour_plans = {heard, sensed};
  log.mode = DaemonMode::kRealTime;
  log.tick_lateness_s = 0.002;
  log.step_wall_time_s = 0.05;
  log.overrun = true;
  log.overrun_count = 3;
  log.deadline_missed = true;
  log.delivery_timeout_count = 1;
  log.silent_neighbours = {3, 5};
  log.process_cpu_s = 12.375;

  const AgentStepLog back = throughCdr(log);
  EXPECT_EQ(back.agent_id, log.agent_id);
  EXPECT_EQ(back.step, log.step);
  EXPECT_FALSE(back.final_record);
  expectEqual(log.report, back.report);
  ASSERT_EQ(back.events.size(), 2u);
  expectEqual(log.events[0], back.events[0]);
  expectEqual(log.events[1], back.events[1]);
  ASSERT_EQ(back.arrival_drops.size(), 1u);
  expectEqual(log.arrival_drops[0], back.arrival_drops[0]);
  EXPECT_TRUE(back.has_plan);
  EXPECT_EQ(back.plan.stamp_ns, log.plan.stamp_ns);
  EXPECT_EQ(back.plan.sample_time_s, log.plan.sample_time_s);
  EXPECT_EQ(back.plan.states, log.plan.states);  // exact: plans.csv must be byte-identical
  ASSERT_EQ(back.neighbour_plans.size(), 2u);
  EXPECT_EQ(back.neighbour_plans[0].neighbour_id, 2);
  EXPECT_EQ(back.neighbour_plans[0].plan_stamp_s, 1.1);
  EXPECT_EQ(back.neighbour_plans[0].positions_m, heard.positions_m);
  EXPECT_EQ(back.neighbour_plans[1].neighbour_id, 7);
  EXPECT_TRUE(std::isnan(back.neighbour_plans[1].plan_stamp_s));  // sensed: no plan
  EXPECT_EQ(back.neighbour_plans[1].positions_m, sensed.positions_m);
  EXPECT_EQ(back.mode, DaemonMode::kRealTime);
  EXPECT_EQ(back.tick_lateness_s, log.tick_lateness_s);
  EXPECT_EQ(back.step_wall_time_s, log.step_wall_time_s);
  EXPECT_TRUE(back.overrun);
  EXPECT_EQ(back.overrun_count, 3u);
  EXPECT_TRUE(back.deadline_missed);
  EXPECT_EQ(back.delivery_timeout_count, 1u);
  EXPECT_EQ(back.silent_neighbours, log.silent_neighbours);
  EXPECT_EQ(back.process_cpu_s, log.process_cpu_s);
}

TEST(AgentStepLogConversion, AFinalRecordCarriesNoPlanAndAPartialPlanIsCutToWholeColumns) {
  AgentStepLog final_log;
  final_log.agent_id = 2;
  final_log.step = 30;
  final_log.final_record = true;
  const AgentStepLog back = throughCdr(final_log);
  EXPECT_TRUE(back.final_record);
  EXPECT_FALSE(back.has_plan);
  EXPECT_EQ(back.plan.states.cols(), 0);

  dnmpc_idl::AgentStepLog idl;
  idl.has_plan(true);
  idl.plan_states().assign(kStateSize * 2 + 3, 1.0);  // from the network: anything goes
  AgentStepLog partial;
  fromIdl(idl, &partial);
  EXPECT_EQ(partial.plan.states.cols(), 2);
}

TEST(RunStartConversion, RoundTripKeepsEveryField) {
  const RunStart start{1'765'000'000'123'456'789, 1};
  const RunStart back = throughCdr(start);
  EXPECT_EQ(back.start_unix_ns, start.start_unix_ns);
  EXPECT_EQ(back.leader_id, start.leader_id);
}

TrajectoryPacket relayedPacket(std::int64_t held_ns) {
  TrajectoryPacket packet;
  packet.origin_id = 1;
  packet.sender_id = 2;
  packet.hop_count = 1;
  packet.sequence = 17;
  packet.trajectory.codec = CodecKind::kNeuralNetwork;
  packet.trajectory.stamp_ns = 1'700'000'000;
  packet.sent_ns = packet.trajectory.stamp_ns + held_ns;
  packet.trajectory.payload.assign(84, 0.5f);
  packet.trajectory.normalisation.assign(12, 2.0f);
  return packet;
}

TEST(TrajectoryPacketConversion, ARelaysSendTimeTravelsInThePaddingBeforeTheSequence) {
  for (const std::int64_t held_ns :
       {std::int64_t{0}, std::int64_t{300'000'000}, std::int64_t{1'234'567'000}}) {
    const TrajectoryPacket packet = relayedPacket(held_ns);
    const TrajectoryPacket back = throughCdr(packet);
    EXPECT_EQ(back.sent_ns, packet.sent_ns) << held_ns;
    EXPECT_EQ(back.sequence, packet.sequence);
    EXPECT_EQ(back.trajectory.stamp_ns, packet.trajectory.stamp_ns);
    // The paper's codec packet keeps its 452 bytes (conversions_test) with any send offset.
    EXPECT_EQ(serializedSizeBytes(packet), 452u);
  }
  // Sub-microsecond offsets round to the microsecond.
  const TrajectoryPacket odd = relayedPacket(1'499);
  EXPECT_EQ(throughCdr(odd).sent_ns, odd.trajectory.stamp_ns + 1'000);
}

TEST(TrajectoryPacketConversion, WireSizeOfARealPapersCodecPacket) {
  // A cruise plan of the paper's horizon (N_p = 50), encoded by the paper's 6-6-6 network.
  CodecSettings settings;
  settings.kind = CodecKind::kNeuralNetwork;
  std::unique_ptr<TrajectoryEncoder> encoder = makeEncoder(settings);
  PlannedTrajectory plan;
  plan.stamp_ns = 0;
  plan.sample_time_s = 0.1;
  plan.states.resize(kStateSize, 51);
  for (int k = 0; k <= 50; ++k) {
    const double t_s = 0.1 * k;
    plan.states.col(k) << 3.0 * t_s, 3.0, 0.5 * std::sin(0.2 * t_s), 0.1 * std::cos(0.2 * t_s),
        0.05 * std::sin(0.2 * t_s), 0.01;
  }
  EncodeStats stats;
  TrajectoryPacket packet;
  packet.origin_id = packet.sender_id = 1;
  packet.trajectory = encoder->encode(plan, &stats);
  packet.sent_ns = packet.trajectory.stamp_ns;
  const std::uint32_t bytes = serializedSizeBytes(packet);
  // CDR: 4 encapsulation, 64 of header fields, 4 + 4 per payload and normalisation float, 4
  // for the empty signature (unsigned: no keystore).
  const std::size_t floats =
      packet.trajectory.payload.size() + packet.trajectory.normalisation.size();
  EXPECT_EQ(packet.trajectory.payload.size(), 84u);
  EXPECT_EQ(bytes, 4u + 52u + 4u * floats + 8u + 4u);
  ::testing::Test::RecordProperty("nn_packet_serialized_bytes", std::to_string(bytes));
  ::testing::Test::RecordProperty("nn_packet_floats", std::to_string(floats));
}

// A real-time agent may run without a recorder: its KEEP_ALL step-log writer must then drop
// what nobody will acknowledge rather than fill its history and block every step.
TEST(AgentStepLogWriter, WithoutReadersItNeverFillsUp) {
  DdsParticipant participant(testing::testParticipantOptions("lonely_agent"));
  DdsWriter<AgentStepLog> writer(participant);
  AgentStepLog log;
  log.agent_id = 1;
  log.report = fullReport();
  int refused = 0;
  for (int step = 0; step < 2 * kDdsReliableDepthPerAgent + 10; ++step) {
    log.step = static_cast<std::uint64_t>(step);
    if (!writer.write(log)) ++refused;
  }
  EXPECT_EQ(refused, 0);
}

}  // namespace
}  // namespace dnmpc
