#include "common/dds/conversions.h"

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

}  // namespace

void toIdl(const TrajectoryPacket& packet, dnmpc_idl::TrajectoryPacket* idl) {
  const EncodedTrajectory& trajectory = packet.trajectory;
  idl->origin_id(packet.origin_id);
  idl->sender_id(packet.sender_id);
  idl->hop_count(packet.hop_count);
  idl->sequence_number(packet.sequence);
  idl->stamp_ns(trajectory.stamp_ns);
  idl->sample_time_s(trajectory.sample_time_s);
  idl->horizon_steps(trajectory.horizon_steps);
  idl->codec_id(static_cast<std::uint8_t>(trajectory.codec));
  idl->payload().assign(trajectory.payload.begin(), trajectory.payload.end());
  idl->normalisation().assign(trajectory.normalisation.begin(), trajectory.normalisation.end());
  idl->error_bound_m(trajectory.error_bound_m);
}

void fromIdl(const dnmpc_idl::TrajectoryPacket& idl, TrajectoryPacket* packet) {
  EncodedTrajectory& trajectory = packet->trajectory;
  packet->origin_id = idl.origin_id();
  packet->sender_id = idl.sender_id();
  packet->hop_count = idl.hop_count();
  packet->sequence = idl.sequence_number();
  trajectory.stamp_ns = idl.stamp_ns();
  trajectory.sample_time_s = idl.sample_time_s();
  trajectory.horizon_steps = idl.horizon_steps();
  // Any wire id is kept as it is (the enum holds every uint8): the decoder rejects unknown ones.
  trajectory.codec = static_cast<CodecKind>(idl.codec_id());
  trajectory.payload.assign(idl.payload().begin(), idl.payload().end());
  trajectory.normalisation.assign(idl.normalisation().begin(), idl.normalisation().end());
  trajectory.error_bound_m = idl.error_bound_m();
}

void toIdl(const AgentStepReport& report, dnmpc_idl::AgentStepReport* idl) {
  idl->agent_id(report.agent_id);
  idl->stamp_ns(report.stamp_ns);
  dnmpc_idl::VehicleState& state = idl->state();
  state.x_m(report.state(kX));
  state.vx_mps(report.state(kVx));
  state.y_m(report.state(kY));
  state.vy_mps(report.state(kVy));
  state.theta_rad(report.state(kTheta));
  state.omega_radps(report.state(kOmega));
  idl->input().right_thrust_n(report.input(kRight));
  idl->input().left_thrust_n(report.input(kLeft));
  idl->cost(report.cost);
  idl->potential(report.potential);
  idl->solver_status(report.solver_status);
  idl->iterations(report.iterations);
  idl->solve_time_s(report.solve_time_s);
  idl->fallback(report.fallback);
}

void fromIdl(const dnmpc_idl::AgentStepReport& idl, AgentStepReport* report) {
  report->agent_id = idl.agent_id();
  report->stamp_ns = idl.stamp_ns();
  const dnmpc_idl::VehicleState& state = idl.state();
  report->state << state.x_m(), state.vx_mps(), state.y_m(), state.vy_mps(), state.theta_rad(),
      state.omega_radps();
  report->input << idl.input().right_thrust_n(), idl.input().left_thrust_n();
  report->cost = idl.cost();
  report->potential = idl.potential();
  report->solver_status = idl.solver_status();
  report->iterations = idl.iterations();
  report->solve_time_s = idl.solve_time_s();
  report->fallback = idl.fallback();
}

void toIdl(const MissionMessage& mission, dnmpc_idl::MissionMessage* idl) {
  idl->leader_id(mission.leader_id);
  idl->cruise_speed_mps(mission.cruise_speed_mps);
  toIdl(mission.waypoints_m, &idl->waypoints());
  idl->agent_ids().assign(mission.agent_ids.begin(), mission.agent_ids.end());
  toIdl(mission.formation_offsets_m, &idl->formation_offsets());
}

void fromIdl(const dnmpc_idl::MissionMessage& idl, MissionMessage* mission) {
  mission->leader_id = idl.leader_id();
  mission->cruise_speed_mps = idl.cruise_speed_mps();
  fromIdl(idl.waypoints(), &mission->waypoints_m);
  mission->agent_ids.assign(idl.agent_ids().begin(), idl.agent_ids().end());
  fromIdl(idl.formation_offsets(), &mission->formation_offsets_m);
}

void toIdl(const ClockTick& tick, dnmpc_idl::ClockTick* idl) {
  idl->step(tick.step);
  idl->stamp_ns(tick.stamp_ns);
  idl->stop(tick.stop);
}

void fromIdl(const dnmpc_idl::ClockTick& idl, ClockTick* tick) {
  tick->step = idl.step();
  tick->stamp_ns = idl.stamp_ns();
  tick->stop = idl.stop();
}

void toIdl(const StepDone& step_done, dnmpc_idl::StepDone* idl) {
  idl->agent_id(step_done.agent_id);
  idl->step(step_done.step);
}

void fromIdl(const dnmpc_idl::StepDone& idl, StepDone* step_done) {
  step_done->agent_id = idl.agent_id();
  step_done->step = idl.step();
}

}  // namespace dnmpc
