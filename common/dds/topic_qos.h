// Quality of service of every dnmpc topic, chosen here and nowhere else. Every endpoint sets
// its resource limits explicitly: Fast DDS's default max_instances of 10 silently drops keys
// beyond the tenth (FASTDDS-NOTES), which would hide agents 11+ of a formation.
#pragma once

#include <chrono>
#include <cstdint>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace dnmpc {

// Instances (agents) every keyed endpoint has room for: 64 agents with headroom.
inline constexpr std::int32_t kDdsMaxAgents = 128;
// Samples per agent that a reliable, nothing-lost topic may hold unacknowledged.
inline constexpr std::int32_t kDdsReliableDepthPerAgent = 1024;
// Heartbeat period of the reliable topics: a lost sample is repaired within a few ms instead
// of the default 3 s, which would stall lockstep (FASTDDS-NOTES: zero loss at 5 % drop).
inline constexpr std::chrono::milliseconds kDdsHeartbeatPeriod{5};

// Trajectory packets: latest state per origin. RELIABLE with KEEP_LAST 1 per instance (keyed
// by origin): a newer plan replaces an unacknowledged older one, so the writer never blocks
// and never repairs a stale plan, while a plan that is the latest is repaired; lockstep needs
// that (determinism: a plan must not be lost on a busy loopback) and can wait for its
// acknowledgement before reporting the step done. BEST_EFFORT would lose plans silently.
// VOLATILE: a late joiner needs only the next plan.
eprosima::fastdds::dds::DataWriterQos trajectoryWriterQos();
// The reader keeps 4 samples per origin, not 1: relays deliver copies of the same origin
// from several senders at once, and the listener drains the history immediately anyway.
eprosima::fastdds::dds::DataReaderQos trajectoryReaderQos();

// Vehicle states: latest states per vehicle (keyed by agent). RELIABLE with KEEP_LAST 2 per
// instance: a state is repaired while it is among the two newest, which is all a consumer
// uses (AgentCore::sense keeps the newest two, a step the newest stamped before it), and the
// writer never blocks; lockstep waits for the acknowledgement of each step's state before
// reporting the step done, so no state is ever replaced unacknowledged there. VOLATILE: a
// late joiner needs only the next state.
eprosima::fastdds::dds::DataWriterQos vehicleStateWriterQos();
eprosima::fastdds::dds::DataReaderQos vehicleStateReaderQos();

// Mission: RELIABLE + TRANSIENT_LOCAL, KEEP_LAST 1: published once, late joiners get it.
eprosima::fastdds::dds::DataWriterQos missionWriterQos();
eprosima::fastdds::dds::DataReaderQos missionReaderQos();

// Lockstep clock ticks and step-done reports: RELIABLE, KEEP_ALL, short heartbeat; lockstep
// must not lose a tick or a report (it would wait forever).
eprosima::fastdds::dds::DataWriterQos lockstepWriterQos();
eprosima::fastdds::dds::DataReaderQos lockstepReaderQos();

// Agent step reports for the recorder: RELIABLE, KEEP_ALL with a deep history: nothing is
// lost, a slow recorder makes the writer block (up to max_blocking_time) rather than drop.
eprosima::fastdds::dds::DataWriterQos stepReportWriterQos();
eprosima::fastdds::dds::DataReaderQos stepReportReaderQos();

}  // namespace dnmpc
