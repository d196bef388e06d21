// Which IDL type, topic name and QoS belong to each core message type. The generic writer and
// reader (endpoints.h) look everything up here, so a new topic is one specialisation.
#pragma once

#include <fastdds/dds/topic/TypeSupport.hpp>

#include "common/bus/packets.h"
#include "common/bus/daemon_messages.h"
#include "common/dds/topic_qos.h"
#include "idl/dnmpcPubSubTypes.h"
#include "idl/dnmpcTypeObject.h"

namespace dnmpc {

template <typename Message>
struct TopicTraits;  // specialised per topic below

template <>
struct TopicTraits<TrajectoryPacket> {
  using IdlType = dnmpc_idl::TrajectoryPacket;
  using PubSubType = dnmpc_idl::TrajectoryPacketPubSubType;
  static constexpr const char* kTopicName = "dnmpc/trajectory";
  static eprosima::fastdds::dds::DataWriterQos writerQos() { return trajectoryWriterQos(); }
  static eprosima::fastdds::dds::DataReaderQos readerQos() { return trajectoryReaderQos(); }
};

// Measured vehicle states (idl/dnmpc.idl: VehicleStateSample), one instance per agent.
template <>
struct TopicTraits<VehicleStateSample> {
  using IdlType = dnmpc_idl::VehicleStateSample;
  using PubSubType = dnmpc_idl::VehicleStateSamplePubSubType;
  static constexpr const char* kTopicName = "dnmpc/vehicle_state";
  static eprosima::fastdds::dds::DataWriterQos writerQos() { return vehicleStateWriterQos(); }
  static eprosima::fastdds::dds::DataReaderQos readerQos() { return vehicleStateReaderQos(); }
};

// The vehicle interface: measurements from the vehicle, commands to it, one instance per agent.
template <>
struct TopicTraits<VehicleMeasurement> {
  using IdlType = dnmpc_idl::VehicleMeasurement;
  using PubSubType = dnmpc_idl::VehicleMeasurementPubSubType;
  static constexpr const char* kTopicName = "dnmpc/vehicle_measurement";
  static eprosima::fastdds::dds::DataWriterQos writerQos() { return vehicleStateWriterQos(); }
  static eprosima::fastdds::dds::DataReaderQos readerQos() { return vehicleStateReaderQos(); }
};

template <>
struct TopicTraits<VehicleCommand> {
  using IdlType = dnmpc_idl::VehicleCommand;
  using PubSubType = dnmpc_idl::VehicleCommandPubSubType;
  static constexpr const char* kTopicName = "dnmpc/vehicle_command";
  static eprosima::fastdds::dds::DataWriterQos writerQos() { return vehicleStateWriterQos(); }
  static eprosima::fastdds::dds::DataReaderQos readerQos() { return vehicleStateReaderQos(); }
};

template <>
struct TopicTraits<AgentStepReport> {
  using IdlType = dnmpc_idl::AgentStepReport;
  using PubSubType = dnmpc_idl::AgentStepReportPubSubType;
  static constexpr const char* kTopicName = "dnmpc/agent_step_report";
  static eprosima::fastdds::dds::DataWriterQos writerQos() { return stepReportWriterQos(); }
  static eprosima::fastdds::dds::DataReaderQos readerQos() { return stepReportReaderQos(); }
};

template <>
struct TopicTraits<MissionMessage> {
  using IdlType = dnmpc_idl::MissionMessage;
  using PubSubType = dnmpc_idl::MissionMessagePubSubType;
  static constexpr const char* kTopicName = "dnmpc/mission";
  static eprosima::fastdds::dds::DataWriterQos writerQos() { return missionWriterQos(); }
  static eprosima::fastdds::dds::DataReaderQos readerQos() { return missionReaderQos(); }
};

template <>
struct TopicTraits<ClockTick> {
  using IdlType = dnmpc_idl::ClockTick;
  using PubSubType = dnmpc_idl::ClockTickPubSubType;
  static constexpr const char* kTopicName = "dnmpc/clock_tick";
  static eprosima::fastdds::dds::DataWriterQos writerQos() { return lockstepWriterQos(); }
  static eprosima::fastdds::dds::DataReaderQos readerQos() { return lockstepReaderQos(); }
};

template <>
struct TopicTraits<StepDone> {
  using IdlType = dnmpc_idl::StepDone;
  using PubSubType = dnmpc_idl::StepDonePubSubType;
  static constexpr const char* kTopicName = "dnmpc/step_done";
  static eprosima::fastdds::dds::DataWriterQos writerQos() { return lockstepWriterQos(); }
  static eprosima::fastdds::dds::DataReaderQos readerQos() { return lockstepReaderQos(); }
};

// The daemons' per-step log for the recorder: nothing lost, like the step reports.
template <>
struct TopicTraits<AgentStepLog> {
  using IdlType = dnmpc_idl::AgentStepLog;
  using PubSubType = dnmpc_idl::AgentStepLogPubSubType;
  static constexpr const char* kTopicName = "dnmpc/agent_step_log";
  static eprosima::fastdds::dds::DataWriterQos writerQos() { return stepReportWriterQos(); }
  static eprosima::fastdds::dds::DataReaderQos readerQos() { return stepReportReaderQos(); }
};

// An operator's mission request: the newest one, for a leader that joins later too.
template <>
struct TopicTraits<MissionRequest> {
  using IdlType = dnmpc_idl::MissionRequest;
  using PubSubType = dnmpc_idl::MissionRequestPubSubType;
  static constexpr const char* kTopicName = "dnmpc/mission_request";
  static eprosima::fastdds::dds::DataWriterQos writerQos() { return missionWriterQos(); }
  static eprosima::fastdds::dds::DataReaderQos readerQos() { return missionReaderQos(); }
};

// Real-time start: published once, late joiners get it, like the mission.
template <>
struct TopicTraits<RunStart> {
  using IdlType = dnmpc_idl::RunStart;
  using PubSubType = dnmpc_idl::RunStartPubSubType;
  static constexpr const char* kTopicName = "dnmpc/run_start";
  static eprosima::fastdds::dds::DataWriterQos writerQos() { return missionWriterQos(); }
  static eprosima::fastdds::dds::DataReaderQos readerQos() { return missionReaderQos(); }
};

// Real time: where a lost agent's vehicle was left, for its restarted process (late joiners
// are exactly who it is for: transient local, one instance per agent).
template <>
struct TopicTraits<ResumePoint> {
  using IdlType = dnmpc_idl::ResumePoint;
  using PubSubType = dnmpc_idl::ResumePointPubSubType;
  static constexpr const char* kTopicName = "dnmpc/resume_point";
  static eprosima::fastdds::dds::DataWriterQos writerQos() { return resumePointWriterQos(); }
  static eprosima::fastdds::dds::DataReaderQos readerQos() { return resumePointReaderQos(); }
};

// A fresh TypeSupport for the message's IDL type (TypeSupport owns the PubSubType). Also
// registers the TypeObjects, which the DDS-SQL content filter looks up by type name; the
// generated code otherwise registers them only when a sample is first constructed.
// The TypeObject and TypeInformation are not announced in discovery: a remote participant
// registering a type with a sequence of structs (AgentStepLog's events, the mission's points)
// crashes Fast DDS 2.9 on a discovery thread (eProsima/Fast-DDS#2926, #3296; the maintainers'
// workaround). The content filter only needs the local registration.
template <typename Message>
eprosima::fastdds::dds::TypeSupport makeTypeSupport() {
  registerdnmpcTypes();
  auto* type = new typename TopicTraits<Message>::PubSubType();
  type->auto_fill_type_object(false);
  type->auto_fill_type_information(false);
  return eprosima::fastdds::dds::TypeSupport(type);
}

}  // namespace dnmpc
