#include "common/dds/conversions.h"

#include <algorithm>
#include <limits>

#include "common/core/time_arithmetic.h"

namespace dnmpc {
namespace {

void toIdl(const Vector2& point_m, dnmpc_idl::Point2* idl) {
  idl->x_m(point_m.x());
  idl->y_m(point_m.y());
}

Vector2 fromIdl(const dnmpc_idl::Point2& idl) { return Vector2(idl.x_m(), idl.y_m()); }

// Element-wise assignment keeps the destination's capacity (no allocation once it is large
// enough), which std::vector::assign also does for the float sequences.
void toIdl(const std::vector<Vector2>& points_m, std::vector<dnmpc_idl::Point2>* idl) {
  idl->resize(points_m.size());
  for (std::size_t i = 0; i < points_m.size(); ++i) toIdl(points_m[i], &(*idl)[i]);
}

void fromIdl(const std::vector<dnmpc_idl::Point2>& idl, std::vector<Vector2>* points_m) {
  points_m->resize(idl.size());
  for (std::size_t i = 0; i < idl.size(); ++i) (*points_m)[i] = fromIdl(idl[i]);
}

// Rounded to the microsecond and saturated to 32 bits (+-35 min): a relay never holds a
// plan that long, the inbox drops it as late long before.
std::int32_t sentOffset_us(const TrajectoryPacket& packet) {
  const std::int64_t offset_ns = saturatingSub_ns(packet.sent_ns, packet.trajectory.stamp_ns);
  const std::int64_t offset_us = (offset_ns >= 0 ? offset_ns + 500 : offset_ns - 500) / 1000;
  return static_cast<std::int32_t>(
      std::clamp<std::int64_t>(offset_us, std::numeric_limits<std::int32_t>::min(),
                               std::numeric_limits<std::int32_t>::max()));
}

void toIdl(const std::vector<PacketEvent>& events, std::vector<dnmpc_idl::PacketEventRecord>* idl) {
  idl->resize(events.size());
  for (std::size_t i = 0; i < events.size(); ++i) toIdl(events[i], &(*idl)[i]);
}

void fromIdl(const std::vector<dnmpc_idl::PacketEventRecord>& idl,
             std::vector<PacketEvent>* events) {
  events->resize(idl.size());
  for (std::size_t i = 0; i < idl.size(); ++i) fromIdl(idl[i], &(*events)[i]);
}

void toIdl(const State& state, dnmpc_idl::VehicleState* idl) {
  idl->x_m(state(kX));
  idl->vx_mps(state(kVx));
  idl->y_m(state(kY));
  idl->vy_mps(state(kVy));
  idl->theta_rad(state(kTheta));
  idl->omega_radps(state(kOmega));
}

void fromIdl(const dnmpc_idl::VehicleState& idl, State* state) {
  *state << idl.x_m(), idl.vx_mps(), idl.y_m(), idl.vy_mps(), idl.theta_rad(), idl.omega_radps();
}

}  // namespace

void toIdl(const TrajectoryPacket& packet, dnmpc_idl::TrajectoryPacket* idl) {
  const EncodedTrajectory& trajectory = packet.trajectory;
  idl->origin_id(packet.origin_id);
  idl->sender_id(packet.sender_id);
  idl->hop_count(packet.hop_count);
  idl->sent_offset_us(sentOffset_us(packet));
  idl->sequence_number(packet.sequence);
  idl->stamp_ns(trajectory.stamp_ns);
  idl->sample_time_s(trajectory.sample_time_s);
  idl->horizon_steps(trajectory.horizon_steps);
  idl->codec_id(static_cast<std::uint8_t>(trajectory.codec));
  idl->payload().assign(trajectory.payload.begin(), trajectory.payload.end());
  idl->normalisation().assign(trajectory.normalisation.begin(), trajectory.normalisation.end());
  idl->error_bound_m(trajectory.error_bound_m);
  idl->signature().assign(packet.signature.begin(), packet.signature.end());
}

void fromIdl(const dnmpc_idl::TrajectoryPacket& idl, TrajectoryPacket* packet) {
  EncodedTrajectory& trajectory = packet->trajectory;
  packet->origin_id = idl.origin_id();
  packet->sender_id = idl.sender_id();
  packet->hop_count = idl.hop_count();
  packet->sequence = idl.sequence_number();
  trajectory.stamp_ns = idl.stamp_ns();
  // Saturated: the stamp comes from the network (INT64_MAX plus an offset must not overflow).
  packet->sent_ns =
      saturatingAdd_ns(trajectory.stamp_ns, static_cast<std::int64_t>(idl.sent_offset_us()) * 1000);
  trajectory.sample_time_s = idl.sample_time_s();
  trajectory.horizon_steps = idl.horizon_steps();
  // Any wire id is kept as it is (the enum holds every uint8): the decoder rejects unknown ones.
  trajectory.codec = static_cast<CodecKind>(idl.codec_id());
  trajectory.payload.assign(idl.payload().begin(), idl.payload().end());
  trajectory.normalisation.assign(idl.normalisation().begin(), idl.normalisation().end());
  trajectory.error_bound_m = idl.error_bound_m();
  packet->signature.assign(idl.signature().begin(), idl.signature().end());
}

void toIdl(const VehicleStateSample& sample, dnmpc_idl::VehicleStateSample* idl) {
  idl->agent_id(sample.agent_id);
  idl->stamp_ns(sample.stamp_ns);
  toIdl(sample.state, &idl->state());
}

void fromIdl(const dnmpc_idl::VehicleStateSample& idl, VehicleStateSample* sample) {
  sample->agent_id = idl.agent_id();
  sample->stamp_ns = idl.stamp_ns();
  fromIdl(idl.state(), &sample->state);
}

void toIdl(const VehicleMeasurement& measurement, dnmpc_idl::VehicleMeasurement* idl) {
  idl->agent_id(measurement.agent_id);
  idl->stamp_ns(measurement.stamp_ns);
  toIdl(measurement.state, &idl->state());
}

void fromIdl(const dnmpc_idl::VehicleMeasurement& idl, VehicleMeasurement* measurement) {
  measurement->agent_id = idl.agent_id();
  measurement->stamp_ns = idl.stamp_ns();
  fromIdl(idl.state(), &measurement->state);
}

void toIdl(const VehicleCommand& command, dnmpc_idl::VehicleCommand* idl) {
  idl->agent_id(command.agent_id);
  idl->stamp_ns(command.stamp_ns);
  idl->measurement_stamp_ns(command.measurement_stamp_ns);
  idl->apply_at_ns(command.apply_at_ns);
  idl->input().right_thrust_n(command.input(kRight));
  idl->input().left_thrust_n(command.input(kLeft));
  idl->plan_sequence(command.plan_sequence);
}

void fromIdl(const dnmpc_idl::VehicleCommand& idl, VehicleCommand* command) {
  command->agent_id = idl.agent_id();
  command->stamp_ns = idl.stamp_ns();
  command->measurement_stamp_ns = idl.measurement_stamp_ns();
  command->apply_at_ns = idl.apply_at_ns();
  command->input(kRight) = idl.input().right_thrust_n();
  command->input(kLeft) = idl.input().left_thrust_n();
  command->plan_sequence = idl.plan_sequence();
}

void toIdl(const AgentStepReport& report, dnmpc_idl::AgentStepReport* idl) {
  idl->agent_id(report.agent_id);
  idl->stamp_ns(report.stamp_ns);
  toIdl(report.state, &idl->state());
  idl->input().right_thrust_n(report.input(kRight));
  idl->input().left_thrust_n(report.input(kLeft));
  idl->cost(report.cost);
  idl->potential(report.potential);
  idl->solver_status(report.solver_status);
  idl->iterations(report.iterations);
  idl->solve_time_s(report.solve_time_s);
  idl->fallback(report.fallback);
  idl->fallback_reason(report.fallback_reason);
  idl->fallback_plan(report.fallback_plan);
  idl->solves(report.solves);
  idl->solver_retries(report.solver_retries);
  idl->collision_terms(report.collision_terms);
  idl->plan_slack(report.plan_slack);
  idl->separation_slack_m(report.separation_slack_m);
  idl->filter_bound_met(report.filter_bound_met);
  idl->codec_max_error_m(report.codec_max_error_m);
  idl->codec_rms_m(report.codec_rms_m);
  idl->codec_fit_time_s(report.codec_fit_time_s);
  idl->payload_floats(report.payload_floats);
  idl->overhead_floats(report.overhead_floats);
  idl->wire_bytes(report.wire_bytes);
  idl->step_cpu_time_s(report.step_cpu_time_s);
}

void fromIdl(const dnmpc_idl::AgentStepReport& idl, AgentStepReport* report) {
  report->agent_id = idl.agent_id();
  report->stamp_ns = idl.stamp_ns();
  fromIdl(idl.state(), &report->state);
  report->input << idl.input().right_thrust_n(), idl.input().left_thrust_n();
  report->cost = idl.cost();
  report->potential = idl.potential();
  report->solver_status = idl.solver_status();
  report->iterations = idl.iterations();
  report->solve_time_s = idl.solve_time_s();
  report->fallback = idl.fallback();
  report->fallback_reason = idl.fallback_reason();
  report->fallback_plan = idl.fallback_plan();
  report->solves = idl.solves();
  report->solver_retries = idl.solver_retries();
  report->collision_terms = idl.collision_terms();
  report->plan_slack = idl.plan_slack();
  report->separation_slack_m = idl.separation_slack_m();
  report->filter_bound_met = idl.filter_bound_met();
  report->codec_max_error_m = idl.codec_max_error_m();
  report->codec_rms_m = idl.codec_rms_m();
  report->codec_fit_time_s = idl.codec_fit_time_s();
  report->payload_floats = idl.payload_floats();
  report->overhead_floats = idl.overhead_floats();
  report->wire_bytes = idl.wire_bytes();
  report->step_cpu_time_s = idl.step_cpu_time_s();
}

void toIdl(const MissionMessage& mission, dnmpc_idl::MissionMessage* idl) {
  idl->leader_id(mission.leader_id);
  idl->cruise_speed_mps(mission.cruise_speed_mps);
  toIdl(mission.waypoints_m, &idl->waypoints());
  idl->agent_ids().assign(mission.agent_ids.begin(), mission.agent_ids.end());
  toIdl(mission.formation_offsets_m, &idl->formation_offsets());
  idl->mission_id(mission.mission_id);
  idl->effective_ns(mission.effective_ns);
}

void toIdl(const MissionRequest& request, dnmpc_idl::MissionRequest* idl) {
  toIdl(request.mission, &idl->mission());
}

void fromIdl(const dnmpc_idl::MissionRequest& idl, MissionRequest* request) {
  fromIdl(idl.mission(), &request->mission);
}

void fromIdl(const dnmpc_idl::MissionMessage& idl, MissionMessage* mission) {
  mission->leader_id = idl.leader_id();
  mission->cruise_speed_mps = idl.cruise_speed_mps();
  fromIdl(idl.waypoints(), &mission->waypoints_m);
  mission->agent_ids.assign(idl.agent_ids().begin(), idl.agent_ids().end());
  fromIdl(idl.formation_offsets(), &mission->formation_offsets_m);
  mission->mission_id = idl.mission_id();
  mission->effective_ns = idl.effective_ns();
}

void toIdl(const ClockTick& tick, dnmpc_idl::ClockTick* idl) {
  idl->step(tick.step);
  idl->stamp_ns(tick.stamp_ns);
  idl->stop(tick.stop);
  idl->previous_step().resize(tick.previous_step.size());
  for (std::size_t i = 0; i < tick.previous_step.size(); ++i) {
    const StepWrites& writes = tick.previous_step[i];
    dnmpc_idl::StepWrites& out = idl->previous_step()[i];
    out.agent_id(writes.agent_id);
    out.packets(writes.packets);
    out.states(writes.states);
  }
  idl->rejoining().resize(tick.rejoining.size());
  for (std::size_t i = 0; i < tick.rejoining.size(); ++i) {
    idl->rejoining()[i].agent_id(tick.rejoining[i].agent_id);
    toIdl(tick.rejoining[i].state, &idl->rejoining()[i].state());
  }
}

void fromIdl(const dnmpc_idl::ClockTick& idl, ClockTick* tick) {
  tick->step = idl.step();
  tick->stamp_ns = idl.stamp_ns();
  tick->stop = idl.stop();
  tick->previous_step.clear();
  for (const dnmpc_idl::StepWrites& in : idl.previous_step()) {
    tick->previous_step.push_back(StepWrites{in.agent_id(), in.packets(), in.states()});
  }
  tick->rejoining.clear();
  for (const dnmpc_idl::Rejoin& in : idl.rejoining()) {
    Rejoin rejoin;
    rejoin.agent_id = in.agent_id();
    fromIdl(in.state(), &rejoin.state);
    tick->rejoining.push_back(rejoin);
  }
}

void toIdl(const StepDone& step_done, dnmpc_idl::StepDone* idl) {
  idl->agent_id(step_done.agent_id);
  idl->step(step_done.step);
  idl->packets(step_done.packets);
  idl->states(step_done.states);
}

void fromIdl(const dnmpc_idl::StepDone& idl, StepDone* step_done) {
  step_done->agent_id = idl.agent_id();
  step_done->step = idl.step();
  step_done->packets = idl.packets();
  step_done->states = idl.states();
}

void toIdl(const PacketEvent& event, dnmpc_idl::PacketEventRecord* idl) {
  idl->kind(static_cast<std::uint8_t>(event.kind));
  idl->time_ns(event.time_ns);
  idl->agent_id(event.agent_id);
  idl->origin_id(event.origin_id);
  idl->sender_id(event.sender_id);
  idl->sequence_number(event.sequence);
  idl->hop_count(event.hop_count);
  idl->age_s(event.age_s);
  idl->wire_bytes(event.wire_bytes);
  idl->reason(event.reason);
}

void fromIdl(const dnmpc_idl::PacketEventRecord& idl, PacketEvent* event) {
  event->kind = static_cast<PacketEventKind>(idl.kind());
  event->time_ns = idl.time_ns();
  event->agent_id = idl.agent_id();
  event->origin_id = idl.origin_id();
  event->sender_id = idl.sender_id();
  event->sequence = idl.sequence_number();
  event->hop_count = idl.hop_count();
  event->age_s = idl.age_s();
  event->wire_bytes = idl.wire_bytes();
  event->reason = idl.reason();
}

void toIdl(const AgentStepLog& log, dnmpc_idl::AgentStepLog* idl) {
  idl->agent_id(log.agent_id);
  idl->step(log.step);
  idl->final_record(log.final_record);
  toIdl(log.report, &idl->report());
  toIdl(log.events, &idl->events());
  toIdl(log.arrival_drops, &idl->arrival_drops());
  idl->has_plan(log.has_plan);
  if (log.has_plan) {
    idl->plan_stamp_ns(log.plan.stamp_ns);
    idl->plan_sample_time_s(log.plan.sample_time_s);
    idl->plan_states().assign(log.plan.states.data(),
                              log.plan.states.data() + log.plan.states.size());
  } else {
    idl->plan_stamp_ns(0);
    idl->plan_sample_time_s(0.0);
    idl->plan_states().clear();
  }
  idl->neighbour_plans().resize(log.neighbour_plans.size());
  for (std::size_t i = 0; i < log.neighbour_plans.size(); ++i) {
    const NeighbourPlanBelief& belief = log.neighbour_plans[i];
    dnmpc_idl::NeighbourPlanBelief& out = idl->neighbour_plans()[i];
    out.neighbour_id(belief.neighbour_id);
    out.plan_stamp_s(belief.plan_stamp_s);
    out.positions(belief.positions_m);
  }
  idl->mode(static_cast<std::uint8_t>(log.mode));
  idl->tick_lateness_s(log.tick_lateness_s);
  idl->step_wall_time_s(log.step_wall_time_s);
  idl->command_delay_s(log.command_delay_s);
  idl->measurement_age_s(log.measurement_age_s);
  idl->predicted_s(log.predicted_s);
  idl->overrun(log.overrun);
  idl->overrun_count(log.overrun_count);
  idl->deadline_missed(log.deadline_missed);
  idl->skipped_before(log.skipped_before);
  idl->delivery_timeout_count(log.delivery_timeout_count);
  idl->silent_neighbours().assign(log.silent_neighbours.begin(), log.silent_neighbours.end());
  idl->process_cpu_s(log.process_cpu_s);
}

void fromIdl(const dnmpc_idl::AgentStepLog& idl, AgentStepLog* log) {
  log->agent_id = idl.agent_id();
  log->step = idl.step();
  log->final_record = idl.final_record();
  fromIdl(idl.report(), &log->report);
  fromIdl(idl.events(), &log->events);
  fromIdl(idl.arrival_drops(), &log->arrival_drops);
  log->has_plan = idl.has_plan();
  log->plan.stamp_ns = idl.plan_stamp_ns();
  log->plan.sample_time_s = idl.plan_sample_time_s();
  const auto columns = static_cast<Eigen::Index>(idl.plan_states().size() / kStateSize);
  log->plan.states.resize(kStateSize, columns);
  for (Eigen::Index i = 0; i < log->plan.states.size(); ++i) {
    log->plan.states.data()[i] = idl.plan_states()[static_cast<std::size_t>(i)];
  }
  log->neighbour_plans.resize(idl.neighbour_plans().size());
  for (std::size_t i = 0; i < idl.neighbour_plans().size(); ++i) {
    const dnmpc_idl::NeighbourPlanBelief& belief = idl.neighbour_plans()[i];
    log->neighbour_plans[i].neighbour_id = belief.neighbour_id();
    log->neighbour_plans[i].plan_stamp_s = belief.plan_stamp_s();
    log->neighbour_plans[i].positions_m = belief.positions();
  }
  log->mode = static_cast<DaemonMode>(idl.mode());
  log->tick_lateness_s = idl.tick_lateness_s();
  log->step_wall_time_s = idl.step_wall_time_s();
  log->command_delay_s = idl.command_delay_s();
  log->measurement_age_s = idl.measurement_age_s();
  log->predicted_s = idl.predicted_s();
  log->overrun = idl.overrun();
  log->overrun_count = idl.overrun_count();
  log->deadline_missed = idl.deadline_missed();
  log->skipped_before = idl.skipped_before();
  log->delivery_timeout_count = idl.delivery_timeout_count();
  log->silent_neighbours.assign(idl.silent_neighbours().begin(), idl.silent_neighbours().end());
  log->process_cpu_s = idl.process_cpu_s();
}

void toIdl(const RunStart& start, dnmpc_idl::RunStart* idl) {
  idl->start_unix_ns(start.start_unix_ns);
  idl->leader_id(start.leader_id);
  idl->chosen_unix_ns(start.chosen_unix_ns);
}

void fromIdl(const dnmpc_idl::RunStart& idl, RunStart* start) {
  start->start_unix_ns = idl.start_unix_ns();
  start->leader_id = idl.leader_id();
  start->chosen_unix_ns = idl.chosen_unix_ns();
}

void toIdl(const ResumePoint& point, dnmpc_idl::ResumePoint* idl) {
  idl->agent_id(point.agent_id);
  idl->recorded(point.recorded);
  idl->step(point.step);
  toIdl(point.state, &idl->state());
  idl->input().right_thrust_n(point.input(kRight));
  idl->input().left_thrust_n(point.input(kLeft));
  idl->start_unix_ns(point.start_unix_ns);
}

void fromIdl(const dnmpc_idl::ResumePoint& idl, ResumePoint* point) {
  point->agent_id = idl.agent_id();
  point->recorded = idl.recorded();
  point->step = idl.step();
  fromIdl(idl.state(), &point->state);
  point->input << idl.input().right_thrust_n(), idl.input().left_thrust_n();
  point->start_unix_ns = idl.start_unix_ns();
}

}  // namespace dnmpc
