#include "common/dds/topic_qos.h"

#include <algorithm>

namespace dnmpc {
namespace {

using eprosima::fastdds::dds::DataReaderQos;
using eprosima::fastdds::dds::DataWriterQos;
using eprosima::fastdds::dds::DurabilityQosPolicyKind;
using eprosima::fastdds::dds::HistoryQosPolicyKind;
using eprosima::fastdds::dds::ReliabilityQosPolicyKind;
using eprosima::fastrtps::Duration_t;

Duration_t toDuration(std::chrono::nanoseconds duration) {
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(duration);
  return Duration_t(static_cast<std::int32_t>(seconds.count()),
                    static_cast<std::uint32_t>((duration - seconds).count()));
}

// Settings every endpoint shares.
template <typename Qos>
void setCommon(ReliabilityQosPolicyKind reliability, DurabilityQosPolicyKind durability,
               HistoryQosPolicyKind history, std::int32_t depth_per_instance,
               std::int32_t max_instances, Qos* qos) {
  qos->reliability().kind = reliability;
  qos->durability().kind = durability;
  qos->history().kind = history;
  qos->history().depth = depth_per_instance;
  qos->resource_limits().max_instances = max_instances;
  qos->resource_limits().max_samples_per_instance = depth_per_instance;
  qos->resource_limits().max_samples = max_instances * depth_per_instance;
  // Preallocate a few samples and grow: unbounded sequences make the maximum size unknown
  // (every type but the plans, which override this below).
  qos->resource_limits().allocated_samples = std::min(max_instances * depth_per_instance, 64);
  qos->endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  // Data sharing would put history segments in /dev/shm for bounded types, bypassing the
  // transport the participant chose; the transport alone decides where bytes go.
  qos->data_sharing().off();
}

DataWriterQos writerQos(ReliabilityQosPolicyKind reliability, DurabilityQosPolicyKind durability,
                        HistoryQosPolicyKind history, std::int32_t depth_per_instance,
                        std::int32_t max_instances) {
  DataWriterQos qos;
  setCommon(reliability, durability, history, depth_per_instance, max_instances, &qos);
  qos.reliable_writer_qos().times.heartbeatPeriod = toDuration(kDdsHeartbeatPeriod);
  // No writer-side filtering: content-filtered readers filter what they receive. Fast DDS 2.9
  // adds and removes a writer's reader filters from its discovery thread without the writer's
  // lock, while write() evaluates them under it: a filtered reader that leaves while a plan is
  // written can make the writer read a freed filter and die of SIGSEGV (measured: 5 of 5 runs
  // of DdsTrajectoryBus.FilteredReadersComingAndGoingDoNotDisturbAWritingAgent crashed with
  // it on; CI lost an agent of a real-time run to it as the other agents left).
  qos.writer_resource_limits().reader_filters_allocation =
      eprosima::fastrtps::ResourceLimitedContainerConfig(0, 0, 0);
  return qos;
}

DataReaderQos readerQos(ReliabilityQosPolicyKind reliability, DurabilityQosPolicyKind durability,
                        HistoryQosPolicyKind history, std::int32_t depth_per_instance,
                        std::int32_t max_instances) {
  DataReaderQos qos;
  setCommon(reliability, durability, history, depth_per_instance, max_instances, &qos);
  return qos;
}

constexpr auto kReliable = ReliabilityQosPolicyKind::RELIABLE_RELIABILITY_QOS;
constexpr auto kVolatile = DurabilityQosPolicyKind::VOLATILE_DURABILITY_QOS;
constexpr auto kTransientLocal = DurabilityQosPolicyKind::TRANSIENT_LOCAL_DURABILITY_QOS;
constexpr auto kKeepLast = HistoryQosPolicyKind::KEEP_LAST_HISTORY_QOS;
constexpr auto kKeepAll = HistoryQosPolicyKind::KEEP_ALL_HISTORY_QOS;

constexpr std::int32_t kTrajectoryReaderDepthPerOrigin = 4;
constexpr std::int32_t kVehicleStateDepthPerAgent = 2;

}  // namespace

// Plans have a bounded type (idl/dnmpc.idl): the histories preallocate its maximum size, so a
// sample larger than the type allows is refused by Fast DDS, by the writer (write fails) and by
// the reader (the change is discarded before it is taken), whoever sent it.
DataWriterQos trajectoryWriterQos() {
  DataWriterQos qos = writerQos(kReliable, kVolatile, kKeepLast, kTrajectoryWriterDepthPerOrigin, kDdsMaxAgents);
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_MEMORY_MODE;
  return qos;
}

DataReaderQos trajectoryReaderQos() {
  DataReaderQos qos =
      readerQos(kReliable, kVolatile, kKeepLast, kTrajectoryReaderDepthPerOrigin, kDdsMaxAgents);
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_MEMORY_MODE;
  return qos;
}

DataReaderQos realTimeTrajectoryReaderQos() {
  DataReaderQos qos = trajectoryReaderQos();
  qos.reliability().kind = ReliabilityQosPolicyKind::BEST_EFFORT_RELIABILITY_QOS;
  return qos;
}

DataWriterQos vehicleStateWriterQos() {
  return writerQos(kReliable, kVolatile, kKeepLast, kVehicleStateDepthPerAgent, kDdsMaxAgents);
}

DataReaderQos vehicleStateReaderQos() {
  return readerQos(kReliable, kVolatile, kKeepLast, kVehicleStateDepthPerAgent, kDdsMaxAgents);
}

DataWriterQos missionWriterQos() { return writerQos(kReliable, kTransientLocal, kKeepLast, 1, 1); }

DataReaderQos missionReaderQos() { return readerQos(kReliable, kTransientLocal, kKeepLast, 1, 1); }

DataWriterQos resumePointWriterQos() {
  return writerQos(kReliable, kTransientLocal, kKeepLast, 1, kDdsMaxAgents);
}

DataReaderQos resumePointReaderQos() {
  return readerQos(kReliable, kTransientLocal, kKeepLast, 1, kDdsMaxAgents);
}

// The clock topic is unkeyed (one instance); step-done reports are keyed by agent.
DataWriterQos lockstepWriterQos() {
  return writerQos(kReliable, kVolatile, kKeepLast, kDdsReliableDepthPerAgent, kDdsMaxAgents);
}

DataReaderQos lockstepReaderQos() {
  return readerQos(kReliable, kVolatile, kKeepAll, kDdsReliableDepthPerAgent, kDdsMaxAgents);
}

DataWriterQos stepReportWriterQos() {
  return writerQos(kReliable, kVolatile, kKeepLast, kDdsReliableDepthPerAgent, kDdsMaxAgents);
}

DataWriterQos realTimeStepLogWriterQos() {
  DataWriterQos qos = stepReportWriterQos();
  qos.reliable_writer_qos().times.heartbeatPeriod = toDuration(kDdsRealTimeLogHeartbeatPeriod);
  return qos;
}

DataReaderQos stepReportReaderQos() {
  return readerQos(kReliable, kVolatile, kKeepAll, kDdsReliableDepthPerAgent, kDdsMaxAgents);
}

}  // namespace dnmpc
