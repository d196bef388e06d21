// Conversion between the core message types (common/bus/packets.h) and the generated DDS types
// (idl/dnmpc.idl), one toIdl/fromIdl pair per topic and nowhere else (STYLE.md 1). Outputs are
// written through pointers so that buffers are reused: in steady state nothing allocates.
// fromIdl trusts nothing about sizes (the sample came from the network): it copies what is
// there, and the core decoder validates sizes and values.
#pragma once

#include "common/bus/packets.h"
#include "common/bus/daemon_messages.h"
#include "idl/dnmpc.h"

namespace dnmpc {

// sent_ns travels as a microsecond offset from the stamp (idl/dnmpc.idl: sent_offset_us).
void toIdl(const TrajectoryPacket& packet, dnmpc_idl::TrajectoryPacket* idl);
void fromIdl(const dnmpc_idl::TrajectoryPacket& idl, TrajectoryPacket* packet);

// A non-finite state is copied as it is: the consumer (AgentCore::sense) counts and drops it.
void toIdl(const VehicleStateSample& sample, dnmpc_idl::VehicleStateSample* idl);
void fromIdl(const dnmpc_idl::VehicleStateSample& idl, VehicleStateSample* sample);

// Non-finite values are copied as they are: the consumer counts and drops them.
void toIdl(const VehicleMeasurement& measurement, dnmpc_idl::VehicleMeasurement* idl);
void fromIdl(const dnmpc_idl::VehicleMeasurement& idl, VehicleMeasurement* measurement);
void toIdl(const VehicleCommand& command, dnmpc_idl::VehicleCommand* idl);
void fromIdl(const dnmpc_idl::VehicleCommand& idl, VehicleCommand* command);

void toIdl(const AgentStepReport& report, dnmpc_idl::AgentStepReport* idl);
void fromIdl(const dnmpc_idl::AgentStepReport& idl, AgentStepReport* report);

// Waypoints and formation offsets are copied as they are: agent_ids and formation_offsets_m
// of different lengths arrive as such, and the mission's consumer rejects them.
void toIdl(const MissionMessage& mission, dnmpc_idl::MissionMessage* idl);
void fromIdl(const dnmpc_idl::MissionMessage& idl, MissionMessage* mission);
void toIdl(const MissionRequest& request, dnmpc_idl::MissionRequest* idl);
void fromIdl(const dnmpc_idl::MissionRequest& idl, MissionRequest* request);

void toIdl(const ClockTick& tick, dnmpc_idl::ClockTick* idl);
void fromIdl(const dnmpc_idl::ClockTick& idl, ClockTick* tick);

void toIdl(const StepDone& step_done, dnmpc_idl::StepDone* idl);
void fromIdl(const dnmpc_idl::StepDone& idl, StepDone* step_done);

void toIdl(const PacketEvent& event, dnmpc_idl::PacketEventRecord* idl);
void fromIdl(const dnmpc_idl::PacketEventRecord& idl, PacketEvent* event);

// The plan's states travel column-major; a plan_states length that is not a multiple of the
// state size arrives truncated to whole columns.
void toIdl(const AgentStepLog& log, dnmpc_idl::AgentStepLog* idl);
void fromIdl(const dnmpc_idl::AgentStepLog& idl, AgentStepLog* log);

void toIdl(const RunStart& start, dnmpc_idl::RunStart* idl);
void fromIdl(const dnmpc_idl::RunStart& idl, RunStart* start);

void toIdl(const ResumePoint& point, dnmpc_idl::ResumePoint* idl);
void fromIdl(const dnmpc_idl::ResumePoint& idl, ResumePoint* point);

}  // namespace dnmpc
